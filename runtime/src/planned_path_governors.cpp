#include "boomgov/runtime/planned_path_governors.hpp"

#include <algorithm>

namespace boomgov {
namespace {

constexpr double kSameTarget = 1e-9;  // [rad]

// The first leg after `current` that reaches `requested`, or -1.
int leg_for(const std::vector<PlannedLeg>& legs, int current, const Vector2& requested) noexcept {
  for (int k = current + 1; k < static_cast<int>(legs.size()); ++k)
    if ((legs[static_cast<std::size_t>(k)].target - requested).norm() <= kSameTarget) return k;
  return -1;
}

}  // namespace

PathTracker::PathTracker(std::vector<PlannedLeg> legs, double governor_period)
    : legs_(std::move(legs)), period_(governor_period) {
  for (const PlannedLeg& leg : legs_) durations_.push_back(leg.timing.duration(leg.path.length()));
}

GovernorOutput PathTracker::reset(const Vector8& x0, const Vector2& v0) noexcept {
  leg_ = -1;
  leg_time_ = 0.0;
  applied_ = v0;
  const bool finite = x0.allFinite() && v0.allFinite();
  return {applied_, finite ? GovernorStatus::ok : GovernorStatus::invalid_input, 0.0, -1};
}

GovernorOutput PathTracker::step(const Vector8& x, const Vector2& requested) noexcept {
  if (!x.allFinite() || !requested.allFinite()) return {applied_, GovernorStatus::invalid_input, 0.0, -1};
  const bool on_current = leg_ >= 0 && (legs_[static_cast<std::size_t>(leg_)].target - requested).norm() <= kSameTarget;
  // A new request starts its leg once the current one has been played to its end: the next leg
  // starts where this one ends, so cutting it short would make v jump.
  const bool current_done = leg_ < 0 || leg_time_ >= durations_[static_cast<std::size_t>(leg_)];
  if (!on_current && current_done) {
    const int next = leg_for(legs_, leg_, requested);
    if (next >= 0) {
      leg_ = next;
      leg_time_ = 0.0;
    }
  }
  if (leg_ < 0) return {applied_, GovernorStatus::ok, 0.0, -1};
  const PlannedLeg& leg = legs_[static_cast<std::size_t>(leg_)];
  leg_time_ += period_;
  applied_ = leg_time_ >= durations_[static_cast<std::size_t>(leg_)]
                 ? leg.target
                 : leg.path.point_at(leg.timing.arc_length_at(leg_time_, leg.path.length()));
  return {applied_, GovernorStatus::ok, 0.0, -1};
}

AssistedGovernor::AssistedGovernor(const Artifact& artifact, std::vector<PlannedLeg> legs, double lookahead)
    : erg_(artifact), legs_(std::move(legs)), lookahead_(lookahead) {}

GovernorOutput AssistedGovernor::reset(const Vector8& x0, const Vector2& v0) noexcept {
  leg_ = -1;
  progress_ = 0.0;
  const GovernorOutput out = erg_.reset(x0, v0);
  applied_ = out.applied;
  return out;
}

GovernorOutput AssistedGovernor::step(const Vector8& x, const Vector2& requested) noexcept {
  return step(x, Vector2::Zero(), requested);
}

GovernorOutput AssistedGovernor::step(const Vector8& x, const Vector2& xi, const Vector2& requested) noexcept {
  const bool on_current = leg_ >= 0 && (legs_[static_cast<std::size_t>(leg_)].target - requested).norm() <= kSameTarget;
  if (!on_current) {
    leg_ = leg_for(legs_, leg_, requested);
    progress_ = 0.0;
  }
  Vector2 target = requested;  // no leg for this request: the plain governor
  if (leg_ >= 0) {
    const ReferencePath& path = legs_[static_cast<std::size_t>(leg_)].path;
    // Progress only moves forward and only within a window ahead, so a path that doubles back
    // near itself cannot make the follower skip a stretch.
    progress_ = std::max(progress_, path.project(applied_, progress_, progress_ + 2.0 * lookahead_));
    const double s = path.ahead(applied_, progress_, lookahead_);
    target = s >= path.length() ? requested : path.point_at(s);
  }
  const GovernorOutput out = erg_.step(x, xi, target);
  applied_ = out.applied;
  return out;
}

}  // namespace boomgov
