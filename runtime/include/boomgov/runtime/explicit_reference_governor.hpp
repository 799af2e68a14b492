#pragma once
// The Explicit Reference Governor of the paper's section 3.2, in discrete time with the one-step
// check of its ref [19] (docs/erg.md gives every equation as implemented and what changed).
// Built once from a compiled artifact; step() neither allocates nor throws.

#include <array>
#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/predictive_margin.hpp"
#include "boomgov/runtime/reference_governor.hpp"
#include "boomgov/runtime/torque_constraints.hpp"

namespace boomgov {

class ExplicitReferenceGovernor final : public ReferenceGovernor {
 public:
  // The artifact's controller, timing and design model (its one-step prediction); another
  // prediction model on request (e.g. the exact kinematics under an artifact designed on the paper's).
  // It starts with the nominal payload (crane.payload_mass, measured exactly).
  explicit ExplicitReferenceGovernor(const Artifact& artifact);
  ExplicitReferenceGovernor(const Artifact& artifact, const CraneModel& prediction_model);

  // The payload measured at the start of a lift [kg] and the load cell's relative accuracy: the
  // inner loop's u_eq and the one-step prediction take this mass, the gain and the certified
  // pitch range come from its load case (precomputed: nothing allocates). Refused (status other
  // than ok, the previous payload kept) outside the artifact's payload range, or with an
  // accuracy worse than it was certified for. Call before reset(), between lifts.
  PayloadStatus set_payload(double mass, double accuracy) noexcept;
  double payload() const noexcept { return payload_; }
  // The payload the boom's torque holds at rest (GovernorOutput::payload_at_rest), NaN before
  // the crane has been still for kWeighSettle since reset() or set_payload().
  double payload_at_rest() const noexcept { return weighed_; }
  static constexpr double kWeighSettle = 1.0;  // [s] still before the boom's torque is read
  // The inner loop of the current payload (the one the one-step prediction assumes).
  const Controller& controller() const noexcept { return controllers_[case_]; }

  GovernorOutput reset(const Vector8& x0, const Vector2& v0) noexcept override;
  std::string start_problem(const Vector8& x0, const Vector2& v0) const override;
  // Without integral action; with it, the same as step(x, 0, requested).
  GovernorOutput step(const Vector8& x, const Vector2& requested) noexcept override;
  // With integral action xi is the inner loop's integrator state at this step (the loop resets
  // it to 0 with reset() and advances it at the control period: docs/api.md); without, ignored.
  GovernorOutput step(const Vector8& x, const Vector2& xi, const Vector2& requested) noexcept override;

  // Dynamic safety margin Delta(x, v) = k min(min_i Delta_i, min_j max_l Delta_jl, min_t Delta_t)
  // (eqs 22, 24; t the torque constraints) and the constraint that sets it: 0..n-1 a stand-alone
  // constraint, n + j polygon j, n + polygons + t torque constraint t. With integral action, of
  // the augmented state (x, xi) with xi as given (the first form takes xi = 0); step() passes xi
  // less the disturbance estimate's equilibrium (docs/erg.md, eq I7).
  double safety_margin(const Vector8& x, const Vector2& v, int& limiting) const noexcept;
  double safety_margin(const Vector8& x, const Vector2& xi, const Vector2& v, int& limiting) const noexcept;
  // The margin of the step law (vdot = margin * rho) at (x, xi) for v held, xi the loop's
  // integrator as step() takes it: with erg.margin lyapunov safety_margin() of xi less its
  // equilibrium for v (eq I7), with predictive k times predictive_margin() over erg.horizon
  // (docs/erg.md, "Predictive margin").
  double step_margin(const Vector8& x, const Vector2& xi, const Vector2& v, int& limiting) const noexcept;
  // The predictive margin's discretisation (erg.horizon in plant steps; steps 0 in lyapunov mode).
  const PredictionGrid& prediction_grid() const noexcept { return horizon_; }
  // Navigation field rho(r, v) = attraction + repulsion (eqs 25-28): one repulsion per
  // stand-alone constraint and one per obstacle group (docs/erg.md), and the term that repels
  // most (a constraint index, or n + j with j the group's piece nearest to v; -1 if none repels).
  Vector2 navigation_field(const Vector2& requested, const Vector2& v, int& repelling) const noexcept;
  // Name of a constraint index as returned by safety_margin().
  std::string describe(int limiting) const;
  // Whether the inner loop is certified stable at applied pitch theta3v (the current payload's
  // load case's certified_pitch; an artifact built in code without cases restricts nothing).
  bool certified(double theta3v) const noexcept;
  const std::vector<std::array<double, 2>>& certified_pitch() const noexcept { return certified_pitch_[case_]; }
  // Where v waits at an end of a gap of the certified pitch range with `requested` beyond its
  // other end (a stall there is the jump across failing its check, not a repulsion):
  // "gap crossing (LO .. HI deg)"; empty where v waits at no gap.
  std::string describe_gap(const Vector2& v, const Vector2& requested) const;

 private:
  // One governor period of the inner loop with v held: x and, with integral action, xi, on the
  // design model plus the estimated disturbance torque.
  bool predict(Vector8& x, Vector2& xi, const Vector2& v) const noexcept;
  // With integral action: the integrator's value at the disturbance's equilibrium for v,
  // K_i(v)^-1 w (w the disturbance estimate); 0 without, or before the crane was first at rest.
  Vector2 integral_equilibrium(const Vector2& v) const noexcept;
  // The one-step check: Delta(x, xi, v) >= 0 now and at the state predicted one period ahead,
  // and there the gap side's term >= 0 (with_tracking) unless v is across_gap's jump from rest.
  // refused: the constraint of the check that failed (limiting_constraint's numbering; -1 where the prediction failed).
  bool one_step_safe(const Vector8& x, const Vector2& xi, const Vector2& v, bool jump, int& refused) const noexcept;
  // With erg.margin predictive: the predictive margin at (x, v) is >= 0 (false in lyapunov mode).
  bool predictive_safe(const Vector8& x, const Vector2& xi, const Vector2& v, int& refused) const noexcept;
  // A candidate's check: the one-step check with the Lyapunov margin, the prediction with the predictive one.
  bool candidate_safe(const Vector8& x, const Vector2& xi, const Vector2& v, bool jump, int& refused) const noexcept;
  // The margin reset() and start_problem() test: the step law's at xi = 0, with the gap side.
  double start_margin(const Vector8& x0, const Vector2& v0, int& limiting) const noexcept;
  // A candidate in a gap between two certified intervals, or beyond it, moves to the gap's far end in the
  // direction of travel, so that v crosses the gap in one step and is never applied inside it;
  // but only from rest: until the crane x has settled at the near end (crossing_settled), the
  // candidate stops there instead. With the predictive margin, also from wherever the prediction
  // with the far end held is safe (predictive_safe; predicted_safe then says so, the candidate's
  // own check in predictive mode, so that the step does not predict it twice). from_rest says
  // the candidate is the jump from rest.
  Vector2 across_gap(const Vector8& x, const Vector2& xi, const Vector2& from, const Vector2& candidate, bool& predicted_safe,
                     bool& from_rest) const noexcept;
  // v's side of the gaps: the certified interval holding theta3v grown to the middle of each gap
  // next to it (unbounded at the range's outer ends, and everywhere for an uncertified theta3v).
  std::array<double, 2> v_side(double theta3v) const noexcept;
  // The distance from theta3v to the nearer end of v_side: how far the level set at v may reach
  // in pitch (infinity without a gap next to it).
  double gap_side(double theta3v) const noexcept;

  double with_torque(double geometric, const Vector8& x, const Vector2& xi, const Vector2& v, int& limiting) const noexcept;
  // safety_margin() (gap_side_term false) or the candidates' check of it, which adds the gap side
  // (the jump across a gap from rest is checked without it).
  double level_set_margin(const Vector8& x, const Vector2& xi, const Vector2& v, bool gap_side_term, int& limiting) const noexcept;
  // min(geometric, E(v)^2 - V_pitch(x - x_v, xi), s(v)^2 - V_pitch): the tracking bound
  // (tracking_bound.hpp) and, with gap_side_term, the gap side (s = gap_side(v3)).
  double with_tracking(double geometric, const Vector8& x, const Vector2& xi, const Vector2& v, bool gap_side_term,
                       int& limiting) const noexcept;
  // Still for kWeighSettle or more: the payload the commanded pitch torque holds against
  // gravity at the state x (weighed_: the mean over this rest).
  void weigh(const Vector8& x, const Vector2& xi) noexcept;
  // The inner loop's torque as the plant's actuators deliver it: saturated at limits.torque_max.
  Vector2 actuator_torque(const Vector8& x, const Vector2& xi, const Vector2& v) const noexcept;

  ConstraintSet constraints_;
  // The predictive margin's working memory (step_margin is const: the prediction's bookkeeping
  // is no part of the governor's state). With erg.margin predictive, step_margin and
  // start_problem write it: not to be called from two threads at once (docs/api.md, "Threads").
  mutable PredictionScratch prediction_scratch_;
  TorqueConstraintSet torque_;
  Vector2 torque_max_;
  std::vector<std::string> names_;
  // One per load case (one with no restriction for an artifact built without cases).
  std::vector<std::vector<std::array<double, 2>>> certified_pitch_;
  std::vector<Controller> controllers_;
  std::vector<TrackingBound> tracking_;  // per load case, for its controller with the measured payload
  int pitch_constraint_ = -1;            // the stand-alone theta3 <= pitch_max: its P is V_pitch's
  int first_torque_ = 0, tracking_index_ = 0, gap_side_index_ = 0;  // in names_: stand-alone, polygons, torque rows, tracking, gap side
  std::vector<LoadCase> cases_;  // their payload cells only (no gains)
  double payload_accuracy_ = 0.0, payload_ = 0.0;
  std::size_t case_ = 0;
  CraneModel prediction_model_;
  ErgParameters erg_;
  double plant_step_, governor_period_;  // [s]
  int prediction_steps_, control_every_;
  PredictionGrid horizon_;  // the predictive margin's (erg.margin predictive)
  Vector2 applied_ = Vector2::Zero();
  // With integral action: the torque the model misses, estimated as the integral torque K_i xi
  // whenever the crane is at rest at v (docs/erg.md, "Integral action"); 0 from reset on.
  Vector2 disturbance_ = Vector2::Zero();
  double still_time_ = 0.0;
  // The weighing at rest: how long the crane has been still, the sum and count of this rest's
  // readings, and the payload they give (NaN before the first rest).
  double rest_time_ = 0.0, weighed_sum_ = 0.0;
  int weighed_count_ = 0;
  double weighed_ = std::numeric_limits<double>::quiet_NaN();
  bool infeasible_ = false;
};

}  // namespace boomgov
