#pragma once
// Angles: every file, every interface and every computation is in radians; degrees appear in
// site files (parsed), pictures and terminal tables only. One name per direction:
//   30 * kDeg              30 degrees [rad]
//   theta * kDegPerRad     theta [rad] in degrees, for printing
// And the one number-to-text of error messages ("must be positive, got 1e-09").

#include <cstdio>
#include <numbers>
#include <string>

namespace boomgov {

inline constexpr double kDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

inline std::string number_text(double v, const char* format = "%.6g") {
  char out[64];
  std::snprintf(out, sizeof out, format, v);
  return out;
}

}  // namespace boomgov
