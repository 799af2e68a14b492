#pragma once
// The seam between the simulator (or a real crane's control loop) and whatever shapes the
// applied reference v: nothing (v = r) or the Explicit Reference Governor.

#include <limits>
#include <string>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

enum class GovernorStatus {
  ok,                // v moved towards r (or has reached it)
  holding,           // every length of the candidate failed the one-step check, or the margin is zero: v kept
  stalled,           // r not reached and v has not moved for the configured time
  infeasible_start,  // the start is refused (start_problem says why): nothing is run
  invalid_input,     // non-finite state or reference
};

const char* to_string(GovernorStatus status);

// How often the ERG halves a refused candidate step before it holds v (docs/erg.md).
inline constexpr int kMaxStepHalvings = 4;
inline constexpr int kStepHeld = kMaxStepHalvings + 1;

struct GovernorOutput {
  Vector2 applied = Vector2::Zero();  // v = (theta3, theta4) [rad]
  GovernorStatus status = GovernorStatus::ok;
  double safety_margin = 0.0;         // dynamic safety margin Delta(x, v) (paper eq 22)
  int limiting_constraint = -1;       // index of the constraint that sets it, -1 if none
  // The step taken: -1 none tried (v = r, or no governor logic), 0 the full step, 1 ..
  // kMaxStepHalvings the step halved that many times, kStepHeld v held (every length refused,
  // or a zero margin).
  int halvings = -1;
  // The navigation field's largest repulsion at the v stepped from (limiting_constraint's
  // numbering; -1 if nothing repels): what balances the attraction when v stalls.
  int repelling_constraint = -1;
  // A held step (halvings kStepHeld): the constraint whose check refused the last length tried
  // (the same numbering, the gap side's row included; -1 otherwise, or where no check ran).
  int refused_constraint = -1;
  // The payload the boom's pitch torque holds [kg], weighed while the crane has rested (still) for
  // a second or more (ExplicitReferenceGovernor, docs/erg.md "The payload weighed at rest"): the
  // mean over the current rest, else the last rest's; NaN before the first.
  double payload_at_rest = std::numeric_limits<double>::quiet_NaN();
};

class ReferenceGovernor {
 public:
  virtual ~ReferenceGovernor() = default;
  // Starts from the state x0 with the applied reference v0 (typically the rest pose of x0).
  virtual GovernorOutput reset(const Vector8& x0, const Vector2& v0) noexcept = 0;
  // Why reset(x0, v0) refuses this start, as a phrase naming the constraint, the limit or the
  // pitch range (empty when it accepts). Allocates: for messages, not for the control loop.
  virtual std::string start_problem(const Vector8& x0, const Vector2& v0) const {
    static_cast<void>(x0), static_cast<void>(v0);
    return {};
  }
  // One governor period: must not allocate or throw.
  virtual GovernorOutput step(const Vector8& x, const Vector2& requested) noexcept = 0;
  // The same for an inner loop with integral action, whose integrator state xi (Controller::
  // integrate) the governor's margin and prediction include (docs/erg.md, "Integral action").
  // A governor that predicts nothing ignores xi.
  virtual GovernorOutput step(const Vector8& x, const Vector2& xi, const Vector2& requested) noexcept {
    static_cast<void>(xi);
    return step(x, requested);
  }
};

}  // namespace boomgov
