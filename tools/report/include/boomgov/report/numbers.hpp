#pragma once
// Small helpers every report uses: a median, and a number printed with fixed decimals.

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

}  // namespace boomgov::report
