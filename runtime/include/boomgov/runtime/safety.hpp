#pragma once
// What a run is checked against at every plant step: limits and the original obstacle boxes.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

// Axis-aligned box in the crane frame, optionally rotated by `yaw` about the vertical axis
// through its centre.
struct Box {
  std::string name;
  Vector3 min = Vector3::Zero(), max = Vector3::Zero();
  double yaw = 0.0;  // [rad]
};

// Signed distance from a point to a box: negative inside.
double signed_distance(const Box& box, const Vector3& point);

// The crane's rigid bodies as the compiler keeps them clear (docs/compiler.md s.1b): the boom, a
// capsule from the pivot to the tip; an optional hook block, a ball at the tip; the ballast arm, a
// capsule from the pivot to L1 behind it. Each grows by its radius plus its clearance [m].
struct CraneBodies {
  double boom_radius = 0.0, boom_clearance = 0.0;
  bool hook_block = false;
  double hook_radius = 0.0, hook_clearance = 0.0;
  double ballast_radius = 0.0, ballast_clearance = 0.0;
  double boom_growth() const { return boom_radius + boom_clearance; }
  double hook_growth() const { return hook_radius + hook_clearance; }
  double ballast_growth() const { return ballast_radius + ballast_clearance; }
};

struct SafetyLimits {
  double theta3_min = 0.0, theta3_max = 0.0;  // boom pitch [rad]
  double swing_limit = 0.0;                   // |theta1|, |theta2| <= swing_limit [rad]
  double load_radius = 0.0;                   // [m]
  double ground_z = -1e9;                     // [m], the load may not go below it
  std::vector<Box> boxes;                     // original (not inflated) obstacles
  // |u3|, |u4| <= torque_max [N m]: the actuators saturate there; infinity: no limit.
  Vector2 torque_max = Vector2::Constant(std::numeric_limits<double>::infinity());
  bool torque_limited() const { return std::isfinite(torque_max(0)) || std::isfinite(torque_max(1)); }
};

}  // namespace boomgov
