// A crane controller's governed loop against the installed runtime (docs/api.md): load the
// artifact once, then every governor period (10 ms, 100 Hz) hand the governor the measured state
// and the operator's request, and every control period apply the inner loop's torque. The crane
// here is a stand-in: the artifact's own model integrated by the runtime's RK4 step.
//   governed_loop ARTIFACT.json START_PITCH START_YAW GOAL_PITCH GOAL_YAW   (degrees)
// Exits 0 when the goal is reached with every constraint kept, 1 otherwise, 2 on bad input.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/integrator.hpp"
#include "boomgov/runtime/units.hpp"

int main(int argc, char** argv) {
  using namespace boomgov;
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s ARTIFACT.json START_PITCH START_YAW GOAL_PITCH GOAL_YAW (deg)\n", argv[0]);
    return 2;
  }
  Artifact artifact;
  std::string error;
  if (!load_artifact(argv[1], artifact, error)) {
    std::fprintf(stderr, "governed_loop: %s\n", error.c_str());
    return 2;
  }
  const Vector2 start(std::atof(argv[2]) * kDeg, std::atof(argv[3]) * kDeg);
  const Vector2 goal(std::atof(argv[4]) * kDeg, std::atof(argv[5]) * kDeg);

  ExplicitReferenceGovernor governor(artifact);
  const Controller controller = artifact.controller();
  const ConstraintSet constraints(artifact);
  const CraneModel crane = artifact.design_model();
  const LoopTiming& timing = artifact.timing;

  Vector8 x = equilibrium_state(start);
  GovernorOutput out = governor.reset(x, start);
  if (out.status != GovernorStatus::ok) {
    std::fprintf(stderr, "governed_loop: the start is refused: %s\n", to_string(out.status));
    return 1;
  }
  Vector2 u = Vector2::Zero();
  Vector2 xi = Vector2::Zero();  // the integrator (integral action; stays 0 without): 0 at reset
  double peak_swing = 0.0;
  const int steps = static_cast<int>(60.0 / timing.plant_step);  // at most 60 s
  for (int k = 0; k < steps; ++k) {
    if (k % timing.governor_every == 0) out = governor.step(x, xi, goal);                // 100 Hz
    if (k % timing.control_every == 0) {                                                 // inner loop
      u = controller.torque(x, out.applied, xi);
      xi = controller.integrate(xi, x, out.applied);
    }
    if (!rk4_step(crane, x, u, timing.plant_step) || !constraints.admissible(x)) {
      std::fprintf(stderr, "governed_loop: a constraint was broken at t = %.2f s\n", k * timing.plant_step);
      return 1;
    }
    peak_swing = std::max({peak_swing, std::abs(x(0)), std::abs(x(1))});
    const bool reached = (out.applied - goal).norm() < 1e-9 && std::abs(x(2) - goal(0)) < 0.5 * kDeg &&
                         std::abs(x(3) - goal(1)) < 0.5 * kDeg;
    if (reached) {
      std::printf("reached (%.1f, %.1f) deg after %.2f s, peak swing %.2f deg, margin %.3g\n", goal(0) / kDeg,
                  goal(1) / kDeg, k * timing.plant_step, peak_swing / kDeg, out.safety_margin);
      return 0;
    }
  }
  std::printf("not reached in 60 s: v = (%.1f, %.1f) deg, status %s\n", out.applied(0) / kDeg, out.applied(1) / kDeg,
              to_string(out.status));
  return 1;
}
