#include "boomgov/planner/plan_execution.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "boomgov/runtime/planned_path_governors.hpp"
#include "boomgov/verify/verify.hpp"

namespace boomgov::planner {
namespace {

std::vector<PlannedLeg> with_timing(std::vector<PlannedLeg> legs, const TimingLaw& timing) {
  for (PlannedLeg& leg : legs) leg.timing = timing;
  return legs;
}

// The simulator's monitor checks the load; the crane's bodies (docs/compiler.md s.1b) are
// measured on the recorded samples by verify's own geometry: the tracking error of a fast
// execution can take the boom off the planned path into a box the load clears.
bool bodies_clear(const Artifact& artifact, const SimulationResult& r) {
  report::TrajectoryTable table;
  for (const TrajectorySample& s : r.samples) table.rows.push_back({s.time, s.x.head<4>(), Vector3::Zero()});
  verify::CraneGeometry crane{artifact.crane.boom_length, artifact.crane.rope_length, artifact.limits.load_radius};
  crane.boom_radius = artifact.bodies.boom_radius;
  crane.ballast_length = artifact.crane.ballast_length;
  crane.ballast_radius = artifact.bodies.ballast_radius;
  crane.hook_radius = artifact.bodies.hook_block ? artifact.bodies.hook_radius : 0.0;
  verify::Geometry geometry;
  for (const Box& b : artifact.limits.boxes) geometry.obstacles.push_back({b.name, {b}});
  for (const verify::Clearance& c : verify::verify_trajectory(table, "", crane, geometry).clearances)
    if (c.boom.value < 0.0 || c.ballast_arm.value < 0.0 || c.hook_block.value < 0.0) return false;
  return true;
}

bool safe(const Artifact& artifact, const SimulationResult& r) {
  return r.violations.empty() && !r.plant_failed && !r.infeasible_start && bodies_clear(artifact, r);
}

// The fastest safe speed of one profile. Safety is not monotone in the speed (a slow path
// lingers where the inner loop is weak: beyond 90 deg pitch the fixed gain is unstable), so
// a log-spaced scan over the bracket finds the fastest safe speed first, and bisection on
// log(speed) then refines it against the next faster scanned speed.
TimingCandidate search_profile(const CompiledSite& site, const Controller& controller, const CraneModel& plant,
                               const Scenario& scenario, const std::vector<PlannedLeg>& legs, TimingLaw law,
                               const ExecutionSearch& search, int& simulations) {
  auto run = [&](double speed, SimulationResult& out) {
    law.speed = speed;
    out = execute_plan(site, controller, plant, scenario, with_timing(legs, law));
    ++simulations;
    return safe(site.artifact, out);
  };
  TimingCandidate best;
  best.timing = law;
  best.timing.speed = 0.0;
  SimulationResult result, best_result;
  const int scan = std::max(search.scan, 2);
  double lo = -1.0, hi = -1.0;
  for (int i = scan - 1; i >= 0; --i) {  // fastest first: the first safe one is the answer
    const double speed = search.min_speed * std::pow(search.max_speed / search.min_speed, static_cast<double>(i) / (scan - 1));
    if (run(speed, result)) {
      lo = speed;
      best_result = result;
      break;
    }
    hi = speed;
  }
  if (lo < 0.0) return best;
  for (int i = 0; hi > 0.0 && i < search.bisections; ++i) {
    const double mid = std::sqrt(lo * hi);
    if (run(mid, result)) {
      lo = mid;
      best_result = result;
    } else {
      hi = mid;
    }
  }
  best.timing.speed = lo;
  best.safe = true;
  best.finish = maneuver_time(best_result);
  return best;
}

}  // namespace

double maneuver_time(const SimulationResult& result) {
  if (result.references.empty()) return -1.0;
  double total = 0.0;
  for (const ReferenceOutcome& r : result.references) {
    if (!r.reached) return -1.0;
    total += r.time_to_settled;
  }
  return total;
}

SimulationResult execute_plan(const CompiledSite& site, const Controller& controller, const CraneModel& plant,
                              const Scenario& scenario, const std::vector<PlannedLeg>& legs) {
  const Artifact& artifact = site.artifact;
  Scenario extended = scenario;
  for (const PlannedLeg& leg : legs) extended.duration += leg.timing.duration(leg.path.length());
  PathTracker tracker(legs, artifact.timing.governor_period());
  return simulate(plant, controller, extended, artifact.limits, site.simulation, &tracker);
}

ExecutionSearch quick_execution_search() {
  ExecutionSearch s;
  s.scan = 5;
  s.bisections = 3;
  s.accelerations = {0.1};
  return s;
}

ExecutedPlan execute_fastest(const CompiledSite& site, const Controller& controller, const CraneModel& plant,
                             const Scenario& scenario, const ScenarioPlan& plan, const ExecutionSearch& search) {
  const auto t0 = std::chrono::steady_clock::now();
  ExecutedPlan executed;
  const std::vector<PlannedLeg> legs = planned_legs(plan);
  std::vector<TimingLaw> laws;
  if (search.constant) laws.push_back({TimingLaw::Profile::constant, 0.0, 0.0});
  for (double a : search.accelerations) laws.push_back({TimingLaw::Profile::trapezoidal, 0.0, a});
  executed.candidates.resize(laws.size());
  std::vector<int> counts(laws.size(), 0);
  {
    // Profiles are independent: one thread each (the simulator shares nothing mutable).
    std::vector<std::thread> workers;
    for (std::size_t i = 0; i < laws.size(); ++i)
      workers.emplace_back([&, i] {
        executed.candidates[i] = search_profile(site, controller, plant, scenario, legs, laws[i], search, counts[i]);
      });
    for (std::thread& w : workers) w.join();
  }
  for (int c : counts) executed.simulations += c;
  // Safe first, then the earliest finish (a safe run that never settles ranks last).
  const TimingCandidate* chosen = nullptr;
  auto rank = [](const TimingCandidate& c) { return c.finish < 0.0 ? 1e300 : c.finish; };
  for (const TimingCandidate& c : executed.candidates)
    if (c.safe && (chosen == nullptr || rank(c) < rank(*chosen))) chosen = &c;
  if (chosen != nullptr) {
    executed.safe = true;
    executed.timing = chosen->timing;
    executed.legs = with_timing(legs, chosen->timing);
    executed.result = execute_plan(site, controller, plant, scenario, executed.legs);
    ++executed.simulations;
  }
  executed.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return executed;
}

AssistOptions default_assist(const Artifact& artifact) {
  AssistOptions options;
  options.plan.planner = PlannerKind::rrtstar;
  options.plan.seed = 1;
  options.plan.iterations = 3000;
  options.plan.map.clearance = artifact.erg.delta;
  return options;
}

SimulationResult govern_along_plan(const CompiledSite& site, const Controller& controller, const CraneModel& plant,
                                   const Scenario& scenario, const ScenarioPlan& plan, double lookahead) {
  const Artifact& artifact = site.artifact;
  AssistedGovernor governor(artifact, planned_legs(plan), lookahead);
  return simulate(plant, controller, scenario, artifact.limits, site.simulation, &governor);
}

}  // namespace boomgov::planner
