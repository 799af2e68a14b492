// The governor on the paper's site: DSM + navigation field alone, a full step with the one-step
// prediction, and the whole governed 120 s scenario with the plant at 1 kHz.
#include <benchmark/benchmark.h>

#include "paper_run.hpp"

namespace boomgov {
namespace {

using bench::paper_artifact;
using bench::paper_samples;
using bench::Sample;

void BM_SafetyMarginAndNavigationField(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a, a.controller(), CraneModel{a.crane, a.design_kinematics});
  const std::vector<Sample>& samples = paper_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    int limiting = -1;
    benchmark::DoNotOptimize(erg.safety_margin(s.x, s.v, limiting));
    benchmark::DoNotOptimize(erg.navigation_field(s.r, s.v));
  }
  state.counters["constraints"] = static_cast<double>(a.constraints.size() + a.edges.size());
}
BENCHMARK(BM_SafetyMarginAndNavigationField);

void BM_GovernorStepWithPrediction(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a, a.controller(), CraneModel{a.crane, a.design_kinematics});
  const std::vector<Sample>& samples = paper_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    state.PauseTiming();
    erg.reset(s.x, s.v);
    state.ResumeTiming();
    benchmark::DoNotOptimize(erg.step(s.x, s.r));
  }
}
BENCHMARK(BM_GovernorStepWithPrediction);

// reset + step as one timed pair, without PauseTiming (which costs about a microsecond itself):
// the C++ side of tools/bench/bench_python.py, which times the same pair through Python.
void BM_GovernorResetAndStep(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a, a.controller(), CraneModel{a.crane, a.design_kinematics});
  const std::vector<Sample>& samples = paper_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(erg.reset(s.x, s.v));
    benchmark::DoNotOptimize(erg.step(s.x, s.r));
  }
}
BENCHMARK(BM_GovernorResetAndStep);

void BM_PaperScenarioGoverned(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  const Controller controller = a.controller();
  const Scenario& scenario = *a.find_scenario("paper");
  for (auto _ : state) {
    ExplicitReferenceGovernor erg(a, controller, CraneModel{a.crane, a.design_kinematics});
    const SimulationResult r = simulate(CraneModel{a.crane, PlantModel::exact}, controller, scenario, a.limits, a.simulation, &erg);
    benchmark::DoNotOptimize(r.peak_theta1);
  }
}
BENCHMARK(BM_PaperScenarioGoverned)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace boomgov

BENCHMARK_MAIN();
