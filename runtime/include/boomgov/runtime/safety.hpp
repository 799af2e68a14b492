#pragma once
// What a run is checked against at every plant step: limits and the original obstacle boxes.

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

struct SafetyLimits {
  double theta3_min = 0.0, theta3_max = 0.0;  // boom pitch [rad]
  double swing_limit = 0.0;                   // |theta1|, |theta2| <= swing_limit [rad]
  double load_radius = 0.0;                   // [m]
  double ground_z = -1e9;                     // [m], the load may not go below it
  std::vector<Box> boxes;                     // original (not inflated) obstacles
};

}  // namespace boomgov
