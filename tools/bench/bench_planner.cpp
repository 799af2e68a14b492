// The governor against the planners for the same maneuver (the paper scenario, both legs), in
// one run: the governor's online cost per step beside each planner's offline planning time,
// the timing search that makes a plan executable, and the online cost of following a plan.
#include <benchmark/benchmark.h>

#include "boomgov/planner/plan_execution.hpp"
#include "paper_run.hpp"

namespace boomgov {
namespace {

using bench::paper_artifact;
using bench::paper_site;
using bench::Sample;
const Scenario& paper_scenario() { return *paper_site().find_scenario("paper"); }
const std::vector<Sample>& governed_samples() { return bench::paper_samples(); }

void BM_Online_ErgStep(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a);
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = governed_samples()[i++ % governed_samples().size()];
    state.PauseTiming();
    erg.reset(s.x, s.v);
    state.ResumeTiming();
    benchmark::DoNotOptimize(erg.step(s.x, s.r));
  }
}
BENCHMARK(BM_Online_ErgStep);

planner::ScenarioPlan plan_of(planner::PlannerKind kind) {
  planner::PlanRequest request;
  request.planner = kind;
  return planner::plan_scenario(paper_artifact(), paper_scenario(), request);
}

void BM_Online_AssistedErgStep(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  const planner::AssistOptions assist = planner::default_assist(a);
  const planner::ScenarioPlan plan = planner::plan_scenario(a, paper_scenario(), assist.plan);
  AssistedGovernor governor(a, planner::planned_legs(plan), assist.lookahead);
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = governed_samples()[i++ % governed_samples().size()];
    state.PauseTiming();
    governor.reset(s.x, s.v);
    state.ResumeTiming();
    benchmark::DoNotOptimize(governor.step(s.x, s.r));
  }
}
BENCHMARK(BM_Online_AssistedErgStep);

void BM_Online_PathTrackerStep(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  std::vector<PlannedLeg> legs = planner::planned_legs(plan_of(planner::PlannerKind::rrtstar));
  for (PlannedLeg& l : legs) l.timing = {TimingLaw::Profile::trapezoidal, 0.5, 0.05};
  PathTracker tracker(legs, a.timing.governor_period());
  const Vector2 goal = legs.front().target;
  std::size_t i = 0;
  for (auto _ : state) {
    if (i++ % 2000 == 0) tracker.reset(paper_scenario().initial_state, legs.front().path.start());
    benchmark::DoNotOptimize(tracker.step(paper_scenario().initial_state, goal));
  }
}
BENCHMARK(BM_Online_PathTrackerStep);

// Planning both legs with the default 4000 iterations (PRM*: milestones), in the forked child
// that makes it reproducible (its fork is part of what a user waits for).
void BM_Offline_Plan(benchmark::State& state) {
  const auto kind = static_cast<planner::PlannerKind>(state.range(0));
  state.SetLabel(planner::ompl_planner_name(kind));
  for (auto _ : state) {
    const planner::ScenarioPlan plan = plan_of(kind);
    if (!plan.solved) state.SkipWithError("no plan");
    benchmark::DoNotOptimize(plan.legs.data());
  }
}
BENCHMARK(BM_Offline_Plan)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

// The timing search of `boomgov plan` (default: 6 profiles, 14 runs each, threads per profile).
void BM_Offline_TimingSearch(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  const planner::ScenarioPlan plan = plan_of(planner::PlannerKind::rrtstar);
  for (auto _ : state) {
    const planner::ExecutedPlan e = planner::execute_fastest(paper_site(), a.controller(), CraneModel{a.crane, PlantModel::exact}, paper_scenario(),
                                                             plan, planner::ExecutionSearch{});
    benchmark::DoNotOptimize(e.timing.speed);
    state.counters["simulations"] = e.simulations;
  }
}
BENCHMARK(BM_Offline_TimingSearch)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace
}  // namespace boomgov

BENCHMARK_MAIN();
