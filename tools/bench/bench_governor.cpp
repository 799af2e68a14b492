// The governor on the paper's site: DSM + navigation field alone, a full step with the one-step
// prediction, and the whole governed 120 s scenario with the plant at 1 kHz.
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>

#include "boomgov/runtime/constraint_set.hpp"
#include "paper_run.hpp"

namespace boomgov {
namespace {

using bench::paper_artifact;
using bench::paper_site;
using bench::paper_samples;
using bench::Sample;

// The margin + field of one governor step, cycling through the recorded steps.
void margin_and_field(benchmark::State& state, const ExplicitReferenceGovernor& erg, const std::vector<Sample>& samples) {
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    int limiting = -1, repelling = -1;
    benchmark::DoNotOptimize(erg.safety_margin(s.x, s.v, limiting));
    benchmark::DoNotOptimize(erg.navigation_field(s.r, s.v, repelling));
  }
}

void BM_SafetyMarginAndNavigationField(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a);
  margin_and_field(state, erg, paper_samples());
  state.counters["constraints"] = static_cast<double>(a.constraints.size() + a.edges.size());
}
BENCHMARK(BM_SafetyMarginAndNavigationField);

void BM_GovernorStepWithPrediction(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a);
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

// The same with integral action: the augmented margin (5 x 5 blocks) and the prediction of xi,
// on the states of that site's own governed run.
void BM_GovernorStepWithPredictionIntegral(benchmark::State& state) {
  const Artifact& a = bench::integral_paper_site().artifact;
  ExplicitReferenceGovernor erg(a);
  const std::vector<Sample>& samples = bench::integral_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    state.PauseTiming();
    erg.reset(s.x, s.v);
    state.ResumeTiming();
    benchmark::DoNotOptimize(erg.step(s.x, s.xi, s.r));
  }
}
BENCHMARK(BM_GovernorStepWithPredictionIntegral);

// The margin + field with the integrator's state, on the integral paper run's steps.
void margin_and_field_integral(benchmark::State& state, const ExplicitReferenceGovernor& erg) {
  const std::vector<Sample>& samples = bench::integral_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    int limiting = -1, repelling = -1;
    benchmark::DoNotOptimize(erg.safety_margin(s.x, s.xi, s.v, limiting));
    benchmark::DoNotOptimize(erg.navigation_field(s.r, s.v, repelling));
  }
}

void BM_SafetyMarginAndNavigationFieldIntegral(benchmark::State& state) {
  margin_and_field_integral(state, ExplicitReferenceGovernor(bench::integral_paper_site().artifact));
}
BENCHMARK(BM_SafetyMarginAndNavigationFieldIntegral);

// reset + step as one timed pair, without PauseTiming (which costs about a microsecond itself):
// the C++ side of tools/bench/bench_python.py, which times the same pair through Python.
void BM_GovernorResetAndStep(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a);
  const std::vector<Sample>& samples = paper_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(erg.reset(s.x, s.v));
    benchmark::DoNotOptimize(erg.step(s.x, s.r));
  }
}
BENCHMARK(BM_GovernorResetAndStep);

// The same steps with the torque limit of sites/mason_wall_torque.yaml (docs/erg.md, "Torque
// limits"): the margin and the field evaluate its two constraints through the controller.
const Artifact& torque_artifact() {
  static const Artifact artifact = [] {
    CompileReport report;
    return compile_site(load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall_torque.yaml"), report).artifact;
  }();
  return artifact;
}

void BM_SafetyMarginAndNavigationFieldTorqueLimited(benchmark::State& state) {
  ExplicitReferenceGovernor erg(torque_artifact());
  margin_and_field(state, erg, paper_samples());
}
BENCHMARK(BM_SafetyMarginAndNavigationFieldTorqueLimited);

// The torque-limited site with integral action: the torque rows on the augmented state (x, xi).
void BM_SafetyMarginAndNavigationFieldTorqueLimitedIntegral(benchmark::State& state) {
  static const Artifact artifact = [] {
    Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall_torque.yaml");
    site.controller.weights.integral = kDefaultIntegralWeights;
    CompileReport report;
    return compile_site(site, report).artifact;
  }();
  margin_and_field_integral(state, ExplicitReferenceGovernor(artifact));
}
BENCHMARK(BM_SafetyMarginAndNavigationFieldTorqueLimitedIntegral);

// The same steps with the paper's Lyapunov scheme (compiler.lyapunov: design_pitch): every
// constraint's own P, where the default (the pitch table, BM_SafetyMarginAndNavigationField)
// also finds the node serving v (a binary search over 25 nodes) and its scalings.
const Artifact& design_pitch_artifact() {
  static const Artifact artifact = [] {
    Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
    site.compiler.pitch_table = false;
    CompileReport report;
    return compile_site(site, report).artifact;
  }();
  return artifact;
}

void BM_SafetyMarginAndNavigationFieldDesignPitch(benchmark::State& state) {
  ExplicitReferenceGovernor erg(design_pitch_artifact());
  margin_and_field(state, erg, paper_samples());
}
BENCHMARK(BM_SafetyMarginAndNavigationFieldDesignPitch);

// Every shipped site, on the steps of its first scenario's governed run (issue 15 item 6: the
// margin + field median <= 1 us on every one).
const char* const kShippedSites[] = {"mason_wall", "mason_wall_scan", "mason_wall_torque", "screen_wall",
                                     "yard_behind", "tower_mast", "building_corner"};

void BM_SafetyMarginAndNavigationFieldOnSite(benchmark::State& state) {
  const std::string name = kShippedSites[state.range(0)];
  CompileReport report;
  const CompiledSite site = compile_site(load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/" + name + ".yaml"), report);
  const std::vector<Sample> samples = bench::governed_samples(site, site.scenarios.front().name);
  margin_and_field(state, ExplicitReferenceGovernor(site.artifact), samples);
  state.SetLabel(name);
  state.counters["polygons"] = static_cast<double>(site.artifact.polygons.size());
}
BENCHMARK(BM_SafetyMarginAndNavigationFieldOnSite)->DenseRange(0, 6);

void BM_GovernorResetAndStepTorqueLimited(benchmark::State& state) {
  ExplicitReferenceGovernor erg(torque_artifact());
  const std::vector<Sample>& samples = paper_samples();
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = samples[i++ % samples.size()];
    benchmark::DoNotOptimize(erg.reset(s.x, s.v));
    benchmark::DoNotOptimize(erg.step(s.x, s.r));
  }
}
BENCHMARK(BM_GovernorResetAndStepTorqueLimited);

// One predictive margin (erg.margin: predictive, erg.k 100, the 2 s horizon at the 1 ms plant
// step: issue 15 item 6's "predictive step"), as the start's margin (reset), on the steps of the
// predictive run of the paper's site and of its scan where v moves (at rest the prediction stops
// early). A governor step makes one for the margin and one per candidate tried.
struct PredictiveRun {
  CompiledSite site;
  std::vector<Sample> moving;
};
const PredictiveRun& predictive_run(int index) {
  static const char* const kSites[] = {"mason_wall", "mason_wall_scan"};
  static PredictiveRun runs[2];  // built once: each repetition calls the benchmark again
  PredictiveRun& run = runs[index];
  if (run.moving.empty()) {
    Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/" + kSites[index] + ".yaml");
    site.erg.margin = SafetyMarginKind::predictive;
    site.erg.k = 100.0;
    CompileReport report;
    run.site = compile_site(site, report);
    for (const Sample& s : bench::governed_samples(run.site))
      if (s.v != s.r) run.moving.push_back(s);
  }
  return run;
}

void BM_PredictiveMargin(benchmark::State& state) {
  const PredictiveRun& run = predictive_run(static_cast<int>(state.range(0)));
  const std::vector<Sample>& moving = run.moving;
  ExplicitReferenceGovernor erg(run.site.artifact);
  std::size_t i = 0;
  for (auto _ : state) {
    const Sample& s = moving[i++ % moving.size()];
    benchmark::DoNotOptimize(erg.reset(s.x, s.v));
  }
  state.SetLabel(run.site.artifact.site_name);
}
BENCHMARK(BM_PredictiveMargin)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);

void BM_PaperScenarioGoverned(benchmark::State& state) {
  const Artifact& a = paper_artifact();
  const Controller controller = a.controller();
  const Scenario& scenario = *paper_site().find_scenario("paper");
  for (auto _ : state) {
    ExplicitReferenceGovernor erg(a);
    const SimulationResult r = simulate(CraneModel{a.crane, PlantModel::exact}, controller, scenario, a.limits, paper_site().simulation, &erg);
    benchmark::DoNotOptimize(r.peak_theta1);
  }
}
BENCHMARK(BM_PaperScenarioGoverned)->Unit(benchmark::kMillisecond);

// The dynamic safety margin's worst case against the size of the constraint set (the
// compile-time period check, docs/performance.md): generated sites of N boxes (as
// bench_compiler's), states far from equilibrium so that the grid cannot skip any polygon
// (every half-plane evaluated: what a governor step costs at worst, once per step).
void BM_MarginEveryPolygon(benchmark::State& state) {
  const Artifact& base = paper_artifact();
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.obstacles.clear();
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> azimuth(-std::numbers::pi, std::numbers::pi), radius(0.8, 2.6), size(0.1, 0.6),
      height(-2.2, 0.8), yaw(0.0, std::numbers::pi / 2);
  for (int i = 0; i < state.range(0); ++i) {
    const double az = azimuth(rng), r = radius(rng), sx = size(rng), sy = size(rng), sz = size(rng), z = height(rng);
    Box b;
    b.name = "box" + std::to_string(i);
    b.min = Vector3(r * std::cos(az) - sx / 2, r * std::sin(az) - sy / 2, z);
    b.max = Vector3(r * std::cos(az) + sx / 2, r * std::sin(az) + sy / 2, z + sz);
    b.yaw = yaw(rng);
    site.obstacles.push_back(b);
  }
  site.scenarios.resize(1);
  site.scenarios[0].references.resize(1);
  site.scenarios[0].initial_state = Vector8::Zero();
  site.scenarios[0].initial_state(2) = base.limits.theta3_min;
  site.scenarios[0].references[0].target = Vector2(base.limits.theta3_min, 0.0);
  CompileReport report;
  Artifact a;
  try {
    a = compile_site(site, report).artifact;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const ConstraintSet set(a);
  std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), slew(-std::numbers::pi, std::numbers::pi);
  std::vector<std::pair<Vector8, Vector2>> samples(256);
  std::size_t all = 0;
  for (auto& [x, v] : samples) {
    v = Vector2(pitch(rng), slew(rng));
    x = Vector8::Zero();
    x(2) = v(0), x(3) = v(1), x(6) = 2.0, x(7) = 2.0;  // fast: a large Lyapunov bound
    int limiting = -1;
    ConstraintSet::Evaluated evaluated;
    set.margin(x, v, limiting, evaluated);
    all += evaluated.all;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [x, v] = samples[i++ % samples.size()];
    int limiting = -1;
    ConstraintSet::Evaluated evaluated;
    benchmark::DoNotOptimize(set.margin(x, v, limiting, evaluated));
  }
  const double half_planes = static_cast<double>(a.constraints.size() + a.edges.size());
  state.counters["half_planes"] = half_planes;
  state.counters["every_polygon_share"] = static_cast<double>(all) / static_cast<double>(samples.size());
  state.counters["ns_per_half_plane"] = benchmark::Counter(half_planes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetComplexityN(static_cast<benchmark::IterationCount>(half_planes));
}
BENCHMARK(BM_MarginEveryPolygon)->Arg(10)->Arg(100)->Arg(400)->Arg(1600)->Unit(benchmark::kMicrosecond)->Complexity();

}  // namespace
}  // namespace boomgov

BENCHMARK_MAIN();
