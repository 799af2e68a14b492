#pragma once
// The inner loop's gain scheduled over the applied pitch theta3v (docs/erg.md, "Certified pitch
// range"): a table the compiler designs (compiler/.../lqr.hpp), looked up by the runtime.

#include <vector>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

// K(theta3v) tabulated on an increasing grid [rad] and linearly interpolated (clamped at the ends).
struct GainSchedule {
  std::vector<double> theta3;
  std::vector<Matrix28> gains;
  bool empty() const { return theta3.empty(); }
};
Matrix28 interpolate_gain(const GainSchedule& schedule, double theta3);

}  // namespace boomgov
