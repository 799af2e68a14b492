// Plant and inner loop: one RK4 step, and the whole 120 s paper scenario ungoverned at 1 kHz.
#include <benchmark/benchmark.h>

#include <numbers>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/runtime/integrator.hpp"
#include "boomgov/simulation/simulator.hpp"

namespace boomgov {
namespace {

void BM_Rk4Step(benchmark::State& state) {
  const CraneModel model{CraneParameters{}, state.range(0) == 0 ? PlantModel::exact : PlantModel::paper};
  Vector8 x;
  x << 0.05, -0.03, 1.2, 0.4, 0.1, 0.1, -0.2, 0.3;
  const Vector2 u(-60.0, 5.0);
  for (auto _ : state) {
    Vector8 y = x;
    benchmark::DoNotOptimize(rk4_step(model, y, u, 1e-3));
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_Rk4Step)->Arg(0)->Arg(1)->ArgName("paper_kinematics");

void BM_PaperScenarioUngoverned(benchmark::State& state) {
  const Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  const Controller controller = design_controller(site);
  const SafetyLimits limits = safety_limits(site);
  const Scenario& scenario = *site.find_scenario("paper");
  for (auto _ : state) {
    const SimulationResult r = simulate(crane_model(site, PlantModel::exact), controller, scenario, limits, site.simulation, nullptr);
    benchmark::DoNotOptimize(r.peak_theta1);
  }
}
BENCHMARK(BM_PaperScenarioUngoverned)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace boomgov

BENCHMARK_MAIN();
