// The tangent embedding: conservative (every image point lies in a piece that lists its
// obstacle), tight (pieces stand little outside the image), periodic in yaw, and well formed.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "boomgov/compiler/obstacle_image.hpp"
#include "boomgov/compiler/tangent_embedding.hpp"
#include "embedding_test_sites.hpp"

namespace boomgov {
namespace {

using test::deg;
using test::EmbeddingSite;
constexpr double kPi = std::numbers::pi;

// Pieces of each obstacle with their bounding boxes, for fast membership.
struct PieceIndex {
  struct Entry {
    const ConvexPiece* piece;
    double x_lo, x_hi, y_lo, y_hi;
  };
  std::map<std::string, std::vector<Entry>> by_obstacle;

  explicit PieceIndex(const TangentEmbedding& e) {
    for (const ConvexPiece& p : e.pieces) {
      Entry entry{&p, 1e9, -1e9, 1e9, -1e9};
      for (const Vector2& v : p.vertices) {
        entry.x_lo = std::min(entry.x_lo, v.x());
        entry.x_hi = std::max(entry.x_hi, v.x());
        entry.y_lo = std::min(entry.y_lo, v.y());
        entry.y_hi = std::max(entry.y_hi, v.y());
      }
      for (const std::string& name : p.obstacles) by_obstacle[name].push_back(entry);
    }
  }
  bool covers(const std::string& obstacle, const Vector2& point) const {
    const auto it = by_obstacle.find(obstacle);
    if (it == by_obstacle.end()) return false;
    for (const Entry& e : it->second) {
      if (point.x() < e.x_lo || point.x() > e.x_hi || point.y() < e.y_lo || point.y() > e.y_hi) continue;
      if (convex_piece_contains(e.piece->vertices, point)) return true;
    }
    return false;
  }
};

struct CoverageCount {
  long random_inside = 0, boundary_inside = 0, misses = 0;
  long in_any_image = 0, in_any_piece = 0;  // random samples: their ratio estimates the site's area ratio
};

// Every sample inside a true image must lie in (or on) a piece listing that obstacle.
void expect_covered(const EmbeddingSite& site, const TangentEmbedding& e, const PieceIndex& index,
                    const Box& box, const Vector2& point, long& inside, long& misses) {
  const EmbeddingSettings& s = site.settings;
  if (point.x() < s.pitch_min || point.x() > s.pitch_max) return;
  if (point.y() < s.yaw_span_min || point.y() > s.yaw_span_max) return;
  if (!test::image_member(s, box, point)) return;
  ++inside;
  if (!index.covers(box.name, point)) {
    if (misses < 10)
      ADD_FAILURE() << box.name << ": image point (" << point.x() * 180 / kPi << ", " << point.y() * 180 / kPi
                    << ") deg is in no piece (column width " << e.column_width << ")";
    ++misses;
  }
}

CoverageCount check_conservative(const EmbeddingSite& site, const TangentEmbedding& e, unsigned seed,
                                 long random_samples, double boundary_step) {
  const EmbeddingSettings& s = site.settings;
  const PieceIndex index(e);
  CoverageCount count;
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> pitch(s.pitch_min, s.pitch_max), yaw(s.yaw_span_min, s.yaw_span_max);
  std::vector<ImageGeometry> geometries;
  for (const Box& box : site.inflated) geometries.push_back(test::geometry_of(s, box));
  for (long i = 0; i < random_samples; ++i) {
    const double theta3 = pitch(engine);
    const Vector2 point(theta3, yaw(engine));
    const long before = count.random_inside;
    for (std::size_t b = 0; b < site.inflated.size(); ++b)
      expect_covered(site, e, index, site.inflated[b], point, count.random_inside, count.misses);
    count.in_any_image += count.random_inside > before ? 1 : 0;
    count.in_any_piece += std::any_of(e.pieces.begin(), e.pieces.end(),
                                      [&](const ConvexPiece& p) { return convex_piece_contains(p.vertices, point); });
  }
  // On each true boundary and just inside it: theta3 ends of the slices at many yaws (an offset
  // keeps them off the column edges), theta4 ends of the slices at many pitches, all copies.
  const double inward = 1e-6;
  for (std::size_t b = 0; b < site.inflated.size(); ++b) {
    const Box& box = site.inflated[b];
    const ImageGeometry& g = geometries[b];
    if (g.window_empty) continue;
    for (double theta4 = s.yaw_span_min + 0.37 * boundary_step; theta4 <= s.yaw_span_max; theta4 += boundary_step) {
      const PitchSet slice = pitch_slice(g, theta4);
      for (int k = 0; k < slice.count; ++k) {
        const Interval v = slice.interval[static_cast<std::size_t>(k)];
        for (double theta3 : {v.lo, v.hi, std::min(v.lo + inward, v.hi), std::max(v.hi - inward, v.lo)})
          expect_covered(site, e, index, box, {theta3, theta4}, count.boundary_inside, count.misses);
      }
    }
    for (double theta3 = g.window_lo; theta3 <= g.window_hi; theta3 += 0.5 * boundary_step) {
      for (const Interval& arc : yaw_slice(g, theta3)) {
        for (int turn = -3; turn <= 3; ++turn) {
          const double shift = 2.0 * kPi * turn;
          for (double theta4 : {arc.lo, arc.hi, std::min(arc.lo + inward, arc.hi), std::max(arc.hi - inward, arc.lo)})
            expect_covered(site, e, index, box, {theta3, theta4 + shift}, count.boundary_inside, count.misses);
        }
      }
    }
  }
  return count;
}

// Counter-clockwise, strictly convex, no repeated vertices, known obstacles.
void expect_well_formed(const EmbeddingSite& site, const TangentEmbedding& e) {
  for (const ConvexPiece& p : e.pieces) {
    ASSERT_GE(p.vertices.size(), 3u);
    ASSERT_FALSE(p.obstacles.empty());
    for (const std::string& name : p.obstacles)
      EXPECT_TRUE(std::any_of(site.inflated.begin(), site.inflated.end(), [&](const Box& b) { return b.name == name; }));
    const std::size_t n = p.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2 a = p.vertices[i], b = p.vertices[(i + 1) % n], c = p.vertices[(i + 2) % n];
      EXPECT_NE(a, b);
      const double cross = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
      EXPECT_GT(cross, 0.0) << "piece of " << p.obstacles.front() << " not strictly convex counter-clockwise";
    }
  }
}

// Bound on max_excess (derived in tangent_embedding.hpp): a hull point is within `tolerance`
// (theta3) of the cells of its own and the neighbouring columns, a cell point within w (theta4)
// of the image, so within 2 w of a hull point in theta4; the measurement's probe
// keeps kCellPadding + 1e-7 off the cell ends.
double excess_bound(const TangentEmbedding& e, const EmbeddingSettings& s) {
  return std::hypot(s.tolerance, 2.0 * e.column_width) + kCellPadding + 1e-7;
}

void print_report(const char* title, const TangentEmbedding& e, const EmbeddingSettings& s) {
  std::printf("%s: column width %.4f deg, %zu pieces, excess bound %.4f deg\n", title, e.column_width * 180 / kPi,
              e.pieces.size(), excess_bound(e, s) * 180 / kPi);
  for (const ObstacleImage& im : e.images) {
    if (im.dropped) {
      std::printf("  %-12s dropped\n", im.name.c_str());
      continue;
    }
    std::printf("  %-12s pieces %3zu  outline parts %2zu  area ratio %.4f (image %.5f, pieces %.5f rad^2)  "
                "max_excess %.4f deg\n",
                im.name.c_str(), im.piece_count, im.outline.size(), im.polygon_area / im.image_area, im.image_area,
                im.polygon_area, im.max_excess * 180 / kPi);
  }
}

void expect_tight(const TangentEmbedding& e, const EmbeddingSettings& s) {
  for (const ObstacleImage& im : e.images) {
    if (im.dropped) continue;
    EXPECT_LE(im.max_excess, excess_bound(e, s)) << im.name;
    EXPECT_GE(im.polygon_area, im.image_area * (1.0 - 1e-3)) << im.name;  // the pieces contain the image
  }
}

// Independent of the compiler's own measurement: every piece vertex has a point of its
// obstacles' images within the bound (searched on a polar grid).
void expect_vertices_near_image(const EmbeddingSite& site, const TangentEmbedding& e) {
  const EmbeddingSettings& s = site.settings;
  const double bound = excess_bound(e, s);
  long far = 0;
  for (const ConvexPiece& p : e.pieces) {
    for (const Vector2& v : p.vertices) {
      bool found = false;
      for (int r = 0; r <= 40 && !found; ++r) {
        for (int a = 0; a < (r == 0 ? 1 : 90) && !found; ++a) {
          const double rho = bound * r / 40.0, phi = 2.0 * kPi * a / 90.0;
          const Vector2 q = v + rho * Vector2(std::cos(phi), std::sin(phi));
          if (q.x() < s.pitch_min || q.x() > s.pitch_max) continue;
          for (const std::string& name : p.obstacles) {
            const Box& box = *std::find_if(site.inflated.begin(), site.inflated.end(),
                                           [&](const Box& b) { return b.name == name; });
            if (test::image_member(s, box, q)) found = true;
          }
        }
      }
      if (!found && far++ < 5)
        ADD_FAILURE() << p.obstacles.front() << ": vertex (" << v.x() * 180 / kPi << ", " << v.y() * 180 / kPi
                      << ") deg has no image point within " << bound * 180 / kPi << " deg";
    }
  }
  EXPECT_EQ(far, 0);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const ObstacleImage& image_named(const TangentEmbedding& e, const std::string& name) {
  return *std::find_if(e.images.begin(), e.images.end(), [&](const ObstacleImage& im) { return im.name == name; });
}

TEST(TangentEmbedding, MasonSiteIsConservativeAndTight) {
  const EmbeddingSite site = test::mason_site();
  const auto t0 = std::chrono::steady_clock::now();
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  std::printf("mason site embedded in %.3f s\n", seconds_since(t0));
  print_report("mason site", e, site.settings);
  for (const ObstacleImage& im : e.images) EXPECT_FALSE(im.dropped) << im.name;
  expect_well_formed(site, e);
  const CoverageCount c = check_conservative(site, e, 1, 100000, e.column_width / 3.0);
  std::printf("  samples inside an image: %ld random (of 1e5), %ld on/just inside the boundaries; misses %ld\n",
              c.random_inside, c.boundary_inside, c.misses);
  std::printf("  site area ratio (pieces / images, from the random samples): %.4f\n",
              static_cast<double>(c.in_any_piece) / static_cast<double>(c.in_any_image));
  EXPECT_EQ(c.misses, 0);
  EXPECT_GT(c.random_inside, 1000);
  EXPECT_GT(c.boundary_inside, 10000);
  expect_tight(e, site.settings);
  expect_vertices_near_image(site, e);
}

TEST(TangentEmbedding, MasonScenarioPoints) {
  const EmbeddingSite site = test::mason_site();
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  const PieceIndex index(e);
  const Vector2 start(deg(105), deg(90)), reference1(deg(59), deg(-48)), reference2(deg(88), deg(-58));
  for (const Vector2& point : {start, reference1, reference2}) {
    for (const Box& box : site.inflated) {
      EXPECT_FALSE(image_contains(2.0, 1.0, box, point.x(), point.y())) << box.name;
      EXPECT_FALSE(index.covers(box.name, point)) << box.name << " piece contains a scenario point";
    }
  }
  bool crosses_wall = false;
  for (int k = 0; k <= 2000; ++k) {
    const Vector2 q = start + (reference1 - start) * (k / 2000.0);
    crosses_wall = crosses_wall || image_contains(2.0, 1.0, site.inflated[0], q.x(), q.y());
  }
  EXPECT_TRUE(crosses_wall) << "the straight joint-space path from the start to reference 1 must cross the wall";
}

TEST(TangentEmbedding, RandomSitesAreConservativeAndTight) {
  std::mt19937 engine(2024);
  std::uniform_int_distribution<int> count(1, 8);
  for (int trial = 0; trial < 12; ++trial) {
    const EmbeddingSite site = test::random_site(engine, count(engine), trial % 3 == 0);
    const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_well_formed(site, e);
    const CoverageCount c = check_conservative(site, e, 100 + trial, 100000, e.column_width / 2.0);
    EXPECT_EQ(c.misses, 0);
    expect_tight(e, site.settings);
    if (trial < 3) {
      print_report(("random site " + std::to_string(trial)).c_str(), e, site.settings);
      std::printf("  samples inside an image: %ld random, %ld boundary; site area ratio %.4f\n", c.random_inside,
                  c.boundary_inside, static_cast<double>(c.in_any_piece) / static_cast<double>(c.in_any_image));
      expect_vertices_near_image(site, e);
    }
  }
}

TEST(TangentEmbedding, HundredBoxSite) {
  std::mt19937 engine(99);
  const EmbeddingSite site = test::random_site(engine, 100, true);
  const auto t0 = std::chrono::steady_clock::now();
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  std::printf("100-box site embedded in %.3f s: %zu pieces\n", seconds_since(t0), e.pieces.size());
  expect_well_formed(site, e);
  const CoverageCount c = check_conservative(site, e, 5, 100000, e.column_width);
  std::printf("  samples inside an image: %ld random, %ld boundary; misses %ld; site area ratio %.4f\n",
              c.random_inside, c.boundary_inside, c.misses,
              static_cast<double>(c.in_any_piece) / static_cast<double>(c.in_any_image));
  EXPECT_EQ(c.misses, 0);
  expect_tight(e, site.settings);
  // Per obstacle, the area ratio means something only where no merged piece adds another
  // obstacle's image to its pieces.
  std::map<std::string, bool> in_merge;
  std::size_t merged = 0;
  for (const ConvexPiece& p : e.pieces) {
    merged += p.obstacles.size() > 1 ? 1 : 0;
    if (p.obstacles.size() > 1)
      for (const std::string& name : p.obstacles) in_merge[name] = true;
  }
  double worst = 0.0, ratio = 0.0, worst_ratio = 0.0;
  std::size_t kept = 0, alone = 0;
  for (const ObstacleImage& im : e.images) {
    if (im.dropped) continue;
    ++kept;
    worst = std::max(worst, im.max_excess);
    if (in_merge[im.name]) continue;
    ratio += im.polygon_area / im.image_area;
    worst_ratio = std::max(worst_ratio, im.polygon_area / im.image_area);
    ++alone;
  }
  std::printf("  %zu obstacles kept, %zu merged pieces; without a merge (%zu): mean area ratio %.4f, worst %.4f; "
              "worst max_excess %.4f deg\n",
              kept, merged, alone, ratio / static_cast<double>(alone), worst_ratio, worst * 180 / kPi);
}

TEST(TangentEmbedding, ObstacleBehindTheCraneIsNotCutAtPi) {
  EmbeddingSite site = test::paper_settings_site();
  test::add_obstacle(site, test::make_box("behind", {-1.7, -0.25, -1.6}, {-1.2, 0.3, -0.6}, 0.3));
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  ASSERT_FALSE(e.images[0].dropped);
  // Copies at +-180 deg (the span [-360, 360] deg meets two), each one whole: some piece spans
  // theta4 = 180 deg and some spans -180 deg inside it.
  bool spans_plus = false, spans_minus = false;
  std::map<int, int> copies;
  for (const ConvexPiece& p : e.pieces) {
    double lo = 1e9, hi = -1e9;
    for (const Vector2& v : p.vertices) {
      lo = std::min(lo, v.y());
      hi = std::max(hi, v.y());
    }
    EXPECT_LT(hi - lo, kPi);
    spans_plus = spans_plus || (lo < kPi - 1e-3 && hi > kPi + 1e-3);
    spans_minus = spans_minus || (lo < -kPi - 1e-3 && hi > -kPi + 1e-3);
    ++copies[p.yaw_copy];
  }
  EXPECT_TRUE(spans_plus);
  EXPECT_TRUE(spans_minus);
  EXPECT_EQ(copies.size(), 2u);
  EXPECT_EQ(copies.begin()->second, copies.rbegin()->second);  // identical copies
  const CoverageCount c = check_conservative(site, e, 8, 100000, e.column_width / 3.0);
  EXPECT_EQ(c.misses, 0);
  EXPECT_GT(c.random_inside, 100);
  expect_tight(e, site.settings);
  expect_vertices_near_image(site, e);
}

TEST(TangentEmbedding, BoxCoveringTheVerticalAxisGivesABand) {
  EmbeddingSite site = test::paper_settings_site();
  test::add_obstacle(site, test::make_box("over the pivot", {-0.3, -0.3, 0.5}, {0.3, 0.3, 1.2}, 0.2));
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  ASSERT_FALSE(e.images[0].dropped);
  double lo = 1e9, hi = -1e9;
  for (const ConvexPiece& p : e.pieces) {
    EXPECT_EQ(p.yaw_copy, 0);
    for (const Vector2& v : p.vertices) {
      lo = std::min(lo, v.y());
      hi = std::max(hi, v.y());
    }
  }
  EXPECT_LE(lo, site.settings.yaw_span_min);
  EXPECT_GE(hi, site.settings.yaw_span_max);
  print_report("vertical-axis band", e, site.settings);
  const CoverageCount c = check_conservative(site, e, 9, 100000, e.column_width / 2.0);
  EXPECT_EQ(c.misses, 0);
  EXPECT_GT(c.random_inside, 1000);
  expect_tight(e, site.settings);
  expect_well_formed(site, e);
}

TEST(TangentEmbedding, OutOfReachBoxIsDropped) {
  EmbeddingSite site = test::mason_site();
  test::add_obstacle(site, test::make_box("far", {10.0, -0.5, -2.0}, {10.5, 0.5, 0.0}));
  test::add_obstacle(site, test::make_box("high", {0.5, -0.5, 3.5}, {1.5, 0.5, 4.0}));
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  EXPECT_TRUE(image_named(e, "far").dropped);
  EXPECT_TRUE(image_named(e, "high").dropped);
  EXPECT_FALSE(image_named(e, "wall").dropped);
  for (const ConvexPiece& p : e.pieces)
    for (const std::string& name : p.obstacles) EXPECT_TRUE(name != "far" && name != "high");
}

// ---- The crane's bodies (docs/compiler.md s.1b): the same embedding over the boom's, the hook
// block's and the ballast arm's exact images, held to the same guarantee.

#ifdef BOOMGOV_SANITIZED
constexpr long kBodySamples = 20000;
constexpr int kBodySites = 3;
#else
constexpr long kBodySamples = 100000;
constexpr int kBodySites = 8;
#endif

// The segment's slices are exact: just inside each end is in the image, just outside is not.
TEST(TangentEmbedding, SegmentSlicesAreExact) {
  std::mt19937 engine(77);
  const EmbeddingSite base = test::random_site(engine, 8, true);
  const EmbeddingSite site = test::body_site(base, ImageBody::segment, 2.0, 0.0, 0.05, false);
  long checked = 0;
  for (const Box& box : site.inflated) {
    const ImageGeometry g = segment_image_geometry(2.0, 0.0, kPi, box);
    if (g.window_empty) continue;
    for (double theta4 = -kPi + 0.013; theta4 < kPi; theta4 += 0.011) {
      const PitchSet slice = pitch_slice(g, theta4);
      for (int k = 0; k < slice.count; ++k) {
        const Interval v = slice.interval[static_cast<std::size_t>(k)];
        const double eps = 1e-7;
        if (v.hi - v.lo > 2 * eps) {
          EXPECT_TRUE(segment_image_contains(2.0, box, v.lo + eps, theta4)) << box.name;
          EXPECT_TRUE(segment_image_contains(2.0, box, v.hi - eps, theta4)) << box.name;
        }
        if (v.lo - eps > 0.0) {
          EXPECT_FALSE(segment_image_contains(2.0, box, v.lo - eps, theta4)) << box.name;
        }
        if (v.hi + eps < kPi) {
          EXPECT_FALSE(segment_image_contains(2.0, box, v.hi + eps, theta4)) << box.name;
        }
        ++checked;
      }
    }
    for (double theta3 = 0.011; theta3 < kPi; theta3 += 0.007) {
      for (const Interval& arc : yaw_slice(g, theta3)) {
        if (arc.hi - arc.lo >= 2.0 * kPi - 1e-9) continue;
        EXPECT_TRUE(segment_image_contains(2.0, box, theta3, 0.5 * (arc.lo + arc.hi))) << box.name;
        EXPECT_FALSE(segment_image_contains(2.0, box, theta3, arc.lo - 1e-6)) << box.name;
        EXPECT_FALSE(segment_image_contains(2.0, box, theta3, arc.hi + 1e-6)) << box.name;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

CoverageCount expect_body_conservative(const char* title, const EmbeddingSite& site, unsigned seed, bool print) {
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  SCOPED_TRACE(title);
  expect_well_formed(site, e);
  const CoverageCount c = check_conservative(site, e, seed, kBodySamples, e.column_width / 2.0);
  if (print) {
    print_report(title, e, site.settings);
    std::printf("  samples inside an image: %ld random (of %ld), %ld boundary; misses %ld\n", c.random_inside, kBodySamples,
                c.boundary_inside, c.misses);
  }
  EXPECT_EQ(c.misses, 0);
  expect_tight(e, site.settings);
  return c;
}

TEST(TangentEmbedding, BoomImagesOfTheTowerMastSiteAreConservative) {
  const EmbeddingSite mast = test::tower_mast_site();
  // sites/tower_mast.yaml: boom 0.05 + 0.10 m, hook block 0.06 + 0.06 m, ballast arm 0.08 + 0.05 m.
  const EmbeddingSite boom = test::body_site(mast, ImageBody::segment, 2.0, 0.0, 0.15, false);
  const TangentEmbedding e = embed_obstacles(boom.settings, boom.inflated);
  ASSERT_FALSE(e.images[0].dropped);
  // The boom's image spans the pitches from where the segment clears the grown mast's top (atan2
  // of 0.95 m out, 1.95 m up: 26.0 deg) to where it no longer reaches it (2 sin theta3 = 0.95 m).
  double lo = 1e9, hi = -1e9;
  for (const ConvexPiece& p : e.pieces)
    for (const Vector2& v : p.vertices) lo = std::min(lo, v.x()), hi = std::max(hi, v.x());
  EXPECT_LT(lo, deg(30.0));
  EXPECT_GT(hi, deg(145.0));
  expect_body_conservative("tower mast: boom", boom, 31, true);
  expect_body_conservative("tower mast: hook block", test::body_site(mast, ImageBody::rope, 2.0, 0.0, 0.12, false), 32, true);
  const EmbeddingSite ballast = test::body_site(mast, ImageBody::segment, 0.5, 0.0, 0.13, true);
  EXPECT_TRUE(embed_obstacles(ballast.settings, ballast.inflated).images[0].dropped) << "the mast is 1 m beyond the ballast arm";
}

// Seeded random sites: boxes from 2.5 m below to 1.8 m above the pivot, every third site with one
// over the pivot (the boom's image is then a band over every yaw near the vertical).
TEST(TangentEmbedding, BodyImagesOfRandomSitesAreConservative) {
  std::mt19937 engine(4242);
  std::uniform_int_distribution<int> count(1, 8);
  std::uniform_real_distribution<double> growth(0.0, 0.15);
  CoverageCount total;
  auto add = [&](const CoverageCount& c) {
    total.random_inside += c.random_inside;
    total.boundary_inside += c.boundary_inside;
    total.misses += c.misses;
  };
  for (int trial = 0; trial < kBodySites; ++trial) {
    const EmbeddingSite base = test::random_site(engine, count(engine), trial % 3 == 0);
    const double g = growth(engine);
    const std::string t = "random site " + std::to_string(trial);
    add(expect_body_conservative((t + ": boom").c_str(), test::body_site(base, ImageBody::segment, 2.0, 0.0, g, false),
                                 200 + trial, trial == 0));
    add(expect_body_conservative((t + ": hook block").c_str(),
                                 test::body_site(base, ImageBody::rope, 2.0, 0.0, g + 0.05, false), 300 + trial, false));
    // A ballast arm as long as the boom, so that the reflected boxes are within its reach.
    add(expect_body_conservative((t + ": ballast arm").c_str(), test::body_site(base, ImageBody::segment, 2.0, 0.0, g, true),
                                 400 + trial, trial == 0));
  }
  std::printf("%d random sites x (boom, hook block, ballast arm): %ld random and %ld boundary samples inside an image, "
              "misses %ld\n", kBodySites, total.random_inside, total.boundary_inside, total.misses);
}

TEST(TangentEmbedding, RejectsBadSettings) {
  EmbeddingSite site = test::mason_site();
  EmbeddingSettings s = site.settings;
  s.tolerance = 0.0;
  EXPECT_THROW(embed_obstacles(s, site.inflated), std::invalid_argument);
  s = site.settings;
  s.yaw_span_max = s.yaw_span_min;
  EXPECT_THROW(embed_obstacles(s, site.inflated), std::invalid_argument);
}

TEST(TangentEmbedding, Timings) {
  const EmbeddingSite mason = test::mason_site();
  auto t0 = std::chrono::steady_clock::now();
  std::size_t calls = 0;
  const TangentEmbedding e = embed_obstacles(mason.settings, mason.inflated, [&](std::size_t, std::size_t) { ++calls; });
  std::printf("embedding time: mason site %.3f s (%zu pieces)\n", seconds_since(t0), e.pieces.size());
  EXPECT_EQ(calls, 2 * mason.inflated.size() + 1);
  for (int n : {1, 10, 50, 100, 200}) {
    std::mt19937 engine(static_cast<unsigned>(1000 + n));
    const EmbeddingSite site = test::random_site(engine, n, false);
    t0 = std::chrono::steady_clock::now();
    const TangentEmbedding r = embed_obstacles(site.settings, site.inflated);
    std::printf("embedding time: %3d random boxes %.3f s (%zu pieces)\n", n, seconds_since(t0), r.pieces.size());
  }
}

}  // namespace
}  // namespace boomgov
