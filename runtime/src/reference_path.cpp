#include "boomgov/runtime/reference_path.hpp"

#include <algorithm>
#include <cmath>

namespace boomgov {

ReferencePath::ReferencePath(const std::vector<Vector2>& waypoints) {
  for (const Vector2& w : waypoints) {
    if (!waypoints_.empty() && (w - waypoints_.back()).norm() <= 1e-12) continue;
    arc_.push_back(waypoints_.empty() ? 0.0 : arc_.back() + (w - waypoints_.back()).norm());
    waypoints_.push_back(w);
  }
}

std::size_t ReferencePath::segment_at(double s) const noexcept {
  // The segment i (from waypoint i to i + 1) with arc_[i] <= s < arc_[i + 1].
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const std::size_t i = it == arc_.begin() ? 0 : static_cast<std::size_t>(it - arc_.begin()) - 1;
  return std::min(i, waypoints_.size() >= 2 ? waypoints_.size() - 2 : 0);
}

Vector2 ReferencePath::point_at(double s) const noexcept {
  if (waypoints_.size() < 2) return waypoints_.empty() ? Vector2::Zero() : waypoints_.front();
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segment_at(s);
  const double span = arc_[i + 1] - arc_[i];
  const double f = span > 0.0 ? (s - arc_[i]) / span : 0.0;
  return waypoints_[i] + std::clamp(f, 0.0, 1.0) * (waypoints_[i + 1] - waypoints_[i]);
}

double ReferencePath::project(const Vector2& v, double from, double to) const noexcept {
  if (waypoints_.size() < 2) return 0.0;
  from = std::clamp(from, 0.0, length());
  to = std::clamp(to, from, length());
  double best_s = from, best = (point_at(from) - v).squaredNorm();
  for (std::size_t i = segment_at(from); i + 1 < waypoints_.size() && arc_[i] <= to; ++i) {
    const Vector2 d = waypoints_[i + 1] - waypoints_[i];
    const double f = std::clamp((v - waypoints_[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double s = std::clamp(arc_[i] + f * (arc_[i + 1] - arc_[i]), from, to);
    const double dist = (point_at(s) - v).squaredNorm();
    if (dist < best) {
      best = dist;
      best_s = s;
    }
  }
  return best_s;
}

double ReferencePath::ahead(const Vector2& v, double from, double radius) const noexcept {
  if (waypoints_.size() < 2) return 0.0;
  from = std::clamp(from, 0.0, length());
  // Walk the segments from `from`; on each, solve |a + f d - v| = radius for the first f.
  for (std::size_t i = segment_at(from); i + 1 < waypoints_.size(); ++i) {
    const double s0 = std::max(from, arc_[i]);
    const Vector2 a = point_at(s0);
    const Vector2 b = waypoints_[i + 1];
    if ((b - v).norm() < radius) continue;
    if ((a - v).norm() >= radius) return s0;
    // a inside the circle, b outside: one crossing in between.
    const Vector2 d = b - a;
    const Vector2 w = a - v;
    const double qa = d.squaredNorm(), qb = 2.0 * w.dot(d), qc = w.squaredNorm() - radius * radius;
    const double f = (-qb + std::sqrt(std::max(qb * qb - 4.0 * qa * qc, 0.0))) / (2.0 * qa);
    return s0 + std::clamp(f, 0.0, 1.0) * (arc_[i + 1] - s0);
  }
  return length();
}

double TimingLaw::arc_length_at(double t, double length) const noexcept {
  if (t <= 0.0 || length <= 0.0) return 0.0;
  if (profile == Profile::constant) return std::min(speed * t, length);
  // Trapezoid; a triangle when the path is too short to reach the cruise speed.
  const double cruise = std::min(speed, std::sqrt(acceleration * length));
  const double ramp = cruise / acceleration;
  const double ramp_length = 0.5 * cruise * ramp;
  const double cruise_time = (length - 2.0 * ramp_length) / cruise;
  if (t < ramp) return 0.5 * acceleration * t * t;
  if (t < ramp + cruise_time) return ramp_length + cruise * (t - ramp);
  const double braking = t - ramp - cruise_time;
  if (braking >= ramp) return length;
  return ramp_length + cruise * cruise_time + cruise * braking - 0.5 * acceleration * braking * braking;
}

double TimingLaw::duration(double length) const noexcept {
  if (length <= 0.0) return 0.0;
  if (profile == Profile::constant) return length / speed;
  const double cruise = std::min(speed, std::sqrt(acceleration * length));
  return 2.0 * cruise / acceleration + (length - cruise * cruise / acceleration) / cruise;
}

const char* to_string(TimingLaw::Profile profile) {
  return profile == TimingLaw::Profile::constant ? "constant" : "trapezoidal";
}

}  // namespace boomgov
