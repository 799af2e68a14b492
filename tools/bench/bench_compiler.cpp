// The compiler: the paper's site, and generated sites of 1..200 boxes (growth with the count);
// with and without the crane's body families (docs/compiler.md s.1b).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"

namespace boomgov {
namespace {

void BM_CompilePaperSite(benchmark::State& state) {
  const Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  CompileReport report;
  for (auto _ : state) benchmark::DoNotOptimize(compile_site(site, report).artifact.edges.size());
  state.counters["pieces"] = static_cast<double>(compile_site(site, report).artifact.polygons.size());
  state.counters["embedding_ms"] = report.seconds_embedding * 1e3;
  state.counters["lyapunov_ms"] = report.seconds_lyapunov * 1e3;
  state.counters["certify_ms"] = report.seconds_certify * 1e3;
}
BENCHMARK(BM_CompilePaperSite)->Unit(benchmark::kMillisecond);

std::size_t body_pieces(const Artifact& a) {
  std::size_t n = 0;
  for (const PolygonConstraint& p : a.polygons) n += p.family != ImageFamily::load ? 1 : 0;
  return n;
}

// The same without the boom's, hook block's and ballast arm's images (compiler.body_images: false):
// what the body families cost.
void BM_CompilePaperSiteLoadImagesOnly(benchmark::State& state) {
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.compiler.body_images = false;
  CompileReport report;
  for (auto _ : state) benchmark::DoNotOptimize(compile_site(site, report).artifact.edges.size());
  state.counters["pieces"] = static_cast<double>(compile_site(site, report).artifact.polygons.size());
  state.counters["embedding_ms"] = report.seconds_embedding * 1e3;
}
BENCHMARK(BM_CompilePaperSiteLoadImagesOnly)->Unit(benchmark::kMillisecond);

// Boxes of 0.1-0.6 m scattered around the crane (0.8-2.6 m from the pivot, any azimuth),
// seeded: the same site for every run.
Site generated_site(int boxes) {
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.scenarios.clear();
  site.obstacles.clear();
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> azimuth(-std::numbers::pi, std::numbers::pi), radius(0.8, 2.6), size(0.1, 0.6),
      height(-2.2, 0.8), yaw(0.0, std::numbers::pi / 2);
  for (int i = 0; i < boxes; ++i) {
    const double a = azimuth(rng), r = radius(rng), sx = size(rng), sy = size(rng), sz = size(rng), z = height(rng);
    Box b;
    b.name = "box" + std::to_string(i);
    b.min = Vector3(r * std::cos(a) - sx / 2, r * std::sin(a) - sy / 2, z);
    b.max = Vector3(r * std::cos(a) + sx / 2, r * std::sin(a) + sy / 2, z + sz);
    b.yaw = yaw(rng);
    site.obstacles.push_back(b);
  }
  return site;
}

void BM_CompileGeneratedSite(benchmark::State& state) {
  const Site site = generated_site(static_cast<int>(state.range(0)));
  CompileReport report;
  std::size_t pieces = 0;
  std::size_t bodies = 0;
  for (auto _ : state) {
    const Artifact a = compile_site(site, report).artifact;
    pieces = a.polygons.size();
    bodies = body_pieces(a);
  }
  state.counters["pieces"] = static_cast<double>(pieces);
  state.counters["body_pieces"] = static_cast<double>(bodies);
  state.counters["embedding_ms"] = report.seconds_embedding * 1e3;
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_CompileGeneratedSite)->Arg(1)->Arg(10)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->Complexity();

void BM_CompileGeneratedSiteLoadImagesOnly(benchmark::State& state) {
  Site site = generated_site(static_cast<int>(state.range(0)));
  site.compiler.body_images = false;
  CompileReport report;
  std::size_t pieces = 0;
  for (auto _ : state) pieces = compile_site(site, report).artifact.polygons.size();
  state.counters["pieces"] = static_cast<double>(pieces);
  state.counters["embedding_ms"] = report.seconds_embedding * 1e3;
}
BENCHMARK(BM_CompileGeneratedSiteLoadImagesOnly)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace boomgov

BENCHMARK_MAIN();
