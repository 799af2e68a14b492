#pragma once
// Small helpers every report uses: a median, a number printed with fixed decimals, and the SVG
// writers' short exponents.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace boomgov::report {

// The upper median (0 for no values): the figure reports quote for noisy timings.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// "nan" for a non-finite value.
inline std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// "1.5e+06" -> "1.5e6", "2e-07" -> "2e-7", "3e+00" -> "3": the SVG writers' short numbers.
inline std::string compact_exponent(const std::string& s) {
  const auto e = s.find_first_of("eE");
  if (e == std::string::npos) return s;
  std::string mantissa = s.substr(0, e);
  std::string exponent = s.substr(e + 1);
  bool negative = false;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    negative = exponent[0] == '-';
    exponent.erase(0, 1);
  }
  const auto nz = exponent.find_first_not_of('0');
  if (nz == std::string::npos) return mantissa;
  return mantissa + "e" + (negative ? "-" : "") + exponent.substr(nz);
}

}  // namespace boomgov::report
