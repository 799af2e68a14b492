#pragma once
// Running a plan on the plant. Two ways, as in planned_path_governors.hpp:
//  - execute_fastest: the path played back by a timing law and tracked by the same LQR on the
//    same nonlinear plant; to be fair to the planner, the fastest timing (constant speed, or
//    trapezoids of several accelerations) whose run keeps every limit is searched for.
//  - govern_along_plan: the ERG with the path's carrot as its target (planner-assisted).

#include <vector>

#include "boomgov/planner/path_planner.hpp"
#include "boomgov/simulation/compiled_site.hpp"

namespace boomgov::planner {

struct ExecutionSearch {
  double min_speed = 0.01, max_speed = 2.0;  // bracket of the path speed [rad/s]
  int scan = 8;                              // log-spaced speeds tried per profile
  int bisections = 6;                        // then, on log(speed) above the fastest safe one
  bool constant = true;                      // try the constant-speed profile
  std::vector<double> accelerations{0.05, 0.1, 0.2, 0.4, 0.8};  // trapezoids tried [rad/s^2]
};
// A small search (`--timing-search quick`): constant speed and one trapezoid (0.1 rad/s^2), 5
// speeds and 3 bisections each, about half the simulations of the default. For a quick look at
// a plan and for the CLI tests; the default search is what docs/comparison.md's figures use.
ExecutionSearch quick_execution_search();

struct TimingCandidate {
  TimingLaw timing;    // the fastest safe speed of its profile (speed 0: none was safe)
  bool safe = false;
  double finish = -1.0;  // maneuver_time of its run [s]; -1: a reference is never reached
};

struct ExecutedPlan {
  bool safe = false;               // some timing kept every limit
  TimingLaw timing;                // the chosen one: safe, then earliest finish
  SimulationResult result;         // its run
  std::vector<PlannedLeg> legs;    // the plan with that timing
  std::vector<TimingCandidate> candidates;  // one per profile tried
  int simulations = 0;
  double seconds = 0.0;            // wall time of the search
};

// A run is safe when it has no violation and the plant did not fail; it finishes when the last
// reference is reached; the fastest is the one of least maneuver_time. The scenario's duration is extended by the paths' durations, so that a
// slow timing is judged on safety, not cut off.
ExecutedPlan execute_fastest(const CompiledSite& site, const Controller& controller, const CraneModel& plant,
                             const Scenario& scenario, const ScenarioPlan& plan, const ExecutionSearch& search);

// The run of one timing law (the search's unit; `plan` and `run` use it to replay a choice).
SimulationResult execute_plan(const CompiledSite& site, const Controller& controller, const CraneModel& plant,
                              const Scenario& scenario, const std::vector<PlannedLeg>& legs);

struct AssistOptions {
  PlanRequest plan;         // the path's planner, seed, iterations, clearance
  double lookahead = 0.15;  // [rad] carrot distance ahead of v on the path
};
// RRT*, 3000 iterations, seed 1, clearance = the governor's static margin delta: the field
// repels within zeta of a constraint and stops at delta, so a path kept delta away from every
// constraint is one the governor can follow (docs/erg.md).
AssistOptions default_assist(const Artifact& artifact);

// The planner-assisted governor on `plan` (planned with options.plan).
SimulationResult govern_along_plan(const CompiledSite& site, const Controller& controller, const CraneModel& plant,
                                   const Scenario& scenario, const ScenarioPlan& plan, double lookahead);

// The time the maneuver takes: the sum over the references of the time from each request to
// reached-and-settled [s]; -1 if one is never reached.
double maneuver_time(const SimulationResult& result);

}  // namespace boomgov::planner
