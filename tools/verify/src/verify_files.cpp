#include "boomgov/verify/verify_files.hpp"

#include <filesystem>
#include <limits>

#include "boomgov/compiler/octree.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/files.hpp"

namespace boomgov::verify {

Geometry site_geometry(const Site& site) {
  Geometry g;
  g.source = site.path;
  g.ground_z = site.ground_z;
  const std::size_t scanned = site.scan ? site.scan->result.boxes.size() : 0;
  const std::size_t listed = site.obstacles.size() - scanned;
  for (std::size_t i = 0; i < listed; ++i) g.obstacles.push_back({site.obstacles[i].name, {site.obstacles[i]}});
  if (scanned > 0)  // the scan's merged voxels are one obstacle, as scanned
    g.obstacles.push_back({site.scan->settings.name, {site.obstacles.begin() + static_cast<long>(listed), site.obstacles.end()}});
  return g;
}

Geometry octree_geometry(const std::string& octree_path, const Site& site) {
  OctreeBoxSettings settings;
  settings.unknown = UnknownSpace::free;  // the occupied voxels as they are
  settings.max_boxes = std::numeric_limits<std::size_t>::max();
  settings.min_fill = 1.0;        // boxes hold occupied voxels only
  settings.close_gaps = false;  // exact union, never coarsened
  const OctreeBoxes boxes = octree_boxes(read_octree_file(octree_path), settings);
  Geometry g;
  g.source = octree_path;
  g.ground_z = site.ground_z;
  g.obstacles.push_back({"occupied voxels", boxes.boxes});
  return g;
}

CraneGeometry crane_geometry(const Site& site) {
  CraneGeometry crane{site.crane.boom_length, site.crane.rope_length, site.load_radius};
  crane.boom_radius = site.bodies.boom_radius;
  crane.ballast_length = site.crane.ballast_length;
  crane.ballast_radius = site.bodies.ballast_radius;
  crane.hook_radius = site.bodies.hook_block ? site.bodies.hook_radius : 0.0;
  if (site.limits.torque_u3) crane.torque_max(0) = *site.limits.torque_u3;
  if (site.limits.torque_u4) crane.torque_max(1) = *site.limits.torque_u4;
  return crane;
}

report::TrajectoryTable read_trajectory(const std::string& path) {
  std::string text, error;
  if (!read_regular_file(path, "trajectory", kMaxTrajectoryBytes, text, error)) throw InputError(error);
  // A trajectory.csv of a result set must be the one its manifest lists (not one of another run).
  const std::string mixed = manifest_mismatch(std::filesystem::path(path).parent_path().string(),
                                              std::filesystem::path(path).filename().string(), text);
  if (!mixed.empty()) throw InputError(mixed);
  try {
    return report::parse_trajectory_csv(text, path);
  } catch (const report::TrajectoryFormatError& e) {
    throw InputError(e.what());
  }
}

Report verify_files(const std::string& trajectory_path, const std::string& site_path, const std::string& octree_path) {
  const report::TrajectoryTable table = read_trajectory(trajectory_path);
  const Site site = load_site(site_path);
  const Geometry geometry = octree_path.empty() ? site_geometry(site) : octree_geometry(octree_path, site);
  return verify_trajectory(table, trajectory_path, crane_geometry(site), geometry);
}

}  // namespace boomgov::verify
