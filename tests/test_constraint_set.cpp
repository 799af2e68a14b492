// ConstraintSet's fast dynamic safety margin (block-structured Lyapunov forms, polygon grid)
// equals a brute-force evaluation of eqs (22)-(24) with every full P, everywhere.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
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
  const Artifact& a = testing::paper_artifact();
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

}  // namespace
}  // namespace boomgov
