// boomgov verify: replay a trajectory.csv against the original boxes or an octree's voxels.
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

#include "boomgov/compiler/octree.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/report/trajectory_reader.hpp"
#include "boomgov/verify/verify.hpp"
#include "commands.hpp"
#include "output_directory.hpp"

namespace boomgov::cli {
namespace {

struct VerifyOptions {
  std::string trajectory;
  std::string site;
  std::string octomap;
  std::string output;
  bool output_given = false;
};

verify::Geometry site_geometry(const Site& site) {
  verify::Geometry g;
  g.source = site.path;
  g.ground_z = site.ground_z;
  const std::size_t scanned = site.scan ? site.scan->result.boxes.size() : 0;
  const std::size_t listed = site.obstacles.size() - scanned;
  for (std::size_t i = 0; i < listed; ++i) g.obstacles.push_back({site.obstacles[i].name, {site.obstacles[i]}});
  if (scanned > 0)  // the scan's merged voxels are one obstacle, as scanned
    g.obstacles.push_back({site.scan->settings.name, {site.obstacles.begin() + static_cast<long>(listed), site.obstacles.end()}});
  return g;
}

verify::Geometry octree_geometry(const std::string& path, const Site& site) {
  OctreeBoxSettings settings;
  settings.unknown = UnknownSpace::free;  // the occupied voxels as they are
  settings.max_boxes = std::numeric_limits<std::size_t>::max();
  settings.min_fill = 1.0;        // boxes hold occupied voxels only
  settings.close_gaps = false;  // exact union, never coarsened
  const OctreeBoxes boxes = octree_boxes(read_octree_file(path), settings);
  verify::Geometry g;
  g.source = path;
  g.ground_z = site.ground_z;
  g.obstacles.push_back({"occupied voxels", boxes.boxes});
  return g;
}

void run_verify(const VerifyOptions& o) {
  const bool to_file = o.output.size() > 5 && o.output.substr(o.output.size() - 5) == ".json";
  const std::string report_path = to_file || o.output.empty() ? o.output : (std::filesystem::path(o.output) / "verify.json").string();
  if (o.output_given) check_outputs({o.trajectory, o.site, o.octomap}, {{"-o", report_path}});
  std::string text, error;
  if (!read_regular_file(o.trajectory, "trajectory", kMaxTrajectoryBytes, text, error)) throw InputError(error);
  // A trajectory.csv of a result set must be the one its manifest lists (not one of another run).
  const std::string mixed = manifest_mismatch(std::filesystem::path(o.trajectory).parent_path().string(),
                                              std::filesystem::path(o.trajectory).filename().string(), text);
  if (!mixed.empty()) throw InputError(mixed);
  report::TrajectoryTable table;
  try {
    table = report::parse_trajectory_csv(text, o.trajectory);
  } catch (const report::TrajectoryFormatError& e) {
    throw InputError(e.what());
  }
  const Site site = load_site(o.site);
  const verify::Geometry geometry = o.octomap.empty() ? site_geometry(site) : octree_geometry(o.octomap, site);
  verify::CraneGeometry crane{site.crane.boom_length, site.crane.rope_length, site.load_radius};
  crane.boom_radius = site.bodies.boom_radius;
  crane.ballast_length = site.crane.ballast_length;
  crane.ballast_radius = site.bodies.ballast_radius;
  crane.hook_radius = site.bodies.hook_block ? site.bodies.hook_radius : 0.0;
  const verify::Report report = verify::verify_trajectory(table, o.trajectory, crane, geometry);
  if (o.output_given) write_files({{report_path, verify::report_json(report)}});
  std::cout << verify::summary_line(report) << "\n";
  if (!report.clear()) throw ExitStatus{kExitIntrusion};
  if (!report.certified()) throw ExitStatus{kExitNotCertified};
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand("verify", "Replay a trajectory.csv and measure the load, rope, boom, ballast arm and hook block against the original geometry (exit 3 on intrusion)");
  cmd->add_option("trajectory", o->trajectory, "trajectory.csv written by 'boomgov run'")->required();
  cmd->add_option("--site", o->site, "Site file: its crane, load radius and ground; its boxes unless --octomap is given")->required();
  cmd->add_option("--octomap", o->octomap, "Measure against this octree's occupied voxels instead of the site's boxes (.bt/.ot)");
  cmd->add_option("-o,--output", o->output, "JSON report: a FILE.json, or a directory to write verify.json in");
  cmd->callback([o, cmd] {
    o->output_given = cmd->get_option("-o")->count() > 0;
    run_verify(*o);
  });
}

}  // namespace boomgov::cli
