#pragma once
// The predictive (trajectory-based) dynamic safety margin (docs/erg.md, "Predictive margin";
// the trajectory-based DSM of Nicotra and Garone's ERG framework): with v held, the nonlinear
// closed loop is predicted over a horizon as the one-step check predicts one period (RK4 at the
// plant step, the controller at its period, the actuator saturated, the integrator advanced),
// and the margin is the smallest normalised slack of every constraint along the samples, capped
// by the Lyapunov margin of the terminal state (which carries the safety beyond the horizon).
// Allocates nothing, throws nothing; the work is horizon / plant_step RK4 steps, at most
// kMaxHorizonSteps.

#include <limits>
#include <vector>

#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/controller.hpp"
#include "boomgov/runtime/tracking_bound.hpp"
#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/torque_constraints.hpp"

namespace boomgov {

inline constexpr int kMaxHorizonSteps = 20000;  // plant steps per prediction, at most (20 s at 1 ms)

// The prediction's discretisation: RK4 steps of plant_step, the controller sampled every
// control_every steps, `steps` steps in all (the horizon).
struct PredictionGrid {
  double plant_step = 1e-3;  // [s]
  int control_every = 1;
  int steps = 0;
};

// The loop the prediction runs; references to the governor's own pieces.
struct PredictionLoop {
  const ConstraintSet& constraints;
  const TorqueConstraintSet& torque;
  const Controller& controller;
  const CraneModel& model;
  Vector2 torque_max;   // the actuator's saturation [N m]
  Vector2 disturbance;  // the torque the model misses (integral action's estimate; 0 without) [N m]
  // The tracking bound's term of the terminal margin (ExplicitReferenceGovernor::with_tracking);
  // none when null.
  const TrackingBound* tracking = nullptr;
  int pitch_constraint = -1, tracking_index = -1;
  // v's side of the gaps in the certified pitch range [rad]: v's certified interval, grown to the
  // middle of each gap next to it (unbounded at the range's outer ends, which the pitch limits
  // guard). Once the predicted boom is on v's side it must stay there, and it must be there at
  // the horizon's end: the level sets certify the loop linearised at x_v, which is the loop of
  // v's side only, and a boom swinging across the gap pumps the radial swing the pitch torque
  // cannot reach near 90 deg (session 10's red team: v at 92 deg with the boom predicted at 72
  // deg at the horizon's end, or v at 86 deg with the integrator carrying the boom to 96 deg and
  // back, passed the cap, and the swing grew to 5.5-7 deg after the horizon).
  double side_lo = -std::numeric_limits<double>::infinity();
  double side_hi = std::numeric_limits<double>::infinity();
};

// The prediction's working memory for one constraint set, sized once (the governor holds one) so
// that a prediction allocates nothing; predictive_margin takes it with the loop of that same
// constraint set. Not shared between predictions running at the same time.
struct PredictionScratch {
  explicit PredictionScratch(const ConstraintSet& constraints);
  // The path's metric: weight 1 on the angles some polygon edge acts on (pitch and yaw on every
  // compiled site), 0 on the others; and per polygon the largest |beta_q| of its edges in it.
  Vector4 metric = Vector4::Ones();
  std::vector<double> lipschitz;
  // For the prediction under way: each polygon's slack at v, and the path length at which it is
  // next evaluated (a min-heap on `at`).
  struct Due {
    double at;
    int polygon;
  };
  std::vector<double> slack_at_v;
  std::vector<Due> due;
};

// The margin without the gain k: min(min over the samples and constraints of s |s|, the terminal
// state's Lyapunov margin), s a constraint's slack at a sample less the discretisation allowance
// (docs/erg.md). xi is the loop's integrator at x, xi_w its equilibrium for v (eq I7): the
// prediction advances xi, the terminal margin takes xi(T) - xi_w. limiting as
// ExplicitReferenceGovernor::safety_margin() numbers it. A prediction that leaves the model's
// domain gives -infinity, and so does a scratch sized for another constraint set (one of the same
// size is not detected: build the scratch from the loop's own set).
double predictive_margin(const PredictionLoop& loop, const PredictionGrid& grid, PredictionScratch& scratch, const Vector8& x,
                         const Vector2& xi, const Vector2& xi_w, const Vector2& v, int& limiting) noexcept;

}  // namespace boomgov
