// The governor on the paper's site: DSM + navigation field alone, a full step with the one-step
// prediction, and the whole governed 120 s scenario with the plant at 1 kHz.
#include <benchmark/benchmark.h>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"

namespace boomgov {
namespace {

const Artifact& paper_artifact() {
  static const Artifact artifact = [] {
    CompileReport report;
    return compile_site(load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml"), report);
  }();
  return artifact;
}

// The (x, v, r) of every governor step of the governed paper run: the benchmarks cycle through
// them, so the figures are those of the scenario, near the obstacles and far from them.
struct Sample {
  Vector8 x;
  Vector2 v, r;
};
const std::vector<Sample>& paper_samples() {
  static const std::vector<Sample> samples = [] {
    const Artifact& a = paper_artifact();
    const Controller controller = a.controller();
    ExplicitReferenceGovernor erg(a, controller, CraneModel{a.crane, a.design_kinematics});
    const SimulationResult r = simulate(CraneModel{a.crane, PlantModel::exact}, controller, *a.find_scenario("paper"),
                                        a.limits, a.simulation, &erg);
    std::vector<Sample> out;
    for (const TrajectorySample& s : r.samples) out.push_back({s.x, s.applied, s.requested});
    return out;
  }();
  return samples;
}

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
