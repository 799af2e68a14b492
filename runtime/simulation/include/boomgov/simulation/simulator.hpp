#pragma once
// Fixed-step RK4 simulation of the nonlinear crane under the LQR inner loop and an optional
// reference governor; deterministic, inputs held over each control period.

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "boomgov/runtime/controller.hpp"
#include "boomgov/runtime/loop_timing.hpp"
#include "boomgov/runtime/reference_governor.hpp"
#include "boomgov/runtime/safety.hpp"
#include "boomgov/simulation/disturbance.hpp"
#include "boomgov/simulation/scenario.hpp"
#include "boomgov/simulation/violation_kind.hpp"

namespace boomgov {

struct SimulationSettings {
  LoopTiming timing;             // the governed loop's rates: the artifact's
  int record_every = 10;         // trajectory sample period, in plant steps
  double reach_tolerance = 0.5 * 3.14159265358979323846 / 180.0;  // |theta3,4 - r| [rad]
  double settle_swing = 0.5 * 3.14159265358979323846 / 180.0;     // |theta1,2| [rad]
  double settle_hold = 1.0;      // [s] the settled condition must hold this long
  // End the run once every reference is reached (campaigns; not part of the artifact).
  bool stop_when_reached = false;
  // End the run once nothing will change any more (campaigns; 0: never): every reference
  // requested, neither gusts nor noise, and for this long [s] the state, the integrator and v
  // held still within SimulationResult's at-rest bounds, the governor not holding (a held or
  // waiting v may yet move as the state converges), the boom not at a reach tolerance's edge.
  // The loop is then at its equilibrium for v, and the rest of the run would only repeat it: a
  // goal not within the tolerance by then is never reached. Longer than the governor's stall
  // time, so that a stall is declared before it (v still, not holding: the stall clock runs).
  double stop_at_rest = 0.0;
};

struct TrajectorySample {
  double time = 0.0;
  Vector8 x = Vector8::Zero();
  Vector2 u = Vector2::Zero();  // as applied to the plant (saturated at limits.torque_max)
  Vector2 applied = Vector2::Zero(), requested = Vector2::Zero();
  Vector3 load = Vector3::Zero();
  GovernorStatus status = GovernorStatus::ok;
  double safety_margin = 0.0;
  int limiting_constraint = -1;
  Vector2 xi = Vector2::Zero();  // the inner loop's integrator state (integral action; else 0)
};

struct ReferenceOutcome {
  Vector2 target = Vector2::Zero();
  double requested_at = 0.0;     // [s]
  bool reached = false;          // within tolerance, v = r and swing settled, for settle_hold
  double time_to_within = -1.0;  // [s] after requested_at; -1 if never
  double time_to_settled = -1.0; // [s] after requested_at; -1 if never
};

struct ViolationEvent {
  ViolationKind kind = ViolationKind::swing_radial;
  std::string name;   // obstacle name, or the limit (torque: u3 or u4)
  double start = 0.0, end = 0.0;  // [s]
  double worst = 0.0;             // largest excess over the limit [rad, m, or N m for torque]
};

struct SimulationResult {
  std::vector<TrajectorySample> samples;
  std::vector<ReferenceOutcome> references;
  std::vector<ViolationEvent> violations;
  std::vector<double> min_clearance;  // per box: min signed distance minus load radius [m]
  double peak_theta1 = 0.0, peak_theta2 = 0.0;  // [rad]
  double peak_u3 = 0.0, peak_u4 = 0.0;          // commanded (before the actuator saturates) [N m]
  double theta3_min = 0.0, theta3_max = 0.0;    // seen [rad]
  std::vector<double> governor_step_seconds;    // wall time of each governor step
  int governor_holding_steps = 0;               // steps whose candidate failed the check
  // Steps whose dynamic safety margin was negative: the state outside a level set at v, where the
  // governor's argument (the sets invariant while v is held) does not hold; and the longest run
  // of them [s]. No limit need break there, but nothing certifies it either.
  int governor_negative_margin_steps = 0;
  double governor_negative_margin_longest = 0.0;
  // Governor steps by the step taken (GovernorOutput::halvings): [0] the full step, [k] halved k
  // times, [kStepHeld] v held.
  std::array<int, kStepHeld + 1> governor_steps{};
  double stalled_at = -1.0;                     // first time the governor reported stalled [s]
  int stalled_constraint = -1;                  // the constraint limiting it then
  int stalled_repelling = -1;                   // the field's largest repulsion then: what holds v
  int stalled_refused = -1;                     // the constraint whose check refused the step before it, if held (-1 none)
  Vector2 stalled_applied = Vector2::Zero();    // where v stopped [rad]
  Vector2 stalled_requested = Vector2::Zero();  // the reference r it was held short of [rad]
  double stalled_distance = 0.0;                // |r - v| then [rad]
  // The payload the governor weighed at rest (GovernorOutput::payload_at_rest) [kg]: the last
  // reading, and the smallest and largest of the run; NaN where it never rested long enough.
  double payload_at_rest = std::numeric_limits<double>::quiet_NaN();
  double payload_at_rest_min = std::numeric_limits<double>::quiet_NaN();
  double payload_at_rest_max = std::numeric_limits<double>::quiet_NaN();
  // The run ended early at rest (SimulationSettings::stop_at_rest): within kAtRest of one state
  // (angles [rad], rates [rad/s]), integrator and v for that long.
  bool stopped_at_rest = false;
  static constexpr double kAtRest = 1e-6;
  bool infeasible_start = false;
  bool plant_failed = false;
  std::string failure;
  double end_time = 0.0;
};

// The largest run the commands simulate (docs/robustness.md): bounds its memory (a trajectory
// sample is about 200 bytes, and as much again as CSV text) and its time.
inline constexpr double kMaxPlantSteps = 2e7;
inline constexpr double kMaxTrajectorySamples = 1e6;
// Empty when a run of `duration` [s] stays within both bounds; else what it asks for, e.g.
// "asks for 1e+12 plant steps of 0.001 s (at most 2e+07)".
std::string simulation_size_problem(const SimulationSettings& settings, double duration);

SimulationResult simulate(const CraneModel& plant, const Controller& controller,
                          const Scenario& scenario, const SafetyLimits& limits,
                          const SimulationSettings& settings, ReferenceGovernor* governor);
// The same on a plant with wind on the payload and noise on the state that the controller and
// the governor see (the violation checks use the true state). The governor starts from the true
// initial state. `plant` may differ from the models the controller and governor were built for.
SimulationResult simulate(const CraneModel& plant, const Controller& controller, const Scenario& scenario,
                          const SafetyLimits& limits, const SimulationSettings& settings, ReferenceGovernor* governor,
                          const PlantConditions& conditions);

}  // namespace boomgov
