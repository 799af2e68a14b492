#pragma once
// Angles: every file, every interface and every computation is in radians; degrees appear in
// site files (parsed), pictures and terminal tables only. One name per direction:
//   30 * kDeg              30 degrees [rad]
//   theta * kDegPerRad     theta [rad] in degrees, for printing
// And the one number-to-text of error messages ("must be positive, got 1e-09").

#include <array>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace boomgov {

inline constexpr double kDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

inline std::string number_text(double v, const char* format = "%.6g") {
  char out[64];
  std::snprintf(out, sizeof out, format, v);
  return out;
}

// A pitch refused for lying outside certified `ranges` [rad], and the ranges ("10.00 .. 89.03,
// 90.96 .. 126.87"), in degrees: two decimals, or four where two would print the pitch as one of
// the ends (90.955 outside 90.956 .. 126.87 read "90.96 deg ... 90.96 .. 126.87").
inline std::pair<std::string, std::string> refused_pitch_text(double pitch, const std::vector<std::array<double, 2>>& ranges) {
  const auto text = [&](const char* format) {
    std::pair<std::string, std::string> out{number_text(pitch * kDegPerRad, format), ""};
    bool ambiguous = false;
    for (const auto& [lo, hi] : ranges) {
      const std::string a = number_text(lo * kDegPerRad, format), b = number_text(hi * kDegPerRad, format);
      ambiguous = ambiguous || a == out.first || b == out.first;
      out.second += (out.second.empty() ? "" : ", ") + a + " .. " + b;
    }
    return std::make_pair(out, ambiguous);
  };
  const auto [two, ambiguous] = text("%.2f");
  return ambiguous ? text("%.4f").first : two;
}

}  // namespace boomgov
