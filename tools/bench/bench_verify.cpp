// Scanned sites and replay verification: compiling the scanned paper site (5 cm octree,
// sites/mason_wall_scan.yaml, octree read and merged included), and boomgov verify's work on a
// 120 s trajectory sampled at 1 kHz (CSV parsing included) against the paper's boxes.
#include <benchmark/benchmark.h>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/report/run_report.hpp"
#include "boomgov/report/trajectory_reader.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/verify/verify_files.hpp"

namespace boomgov {
namespace {

const std::string kSites = std::string(BOOMGOV_SOURCE_DIR) + "/sites/";

void BM_CompileScannedPaperSite(benchmark::State& state) {
  CompileReport report;
  std::size_t boxes = 0, pieces = 0;
  for (auto _ : state) {
    const Site site = load_site(kSites + "mason_wall_scan.yaml");
    boxes = site.obstacles.size();
    pieces = compile_site(site, report).artifact.polygons.size();
  }
  state.counters["boxes"] = static_cast<double>(boxes);
  state.counters["pieces"] = static_cast<double>(pieces);
}
BENCHMARK(BM_CompileScannedPaperSite)->Unit(benchmark::kMillisecond);

// The governed paper run, every plant step recorded (1 kHz, 120 001 rows), as trajectory.csv.
const std::string& paper_csv_1khz() {
  static const std::string csv = [] {
    CompileReport report;
    const CompiledSite site = compile_site(load_site(kSites + "mason_wall.yaml"), report);
    const Artifact& a = site.artifact;
    const Controller controller = a.controller();
    ExplicitReferenceGovernor erg(a);
    SimulationSettings settings = site.simulation;
    settings.record_every = 1;
    return report::trajectory_csv(simulate(CraneModel{a.crane, PlantModel::exact}, controller, *site.find_scenario("paper"),
                                           a.limits, settings, &erg));
  }();
  return csv;
}

void BM_Verify120sAt1kHz(benchmark::State& state) {
  const Site site = load_site(kSites + "mason_wall.yaml");
  const verify::Geometry g = verify::site_geometry(site);
  const verify::CraneGeometry crane{site.crane.boom_length, site.crane.rope_length, site.load_radius};
  const std::string& csv = paper_csv_1khz();
  std::size_t samples = 0;
  for (auto _ : state) {
    const report::TrajectoryTable t = report::parse_trajectory_csv(csv, "trajectory.csv");
    const verify::Report r = verify::verify_trajectory(t, "trajectory.csv", crane, g);
    samples = r.samples;
    benchmark::DoNotOptimize(r.clearances.data());
  }
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_Verify120sAt1kHz)->Unit(benchmark::kMillisecond);

// The same against the scanned site's octree, its occupied voxels merged exactly (as
// `boomgov verify --octomap` does): thousands of boxes.
void BM_Verify120sAt1kHzAgainstScanVoxels(benchmark::State& state) {
  const Site site = load_site(kSites + "mason_wall.yaml");
  const verify::Geometry g = verify::octree_geometry(kSites + "mason_wall_scan.bt", site);
  const verify::CraneGeometry crane{site.crane.boom_length, site.crane.rope_length, site.load_radius};
  const std::string& csv = paper_csv_1khz();
  for (auto _ : state) {
    const verify::Report r = verify::verify_trajectory(report::parse_trajectory_csv(csv, "trajectory.csv"), "trajectory.csv", crane, g);
    benchmark::DoNotOptimize(r.clearances.data());
  }
  state.counters["boxes"] = static_cast<double>(g.obstacles[0].parts.size());
}
BENCHMARK(BM_Verify120sAt1kHzAgainstScanVoxels)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace boomgov

BENCHMARK_MAIN();
