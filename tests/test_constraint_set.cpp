// ConstraintSet: its fast dynamic safety margin (block-structured Lyapunov forms, polygon grid)
// equals a brute-force evaluation of eqs (22)-(24) with every full P, everywhere; its obstacle
// groups and near lists are what the navigation field needs (docs/erg.md).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "boomgov/runtime/constraint_set.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

// Eqs (22)-(24) term by term, with each full P. The denominator beta' P^-1 beta depends on the
// constraint only: computed once per constraint (an LDLT per half-plane per sample made this
// test the slowest of the sanitized suite), still from the full P, never from the set's shapes.
struct BruteForce {
  explicit BruteForce(const Artifact& a) : artifact(a) {
    for (const LinearConstraint& c : a.constraints) linear.push_back(c.beta.dot(c.P.ldlt().solve(c.beta)));
    for (const LinearConstraint& c : a.edges) edge.push_back(c.beta.dot(c.P.ldlt().solve(c.beta)));
  }
  static double half_plane_margin(const LinearConstraint& c, double denominator, const Vector8& x, const Vector2& v) {
    const Vector8 e = x - equilibrium_state(v);
    const double threshold = std::max(c.d - c.beta.dot(equilibrium_state(v)), 0.0);
    return threshold * threshold / denominator - e.dot(c.P * e);
  }
  double margin(const Vector8& x, const Vector2& v) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < artifact.constraints.size(); ++i)
      best = std::min(best, half_plane_margin(artifact.constraints[i], linear[i], x, v));
    for (const PolygonConstraint& p : artifact.polygons) {
      double polygon = -std::numeric_limits<double>::infinity();
      for (const int e : p.edges) {
        const auto k = static_cast<std::size_t>(e);
        polygon = std::max(polygon, half_plane_margin(artifact.edges[k], edge[k], x, v));
      }
      best = std::min(best, polygon);
    }
    return best;
  }
  const Artifact& artifact;
  std::vector<double> linear, edge;  // beta' P^-1 beta of each constraint, each edge
};

// Sanitized builds draw fewer states (docs/robustness.md, "Sanitizers"): the same draw, its first
// fifth; a mismatch anywhere in the set still shows at a few thousand states.
#ifdef BOOMGOV_SANITIZED
constexpr int kStates = 10000;
#else
constexpr int kStates = 50000;
#endif

TEST(ConstraintSet, MarginEqualsBruteForceEverywhere) {
  const Artifact& a = testing::design_pitch_paper_site().artifact;  // the constraints' own P (tables: PitchTable)
  const ConstraintSet set(a);
  EXPECT_GT(set.shape_count(), 0) << "the compiler's P should be block scalings of a few shapes";
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), yaw(-8.0, 8.0);
  const BruteForce brute_force(a);
  int culled = 0, sign_checks = 0;
  for (int n = 0; n < kStates; ++n) {
    // Small tracking errors (culling is on) and, now and then, large ones (it falls back).
    std::normal_distribution<double> error(0.0, n % 10 == 0 ? 0.3 : 0.02);
    const Vector2 v(pitch(rng), yaw(rng));
    Vector8 x = equilibrium_state(v);
    for (int i = 0; i < 8; ++i) x(i) += error(rng);
    int limiting = -1;
    ConstraintSet::Evaluated evaluated;
    const double fast = set.margin(x, v, limiting, evaluated);
    const double exact = brute_force.margin(x, v);
    culled += !evaluated.all;
    ASSERT_NEAR(fast, exact, 1e-9 * (1.0 + std::abs(exact))) << "v = " << v.transpose() << ", x = " << x.transpose();
    sign_checks += (fast >= 0.0) == (exact >= 0.0);
  }
  EXPECT_GT(culled, kStates / 2) << "the grid should skip far polygons most of the time";
  EXPECT_EQ(sign_checks, kStates);
}

TEST(ConstraintSet, PolygonsLeftOutAreFartherThanTheRepulsionReaches) {
  const Artifact& a = testing::paper_artifact();
  const ConstraintSet set(a);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), yaw(-8.0, 8.0);
  for (int n = 0; n < 20000; ++n) {
    const Vector2 v(pitch(rng), yaw(rng));
    int limiting = -1;
    ConstraintSet::Evaluated evaluated;
    set.margin(equilibrium_state(v), v, limiting, evaluated);
    if (evaluated.all) continue;
    std::vector<bool> listed(set.polygon_count(), false);
    for (const int* j = evaluated.begin; j != evaluated.end; ++j) listed[static_cast<std::size_t>(*j)] = true;
    for (std::size_t j = 0; j < set.polygon_count(); ++j) {
      if (listed[j]) continue;
      Vector2 away;
      ASSERT_GE(set.polygon_distance(j, v, away), set.near_distance()) << "polygon " << j << " at v = " << v.transpose();
    }
  }
}

// A piece's distance (the field's D_j and its direction) against every edge's segment, v
// inside a piece included: the skipped edges (v well inside their line) never hold the nearest
// point, and the one square root per piece changes no value. Its bound (disc and box, which the
// field skips pieces on) never exceeds it.
TEST(ConstraintSet, PolygonDistanceEqualsTheNearestSegment) {
  const Artifact& a = testing::paper_artifact();
  const ConstraintSet set(a);
  std::mt19937 rng(13);
  int inside = 0;
  for (std::size_t j = 0; j < a.polygons.size(); ++j) {
    const std::vector<Vector2>& corners = a.polygons[j].vertices;
    Vector2 lo = corners.front(), hi = corners.front();
    for (const Vector2& c : corners) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
    const Vector2 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo) + Vector2::Constant(0.05);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int n = 0; n < 400; ++n) {
      const Vector2 v = centre + Vector2(unit(rng) * 2.0 * half(0), unit(rng) * 2.0 * half(1));
      double nearest = std::numeric_limits<double>::infinity();
      Vector2 point = Vector2::Zero();
      for (std::size_t l = 0; l < corners.size(); ++l) {
        const Vector2& p0 = corners[l];
        const Vector2 d = corners[(l + 1) % corners.size()] - p0;
        const Vector2 q = p0 + std::clamp((v - p0).dot(d) / d.squaredNorm(), 0.0, 1.0) * d;
        if ((v - q).norm() < nearest) nearest = (v - q).norm(), point = q;
      }
      Vector2 away;
      const double distance = set.polygon_distance(j, v, away);
      ASSERT_LE(set.polygon_distance_bound(j, v), distance) << "polygon " << j << " at v = " << v.transpose();
      if (distance == 0.0) {
        ++inside;
        continue;  // (inside by the half-planes, which the compiler draws through these corners)
      }
      ASSERT_NEAR(distance, nearest, 1e-12) << "polygon " << j << " at v = " << v.transpose();
      EXPECT_NEAR(away.norm(), 1.0, 1e-12);
      EXPECT_NEAR(away.dot(v - point), nearest, 1e-9) << "polygon " << j << " at v = " << v.transpose();
    }
  }
  EXPECT_GT(inside, 0);  // the draw reaches inside the pieces too
}

// The field's list: each group's pieces contiguous, and every polygon left out farther than
// near_distance (>= zeta: it would not repel).
TEST(ConstraintSet, NearListsGroupsContiguouslyAndLeavesOutOnlyFarPolygons) {
  const Artifact& a = testing::paper_artifact();
  const ConstraintSet set(a);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), yaw(-8.0, 8.0);
  for (int n = 0; n < 20000; ++n) {
    const Vector2 v(pitch(rng), yaw(rng));
    const ConstraintSet::Evaluated near = set.near(v);
    std::vector<bool> listed(set.polygon_count(), false), closed(static_cast<std::size_t>(set.group_count()), false);
    int previous = -1;
    for (const int* j = near.begin; j != near.end; ++j) {
      listed[static_cast<std::size_t>(*j)] = true;
      const int g = set.group(static_cast<std::size_t>(*j));
      if (g != previous) {
        ASSERT_FALSE(previous >= 0 && closed[static_cast<std::size_t>(g)]) << "group " << g << " split at v = " << v.transpose();
        if (previous >= 0) closed[static_cast<std::size_t>(previous)] = true;
        previous = g;
      }
    }
    for (std::size_t j = 0; j < set.polygon_count(); ++j) {
      if (listed[j]) continue;
      Vector2 away;
      ASSERT_GE(set.polygon_distance(j, v, away), set.near_distance()) << "polygon " << j << " at v = " << v.transpose();
    }
  }
}

double segment_distance(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d) {
  auto point = [](const Vector2& p, const Vector2& s, const Vector2& e) {
    const double t = std::clamp((p - s).dot(e - s) / (e - s).squaredNorm(), 0.0, 1.0);
    return (p - (s + t * (e - s))).norm();
  };
  auto cross = [](const Vector2& u, const Vector2& w) { return u(0) * w(1) - u(1) * w(0); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;  // proper crossing
  return std::min({point(a, c, d), point(b, c, d), point(c, a, b), point(d, a, b)});
}

// Groups = connected components of "lists a common obstacle, or touches", recomputed here by
// brute force from the artifact's vertices (segment distances and containment), on the paper's
// site and on that site with its wall cut into three abutting boxes (as a scan cuts it): the
// three are one group, as the whole wall is.
TEST(ConstraintSet, GroupsAreTheObstaclesAsTheirPiecesConnectThem) {
  Site cut = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  cut.compiler.body_images = false;
  const Box wall = cut.obstacles[0];
  ASSERT_EQ(wall.name, "wall");
  cut.obstacles.erase(cut.obstacles.begin());
  for (int k = 0; k < 3; ++k) {
    Box part = wall;
    part.name = "wall_" + std::to_string(k + 1);
    part.min(1) = wall.min(1) + k * (wall.max(1) - wall.min(1)) / 3;
    part.max(1) = wall.min(1) + (k + 1) * (wall.max(1) - wall.min(1)) / 3;
    cut.obstacles.push_back(part);
  }
  CompileReport report;
  const Artifact cut_artifact = compile_site(cut, report).artifact;
  for (const Artifact* artifact : {&testing::paper_artifact(), &cut_artifact}) {
    const Artifact& a = *artifact;
    const ConstraintSet set(a);
    const std::size_t n = a.polygons.size();
    auto touch = [&](std::size_t i, std::size_t k) {
      const std::vector<Vector2>&p = a.polygons[i].vertices, &q = a.polygons[k].vertices;
      Vector2 away;
      if (set.polygon_distance(k, p[0], away) <= 1e-7 || set.polygon_distance(i, q[0], away) <= 1e-7) return true;
      for (std::size_t e = 0; e < p.size(); ++e)
        for (std::size_t f = 0; f < q.size(); ++f)
          if (segment_distance(p[e], p[(e + 1) % p.size()], q[f], q[(f + 1) % q.size()]) <= 1e-7) return true;
      return false;
    };
    auto related = [&](std::size_t i, std::size_t k) {
      for (const std::string& o : a.polygons[i].obstacles)
        if (std::find(a.polygons[k].obstacles.begin(), a.polygons[k].obstacles.end(), o) != a.polygons[k].obstacles.end()) return true;
      return touch(i, k);
    };
    std::vector<int> component(n, -1);
    int components = 0;
    for (std::size_t start = 0; start < n; ++start) {
      if (component[start] >= 0) continue;
      std::vector<std::size_t> stack{start};
      component[start] = components;
      while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        for (std::size_t k = 0; k < n; ++k)
          if (component[k] < 0 && related(i, k)) component[k] = components, stack.push_back(k);
      }
      ++components;
    }
    EXPECT_EQ(set.group_count(), components);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = i + 1; k < n; ++k)
        ASSERT_EQ(set.group(i) == set.group(k), component[i] == component[k]) << "polygons " << i << " and " << k;
    std::printf("%zu polygons, %d obstacle groups\n", n, set.group_count());
  }
  const ConstraintSet set(cut_artifact);
  std::vector<int> wall_groups;
  for (std::size_t j = 0; j < cut_artifact.polygons.size(); ++j)
    for (const std::string& o : cut_artifact.polygons[j].obstacles)
      if (o.rfind("wall_", 0) == 0 && cut_artifact.polygons[j].yaw_copy == 0) wall_groups.push_back(set.group(j));
  ASSERT_FALSE(wall_groups.empty());
  EXPECT_EQ(std::count(wall_groups.begin(), wall_groups.end(), wall_groups[0]), static_cast<long>(wall_groups.size()));
}

}  // namespace
}  // namespace boomgov
