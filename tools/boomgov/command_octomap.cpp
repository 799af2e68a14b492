// boomgov octomap: a site's boxes, a point cloud, or a synthetic scan of a site, as an OctoMap .bt.
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "boomgov/compiler/octree.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "commands.hpp"
#include "output_directory.hpp"

namespace boomgov::cli {
namespace {

struct OctomapOptions {
  std::string site;
  std::string points;
  std::vector<double> origin;
  std::string output;
  double resolution = 0.05;
  std::vector<double> scan_from;
  std::string points_out;
  double spacing = 0.04, noise = 0.005;
  std::uint64_t seed = 1;
};

std::string read_text(const std::string& path, const std::string& what) {
  std::string text, error;
  if (!read_regular_file(path, what, kMaxPointCloudBytes, text, error)) throw InputError(error);
  return text;
}

Vector3 vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

void octomap(const OctomapOptions& o) {
  if (o.site.empty() == o.points.empty()) throw InputError("octomap: give a site file or --points CLOUD.xyz (one of them)");
  if (!o.scan_from.empty() && o.site.empty()) throw InputError("octomap: --scan-from: needs a site file to scan");
  if (!o.points_out.empty() && o.scan_from.empty()) throw InputError("octomap: --points-out: only with --scan-from");
  if (!o.origin.empty() && o.points.empty()) throw InputError("octomap: --origin: only with --points");
  if (!(o.resolution >= 0.005 && o.resolution <= 10.0)) throw InputError("octomap: --resolution: must lie in [0.005, 10] m");
  std::vector<OutputPath> outputs{{"-o", o.output}};
  if (!o.points_out.empty()) outputs.push_back({"--points-out", o.points_out});
  check_outputs({o.site, o.points}, outputs);
  std::vector<std::pair<std::string, std::string>> files;
  std::string what;
  if (!o.points.empty()) {
    const std::vector<Vector3> cloud = parse_point_cloud(read_text(o.points, "point cloud"), o.points);
    std::optional<Vector3> origin;
    if (!o.origin.empty()) origin = vector3(o.origin);
    files.push_back({o.output, octree_from_points(cloud, origin, o.resolution)});
    what = std::to_string(cloud.size()) + " points" + (origin ? ", rays from the origin" : ", no rays");
  } else {
    const Site site = load_site(o.site);
    if (site.obstacles.empty()) throw InputError(o.site + ": obstacles: the site has no box to write");
    if (o.scan_from.empty()) {
      files.push_back({o.output, octree_from_boxes(site.obstacles, o.resolution)});
      what = std::to_string(site.obstacles.size()) + " boxes";
    } else {
      if (!(o.spacing > 0.001) || !(o.noise >= 0.0)) throw InputError("octomap: --spacing/--noise: spacing > 1 mm, noise >= 0");
      SyntheticScanSettings s;
      s.scanner = vector3(o.scan_from);
      s.spacing = o.spacing;
      s.noise = o.noise;
      s.seed = o.seed;
      s.ground_z = site.ground_z;
      const std::vector<Vector3> cloud = synthetic_scan(site.obstacles, s);
      if (cloud.empty()) throw InputError("octomap: --scan-from: the scanner sees no surface");
      if (!o.points_out.empty()) files.push_back({o.points_out, format_point_cloud(cloud)});
      files.push_back({o.output, octree_from_points(cloud, s.scanner, o.resolution)});
      what = "synthetic scan, " + std::to_string(cloud.size()) + " points";
    }
  }
  write_files(files);
  std::cout << "octomap: " << what << " at " << o.resolution << " m -> wrote " << o.output
            << (o.points_out.empty() ? "" : " and " + o.points_out) << "\n";
}

}  // namespace

void add_octomap_command(CLI::App& app) {
  auto o = std::make_shared<OctomapOptions>();
  CLI::App* cmd = app.add_subcommand("octomap", "Write an OctoMap .bt: a site's boxes, a point cloud, or a synthetic scan of a site");
  cmd->add_option("site", o->site, "Site description (YAML) whose boxes to write (or scan, with --scan-from)");
  cmd->add_option("--points", o->points, "Point cloud to build the octree from (ascii 'x y z' per line)");
  cmd->add_option("--origin", o->origin, "Sensor position of the point cloud: rays from it mark free space")->expected(3);
  cmd->add_option("-o,--output", o->output, "Octree file to write (.bt)")->required();
  cmd->add_option("--resolution", o->resolution, "Voxel size [m]")->capture_default_str();
  cmd->add_option("--scan-from", o->scan_from, "Synthetic scan of the site from this scanner position x y z")->expected(3);
  cmd->add_option("--points-out", o->points_out, "Also write the synthetic scan's points (ascii xyz)");
  cmd->add_option("--spacing", o->spacing, "Synthetic scan: point spacing on the surfaces [m]")->capture_default_str();
  cmd->add_option("--noise", o->noise, "Synthetic scan: range noise, standard deviation [m]")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Synthetic scan: random seed")->check(whole_number(UINT64_MAX))->capture_default_str();
  cmd->callback([o] {
    if (o->output.size() < 3 || o->output.substr(o->output.size() - 3) != ".bt")
      throw InputError(o->output + ": -o: the octree is written as a binary .bt file");
    octomap(*o);
  });
}

}  // namespace boomgov::cli
