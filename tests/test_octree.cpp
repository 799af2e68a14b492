// Scanned sites: octree <-> boxes (round trip covers every box), the site's scan field, the
// synthetic scan, and one-line errors for bad octrees and point clouds.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "boomgov/compiler/octree.hpp"
#include "boomgov/compiler/site_loader.hpp"

namespace boomgov {
namespace {

namespace fs = std::filesystem;

const std::string kSites = std::string(BOOMGOV_SOURCE_DIR) + "/sites/";

fs::path temp_dir() { return fs::temp_directory_path() / ("boomgov_octree_" + std::to_string(::getpid())); }

// The test program's scratch directory goes when the program ends.
struct ScratchCleanup {
  ~ScratchCleanup() {
    std::error_code ignored;
    fs::remove_all(temp_dir(), ignored);
  }
} scratch_cleanup;

fs::path temp(const std::string& name) {
  fs::create_directories(temp_dir());
  return temp_dir() / name;
}

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string one_line_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool covered(const std::vector<Box>& boxes, const Vector3& p) {
  for (const Box& b : boxes)
    if ((p.array() >= b.min.array() - 1e-9).all() && (p.array() <= b.max.array() + 1e-9).all()) return true;
  return false;
}

// Every original box lies inside the union of the boxes read back (a 1 cm grid through each,
// faces included), and the boxes read back stay within a voxel of the originals.
TEST(Octree, RoundTripSiteToOctreeToBoxesCoversEveryBox) {
  const Site site = load_site(kSites + "mason_wall.yaml");
  for (const double resolution : {0.05, 0.1, 0.13}) {
    const fs::path bt = temp("round_trip.bt");
    write(bt, octree_from_boxes(site.obstacles, resolution));
    const OctreeBoxes back = octree_boxes(read_octree_file(bt.string()), OctreeBoxSettings{});
    EXPECT_EQ(back.merge_cell, resolution);
    EXPECT_LE(back.boxes.size(), 40u) << "merging left too many boxes";
    for (const Box& b : site.obstacles) {
      const Vector3 n = ((b.max - b.min) / 0.01).array().ceil();
      for (int i = 0; i <= n(0); ++i)
        for (int j = 0; j <= n(1); ++j)
          for (int k = 0; k <= n(2); ++k) {
            const Vector3 p = b.min + (b.max - b.min).cwiseProduct(Vector3(i / n(0), j / n(1), k / n(2)));
            ASSERT_TRUE(covered(back.boxes, p)) << b.name << " point " << p.transpose() << " at " << resolution << " m";
          }
    }
    for (const Box& r : back.boxes) {
      double nearest = 1e9;
      for (const Box& b : site.obstacles) nearest = std::min(nearest, signed_distance(b, 0.5 * (r.min + r.max)));
      EXPECT_LT(nearest, resolution) << r.name;
    }
  }
}

TEST(Octree, MaxBoxesCoarsensConservatively) {
  const Site site = load_site(kSites + "mason_wall.yaml");
  const fs::path bt = temp("coarse.bt");
  write(bt, octree_from_boxes(site.obstacles, 0.05));
  OctreeBoxSettings few;
  few.max_boxes = 2;
  few.min_fill = 1.0;  // exact merging: only coarsening can bring the count down
  const OctreeBoxes back = octree_boxes(read_octree_file(bt.string()), few);
  EXPECT_LE(back.boxes.size(), 2u);
  EXPECT_GT(back.merge_cell, 0.05);
  for (const Box& b : site.obstacles)
    for (const Vector3& p : {b.min, b.max, Vector3(0.5 * (b.min + b.max))}) EXPECT_TRUE(covered(back.boxes, p)) << b.name;
}

TEST(Octree, UnknownPolicyDecidesTheInsideOfAScan) {
  // A hollow shell of occupied voxels around unknown space, free space around it.
  octomap::OcTree tree(0.1);
  for (int x = -5; x <= 5; ++x)
    for (int y = -5; y <= 5; ++y)
      for (int z = -5; z <= 5; ++z) {
        const bool shell = std::max({std::abs(x), std::abs(y), std::abs(z)}) == 3;
        const bool outside = std::max({std::abs(x), std::abs(y), std::abs(z)}) > 3;
        if (shell || outside) tree.updateNode(octomap::point3d(0.1f * x + 5.05f, 0.1f * y + 0.05f, 0.1f * z + 0.05f), shell);
      }
  std::ostringstream out;
  tree.writeBinary(out);
  const fs::path bt = temp("shell.bt");
  write(bt, out.str());
  OctreeBoxSettings settings;
  const OctreeBoxes occupied = octree_boxes(read_octree_file(bt.string()), settings);
  EXPECT_EQ(occupied.unknown_cells, 5u * 5u * 5u);
  EXPECT_EQ(occupied.occupied_cells, 7u * 7u * 7u);
  settings.unknown = UnknownSpace::free;
  const OctreeBoxes hollow = octree_boxes(read_octree_file(bt.string()), settings);
  EXPECT_EQ(hollow.unknown_cells, 0u);
  EXPECT_EQ(hollow.occupied_cells, 7u * 7u * 7u - 5u * 5u * 5u);
  EXPECT_FALSE(covered(hollow.boxes, Vector3(5.05, 0.05, 0.05)));
  EXPECT_TRUE(covered(occupied.boxes, Vector3(5.05, 0.05, 0.05)));
}

TEST(Octree, ReadsFullOtFilesToo) {
  octomap::OcTree tree(0.1);
  tree.updateNode(octomap::point3d(1.05f, 0.05f, 0.05f), true);
  const fs::path ot = temp("one.ot");
  ASSERT_TRUE(tree.write(ot.string()));
  const OctreeBoxes back = octree_boxes(read_octree_file(ot.string()), OctreeBoxSettings{});
  ASSERT_EQ(back.boxes.size(), 1u);
  EXPECT_NEAR(back.boxes[0].min(0), 1.0, 1e-9);
  EXPECT_NEAR(back.boxes[0].max(0), 1.1, 1e-9);
}

TEST(Octree, BadOctreesGiveOneLineErrors) {
  const Site site = load_site(kSites + "mason_wall.yaml");
  const std::string good = octree_from_boxes(site.obstacles, 0.1);
  const fs::path bt = temp("bad.bt");
  auto error_for = [&](const std::string& bytes) {
    write(bt, bytes);
    return one_line_error([&] { octree_boxes(read_octree_file(bt.string()), OctreeBoxSettings{}); });
  };
  EXPECT_NE(one_line_error([&] { read_octree_file(temp("missing.bt").string()); }).find("cannot open"), std::string::npos);
  EXPECT_NE(one_line_error([&] { read_octree_file(kSites + "mason_wall.yaml"); }).find(".bt or .ot"), std::string::npos);
  EXPECT_NE(error_for("").find("not an OctoMap file"), std::string::npos);
  EXPECT_NE(error_for("garbage\n\x01\x02").find("not an OctoMap file"), std::string::npos);
  EXPECT_NE(error_for(good.substr(0, good.size() - 7)).find("truncated"), std::string::npos);
  EXPECT_NE(error_for(good + "xx").find("after the last node"), std::string::npos);
  std::string bad_res = good;
  bad_res.replace(bad_res.find("res 0.1"), 7, "res abc");
  EXPECT_NE(error_for(bad_res).find("res"), std::string::npos);
  // A tree of free space only.
  octomap::OcTree empty(0.1);
  empty.updateNode(octomap::point3d(1.0f, 1.0f, 1.0f), false);
  std::ostringstream out;
  empty.writeBinary(out);
  const std::string m = error_for(out.str());
  EXPECT_NE(m.find("no occupied leaf"), std::string::npos) << m;
  EXPECT_NE(m.find(bt.string()), std::string::npos) << m;
  // Random bytes after a valid header: refused, never read past the end.
  const std::string header = good.substr(0, good.find("data\n") + 5);
  for (unsigned seed = 1; seed <= 200; ++seed) {
    std::string bytes = header;
    unsigned state = seed;
    for (int i = 0; i < static_cast<int>(seed % 40); ++i) bytes += static_cast<char>((state = state * 1103515245u + 12345u) >> 16);
    write(bt, bytes);
    try {
      octree_boxes(read_octree_file(bt.string()), OctreeBoxSettings{});
    } catch (const InputError&) {
    }
  }
}

TEST(Octree, PointCloudParsingAndErrors) {
  const auto p = parse_point_cloud("# scanner export\n1 2 3\n\n4.5\t5.5 6.5 200\r\n-1e-3,0,1\n", "c.xyz");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1], Vector3(4.5, 5.5, 6.5));
  EXPECT_EQ(p[2], Vector3(-1e-3, 0, 1));
  EXPECT_EQ(one_line_error([] { parse_point_cloud("1 2 3\n1 two 3\n", "c.xyz"); }), "c.xyz:2: y: must be a finite number");
  EXPECT_EQ(one_line_error([] { parse_point_cloud("1 2\n", "c.xyz"); }), "c.xyz:1: z: must be a finite number");
  EXPECT_EQ(one_line_error([] { parse_point_cloud("# nothing\n", "c.xyz"); }), "c.xyz: no points (expected 'x y z' per line)");
  EXPECT_EQ(one_line_error([] { parse_point_cloud("1 2 nan\n", "c.xyz"); }), "c.xyz:1: z: must be a finite number");
}

TEST(Octree, SyntheticScanSeesOnlyFacesTowardsTheScanner) {
  const Box box{"b", Vector3(1, -1, -1), Vector3(2, 1, 1), 0.0};
  SyntheticScanSettings s;
  s.scanner = Vector3(0, 0, 0);
  s.noise = 0.0;
  const auto points = synthetic_scan({box}, s);
  ASSERT_FALSE(points.empty());
  for (const Vector3& p : points) EXPECT_NEAR(p(0), 1.0, 1e-12) << "only the face x = 1 is visible";
  // A second box hidden behind the first is not seen; seeded noise is reproducible.
  const Box hidden{"h", Vector3(3, -0.5, -0.5), Vector3(3.5, 0.5, 0.5), 0.0};
  EXPECT_EQ(synthetic_scan({box, hidden}, s).size(), points.size());
  s.noise = 0.01;
  EXPECT_EQ(synthetic_scan({box}, s), synthetic_scan({box}, s));
  SyntheticScanSettings other = s;
  other.seed = 2;
  EXPECT_NE(synthetic_scan({box}, s), synthetic_scan({box}, other));
}

TEST(Octree, TheCommittedScanIsTheSeededOutputOfTheGenerator) {
  // sites/mason_wall_scan.xyz comes from this call (the command line in sites/mason_wall_scan.yaml).
  const Site site = load_site(kSites + "mason_wall.yaml");
  SyntheticScanSettings s;
  s.scanner = Vector3(0.2, -0.6, 1.2);
  s.ground_z = site.ground_z;
  std::ifstream in(kSites + "mason_wall_scan.xyz");
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(format_point_cloud(synthetic_scan(site.obstacles, s)), committed.str());
}

TEST(Octree, ScanFieldOfASite) {
  const Site scanned = load_site(kSites + "mason_wall_scan.yaml");
  ASSERT_TRUE(scanned.scan.has_value());
  EXPECT_EQ(scanned.obstacles.size(), scanned.scan->result.boxes.size());
  EXPECT_LE(scanned.obstacles.size(), scanned.scan->settings.max_boxes);
  EXPECT_DOUBLE_EQ(scanned.scan->result.resolution, 0.05);
  // Every original box of the paper's site is inside the scan's boxes, up to the scan's
  // noise at the faces it saw (a voxel) and the ground layer the bounds leave out.
  const Site boxes = load_site(kSites + "mason_wall.yaml");
  for (const Box& b : boxes.obstacles) {
    const Vector3 lo = b.min + Vector3(0.05, 0.05, 0.06), hi = b.max - Vector3::Constant(0.05);
    for (const Vector3& p : {lo, hi, Vector3(0.5 * (lo + hi)), Vector3(lo(0), hi(1), lo(2)), Vector3(hi(0), lo(1), hi(2))})
      EXPECT_TRUE(covered(scanned.obstacles, p)) << b.name << " " << p.transpose();
  }
  // Errors name the site file, the field and the octree's own problem.
  const std::string text = [] {
    std::ifstream in(kSites + "mason_wall_scan.yaml");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return one_line_error([&] { parse_site(t, kSites + "x.yaml"); });
  };
  EXPECT_NE(with("unknown: occupied", "unknown: maybe").find("scan.unknown: must be 'occupied' or 'free'"), std::string::npos);
  EXPECT_NE(with("file: mason_wall_scan.bt", "file: nowhere.bt").find("scan.file: "), std::string::npos);
  EXPECT_NE(with("file: mason_wall_scan.bt", "file: nowhere.bt").find("nowhere.bt: cannot open"), std::string::npos);
  EXPECT_NE(with("file: mason_wall_scan.bt", "file: scan.txt").find("must name an OctoMap .bt or .ot file"), std::string::npos);
  EXPECT_NE(with("max_boxes: 1000", "max_boxes: 0").find("scan.max_boxes"), std::string::npos);
  EXPECT_NE(with("max: [1.90, 2.60, -0.35]", "max: [1.90, 2.60, -3]").find("scan.bounds.max: must exceed min in z"), std::string::npos);
  EXPECT_NE(with("name: scan\n", "name: scan\n  colour: red\n").find("scan.colour: unknown field"), std::string::npos);
}

}  // namespace
}  // namespace boomgov
