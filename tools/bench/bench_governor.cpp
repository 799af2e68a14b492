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

// A state on the way to reference 1: swinging, slewing, near the wall.
Vector8 moving_state() {
  Vector8 x;
  x << 0.03, -0.02, 1.75, 1.2, 0.05, -0.04, -0.2, -0.5;
  return x;
}

void BM_SafetyMarginAndNavigationField(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a, a.controller(), CraneModel{a.crane, a.design_kinematics});
  const Vector8 x = moving_state();
  const Vector2 v(1.76, 1.25), r = a.scenarios[0].references[0].target;
  for (auto _ : state) {
    int limiting = -1;
    benchmark::DoNotOptimize(erg.safety_margin(x, v, limiting));
    benchmark::DoNotOptimize(erg.navigation_field(r, v));
  }
  state.counters["constraints"] = static_cast<double>(a.constraints.size() + a.edges.size());
}
BENCHMARK(BM_SafetyMarginAndNavigationField);

void BM_GovernorStepWithPrediction(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a, a.controller(), CraneModel{a.crane, a.design_kinematics});
  const Vector8 x = moving_state();
  const Vector2 r = a.scenarios[0].references[0].target;
  for (auto _ : state) {
    state.PauseTiming();
    erg.reset(x, Vector2(1.76, 1.25));
    state.ResumeTiming();
    benchmark::DoNotOptimize(erg.step(x, r));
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
