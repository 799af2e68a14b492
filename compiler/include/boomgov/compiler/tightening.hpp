#pragma once
// The margin the compiler takes off a site's constraints for the uncertainty the site declares
// (`uncertainty`: wind, measurement noise, rope length; docs/robustness.md, "Tightening for
// declared uncertainty"): the constraints are embedded for the tightened site, while a run is
// still judged against the declared limits.

#include <string>
#include <vector>

#include "boomgov/compiler/site.hpp"
#include "boomgov/runtime/controller.hpp"
#include "boomgov/runtime/uncertainty.hpp"

namespace boomgov {

// How far the site's declared uncertainty can move the loop the runtime closes with `controller`
// (designed for the measured payload) on the plant carrying `truth` [kg], v = (theta3v, 0): the
// peak offsets of the four angles (swing theta1, theta2, pitch, yaw) [rad] and of the two
// commanded torques [N m], from the wind (its swing at least the pendulum's step bound), the noise
// fed through the gain and the payload's error, each at its bound (docs/robustness.md).
// tightening_for takes the largest over the loops and the certified pitches.
struct DisturbanceOffsets {
  Vector4 angles = Vector4::Zero();
  Vector2 torque = Vector2::Zero();
};
DisturbanceOffsets disturbance_offsets(const Site& site, const Controller& controller, double truth, double theta3v);

// All zero when the site declares nothing. Throws InputError (one line naming `uncertainty`)
// when the margin leaves no swing, pitch or yaw range.
ConstraintTightening tightening_for(const Site& site);
// The site with the tightening applied: the swing limit and the pitch (and yaw) range shrink,
// the load's radius grows (obstacle inflation and the ground), the bodies' clearance grows (their
// images), the torque limits shrink.
Site tightened(const Site& site, const ConstraintTightening& tightening);

// The compile warnings for a tightening that leaves less than kTightRoom of a declared limit
// (swing, the pitch or yaw range, a torque limit): such an artifact is safe, but the governor
// holds the crane so close to rest that most lifts stall (issue 14's red team: 1.49 N of wind on
// the paper's site left 0.03 of its 5 deg of swing, without a word). One line each, naming the field.
inline constexpr double kTightRoom = 0.25;
std::vector<std::string> tightening_warnings(const Site& site, const ConstraintTightening& tightening);

}  // namespace boomgov
