#pragma once
// Two ways to use a joint-space path (one leg per scenario reference, from a planner):
//  - PathTracker plays the path back with a timing law, the way a planner's plan is executed:
//    v(t) follows the path whatever the state; safety comes from the plan and its timing only.
//  - AssistedGovernor feeds the Explicit Reference Governor a moving target on the path (a
//    carrot ahead of v) instead of the far reference: the field is local and stalls behind a
//    wide obstacle, the path is not. Every v still comes out of the ERG's step, so the dynamic
//    safety margin and the one-step check guard it exactly as in the plain governor.
// Both select the leg whose target is the requested reference; step() allocates nothing.

#include <vector>

#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/reference_path.hpp"

namespace boomgov {

struct PlannedLeg {
  Vector2 target = Vector2::Zero();  // the scenario reference this leg reaches
  ReferencePath path;                // from the previous target (or the start) to `target`
  TimingLaw timing;                  // PathTracker only
};

class PathTracker final : public ReferenceGovernor {
 public:
  using ReferenceGovernor::step;
  PathTracker(std::vector<PlannedLeg> legs, double governor_period);
  GovernorOutput reset(const Vector8& x0, const Vector2& v0) noexcept override;
  GovernorOutput step(const Vector8& x, const Vector2& requested) noexcept override;

 private:
  std::vector<PlannedLeg> legs_;
  std::vector<double> durations_;
  double period_;
  int leg_ = -1;
  double leg_time_ = 0.0;
  Vector2 applied_ = Vector2::Zero();
};

class AssistedGovernor final : public ReferenceGovernor {
 public:
  // `lookahead` [rad]: how far ahead of v on the path the ERG's target is put.
  AssistedGovernor(const Artifact& artifact, std::vector<PlannedLeg> legs, double lookahead);
  GovernorOutput reset(const Vector8& x0, const Vector2& v0) noexcept override;
  std::string start_problem(const Vector8& x0, const Vector2& v0) const override { return erg_.start_problem(x0, v0); }
  GovernorOutput step(const Vector8& x, const Vector2& requested) noexcept override;
  GovernorOutput step(const Vector8& x, const Vector2& xi, const Vector2& requested) noexcept override;
  std::string describe(int limiting) const { return erg_.describe(limiting); }
  std::string describe_gap(const Vector2& v, const Vector2& requested) const { return erg_.describe_gap(v, requested); }
  PayloadStatus set_payload(double mass, double accuracy) noexcept { return erg_.set_payload(mass, accuracy); }

 private:
  ExplicitReferenceGovernor erg_;
  std::vector<PlannedLeg> legs_;
  double lookahead_;
  int leg_ = -1;
  double progress_ = 0.0;  // arc length of v's projection on the leg's path, never decreasing
  Vector2 applied_ = Vector2::Zero();
};

}  // namespace boomgov
