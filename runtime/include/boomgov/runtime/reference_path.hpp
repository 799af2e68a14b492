#pragma once
// A joint-space path for the applied reference v = (theta3, theta4): a polyline (from a planner)
// with its arc length, and the timing laws that play it back. Plain data; evaluation allocates
// nothing, so a governor can use it inside its step.

#include <vector>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

class ReferencePath {
 public:
  ReferencePath() = default;
  // At least one waypoint; consecutive duplicates are dropped.
  explicit ReferencePath(const std::vector<Vector2>& waypoints);

  const std::vector<Vector2>& waypoints() const { return waypoints_; }
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }  // [rad]
  const Vector2& start() const { return waypoints_.front(); }
  const Vector2& goal() const { return waypoints_.back(); }
  bool empty() const { return waypoints_.empty(); }

  // The point at arc length s, clamped to [0, length()].
  Vector2 point_at(double s) const noexcept;
  // Arc length of the point nearest to v among the segments that meet [from, to].
  double project(const Vector2& v, double from, double to) const noexcept;
  // Smallest arc length s >= from at which |point_at(s) - v| >= radius, length() if none:
  // the "carrot" a follower aims at, never behind its progress.
  double ahead(const Vector2& v, double from, double radius) const noexcept;

 private:
  std::size_t segment_at(double s) const noexcept;

  std::vector<Vector2> waypoints_;
  std::vector<double> arc_;  // arc_[i]: arc length at waypoint i
};

// How the arc length advances in time: a constant speed from t = 0 (a step in the reference
// velocity), or a trapezoid (accelerate at `acceleration` to `speed`, cruise, brake to the goal).
struct TimingLaw {
  enum class Profile { constant, trapezoidal };
  Profile profile = Profile::constant;
  double speed = 0.1;         // [rad/s]
  double acceleration = 0.1;  // [rad/s^2], trapezoidal only

  double arc_length_at(double t, double length) const noexcept;
  double duration(double length) const noexcept;
};

const char* to_string(TimingLaw::Profile profile);

}  // namespace boomgov
