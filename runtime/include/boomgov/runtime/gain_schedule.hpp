#pragma once
// The inner loop's gain scheduled over the applied pitch theta3v (docs/erg.md, "Certified pitch
// range"): a table the compiler designs (compiler/.../lqr.hpp), looked up by the runtime.

#include <vector>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

using Matrix2 = Eigen::Matrix2d;

// K(theta3v) tabulated on an increasing grid [rad] and linearly interpolated (clamped at the ends).
struct GainSchedule {
  std::vector<double> theta3;
  std::vector<Matrix28> gains;
  // With integral action (controller.hpp, IntegralAction): K_i at each node, designed with K by
  // the same augmented LQR; empty without.
  std::vector<Matrix2> integral_gains;
  bool empty() const { return theta3.empty(); }
};
Matrix28 interpolate_gain(const GainSchedule& schedule, double theta3);
// K_i(theta3v), interpolated as interpolate_gain interpolates K (integral_gains must not be empty).
Matrix2 interpolate_integral_gain(const GainSchedule& schedule, double theta3);

}  // namespace boomgov
