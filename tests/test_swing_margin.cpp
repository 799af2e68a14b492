// Swing margin, box inflation and the exact obstacle image, against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "boomgov/compiler/obstacle_image.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/runtime/crane_model.hpp"
#include "embedding_test_sites.hpp"

namespace boomgov {
namespace {

using test::deg;

// Dense search over the allowed swing box with the runtime's own load kinematics.
void check_against_dense_search(PlantModel kinematics, double swing_limit) {
  CraneModel model;
  model.kinematics = kinematics;
  const double l = model.parameters.rope_length;
  const SwingMargin margin = swing_margin(l, swing_limit, kinematics);
  double max_horizontal = 0.0, max_rise = 0.0, min_rise = 1e9;
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double t1 = swing_limit * (2.0 * i / n - 1.0), t2 = swing_limit * (2.0 * j / n - 1.0);
      for (double theta3 : {deg(20.0), deg(100.0)}) {
        const Vector3 rest = load_position(model, Vector4(0.0, 0.0, theta3, 0.7));
        const Vector3 swung = load_position(model, Vector4(t1, t2, theta3, 0.7));
        const Vector3 d = swung - rest;
        max_horizontal = std::max(max_horizontal, d.head<2>().norm());
        max_rise = std::max(max_rise, d.z());
        min_rise = std::min(min_rise, d.z());
      }
    }
  }
  EXPECT_NEAR(margin.horizontal, max_horizontal, 1e-12);
  EXPECT_NEAR(margin.vertical_rise, max_rise, 1e-12);
  EXPECT_GE(min_rise, -1e-15) << "the swung load never goes below its rest point";
}

TEST(SwingMargin, MatchesDenseSearchExactKinematics) {
  check_against_dense_search(PlantModel::exact, deg(5.0));
  check_against_dense_search(PlantModel::exact, deg(30.0));
}

TEST(SwingMargin, MatchesDenseSearchPaperKinematics) {
  check_against_dense_search(PlantModel::paper, deg(5.0));
  check_against_dense_search(PlantModel::paper, deg(30.0));
}

TEST(SwingMargin, PaperValues) {
  const SwingMargin exact = swing_margin(1.0, deg(5.0), PlantModel::exact);
  EXPECT_NEAR(exact.horizontal, std::sqrt(2.0) * deg(5.0), 1e-15);
  EXPECT_NEAR(exact.vertical_rise, 1.0 - std::sqrt(1.0 - 2.0 * deg(5.0) * deg(5.0)), 1e-15);
  const SwingMargin paper = swing_margin(1.0, deg(5.0), PlantModel::paper);
  EXPECT_NEAR(paper.vertical_rise, deg(5.0) * deg(5.0), 1e-15);
  EXPECT_THROW(swing_margin(1.0, 0.8, PlantModel::exact), std::invalid_argument);
  EXPECT_THROW(swing_margin(-1.0, 0.1, PlantModel::exact), std::invalid_argument);
}

TEST(Inflate, ContainsTheHorizontalMinkowskiSum) {
  std::mt19937 engine(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Box box = test::make_box("b", {0.2, -0.4, -1.0}, {0.9, 0.1, -0.3}, 0.6);
  const Box grown = inflate(box, 0.15, 0.05);
  EXPECT_DOUBLE_EQ(grown.yaw, box.yaw);
  EXPECT_TRUE(((grown.min + grown.max) - (box.min + box.max)).norm() < 1e-15);
  for (int i = 0; i < 20000; ++i) {
    // A point of the box plus a horizontal offset up to 0.15 and a vertical one up to 0.05.
    const Vector3 local(unit(engine), unit(engine), unit(engine));
    const Vector3 half = 0.5 * (box.max - box.min), centre = 0.5 * (box.max + box.min);
    const Vector3 q = 2.0 * local.array() - 1.0;
    const Vector3 in_box_frame = q.cwiseProduct(half);
    const Vector3 point(centre.x() + std::cos(box.yaw) * in_box_frame.x() - std::sin(box.yaw) * in_box_frame.y(),
                        centre.y() + std::sin(box.yaw) * in_box_frame.x() + std::cos(box.yaw) * in_box_frame.y(),
                        centre.z() + in_box_frame.z());
    const double angle = 6.283185307179586 * unit(engine), r = 0.15 * std::sqrt(unit(engine));
    const Vector3 moved = point + Vector3(r * std::cos(angle), r * std::sin(angle), 0.05 * (2.0 * unit(engine) - 1.0));
    EXPECT_LE(signed_distance(grown, moved), 1e-12);
  }
}

// The rest rope [tip - l e_z, tip] meets the inflated box, by sampling the rope.
bool rope_meets_box(double L, double l, const Box& box, double theta3, double theta4) {
  const Vector3 tip(L * std::sin(theta3) * std::cos(theta4), L * std::sin(theta3) * std::sin(theta4), L * std::cos(theta3));
  for (int k = 0; k <= 500; ++k)  // 2 mm steps: every box here is thicker
    if (signed_distance(box, tip - Vector3(0.0, 0.0, l * k / 500.0)) <= 0.0) return true;
  return false;
}

TEST(ObstacleImage, MembershipMatchesTheRestRope) {
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const test::EmbeddingSite site = test::mason_site();
  int inside = 0, disagreements = 0;
  for (int i = 0; i < 20000; ++i) {
    const double theta3 = deg(5.0 + 170.0 * unit(engine)), theta4 = deg(-200.0 + 400.0 * unit(engine));
    for (const Box& box : site.inflated) {
      const bool exact = image_contains(2.0, 1.0, box, theta3, theta4);
      inside += exact ? 1 : 0;
      // Sampling the rope can only miss a box thinner than the sample step.
      if (exact != rope_meets_box(2.0, 1.0, box, theta3, theta4)) ++disagreements;
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_LE(disagreements, 2);
}

TEST(ObstacleImage, CellsBoundSlicesAndSlicesAreExact) {
  const test::EmbeddingSite site = test::mason_site();
  std::mt19937 engine(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Box& box : site.inflated) {
    const ImageGeometry g = image_geometry(2.0, 1.0, deg(10.0), deg(160.0), box);
    const Interval az = azimuth_interval(g);
    int checked = 0;
    for (int i = 0; i < 4000; ++i) {
      const double a = az.lo - 0.05 + (az.hi - az.lo + 0.1) * unit(engine), b = a + deg(0.5) * unit(engine);
      const PitchSet cell = column_cell(g, a, b);
      for (int k = 0; k <= 8; ++k) {
        const double theta4 = a + (b - a) * k / 8.0;
        const PitchSet slice = pitch_slice(g, theta4);
        for (int s = 0; s < slice.count; ++s) {
          for (double theta3 : {slice.interval[s].lo, slice.interval[s].hi,
                                0.5 * (slice.interval[s].lo + slice.interval[s].hi)}) {
            EXPECT_TRUE(cell.contains(theta3)) << box.name;
            EXPECT_TRUE(image_contains(2.0, 1.0, box, theta3 + (theta3 == slice.interval[s].lo ? 1e-9 : -1e-9), theta4)
                        || slice.interval[s].hi - slice.interval[s].lo < 2e-9) << box.name;
            ++checked;
          }
        }
      }
    }
    EXPECT_GT(checked, 100) << box.name;
    // The theta4 slice: inside its arcs and just outside them.
    for (int i = 0; i < 400; ++i) {
      const double theta3 = g.window_lo + (g.window_hi - g.window_lo) * unit(engine);
      for (const Interval& arc : yaw_slice(g, theta3)) {
        if (arc.hi - arc.lo > 2e-6) {
          EXPECT_TRUE(image_contains(2.0, 1.0, box, theta3, arc.lo + 1e-6)) << box.name;
          EXPECT_TRUE(image_contains(2.0, 1.0, box, theta3, arc.hi - 1e-6)) << box.name;
        }
        if (arc.hi - arc.lo > 6.28) continue;  // the whole circle
        EXPECT_FALSE(image_contains(2.0, 1.0, box, theta3, arc.lo - 1e-6)) << box.name;
        EXPECT_FALSE(image_contains(2.0, 1.0, box, theta3, arc.hi + 1e-6)) << box.name;
      }
    }
  }
}

}  // namespace
}  // namespace boomgov
