// The navigation field (eqs 26-28 as implemented, docs/erg.md): the step's version, which skips
// the exact distance of every piece beyond the blend's reach on a bound and keeps only 32 pieces'
// distances, equals eq (28) evaluated over every piece of every group; and a group's pieces
// count by their geometry only (the same piece listed 40 times repels as it does once).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Eqs (26)-(28) with every stand-alone constraint and every piece's exact distance, from the
// definitions in docs/erg.md (no near list, no bounds, no cache).
Vector2 field_over_every_piece(const Artifact& a, const ConstraintSet& set, const Vector2& r, const Vector2& v) {
  const ErgParameters& erg = a.erg;
  const double span = erg.zeta - erg.delta;
  auto weight = [&](double distance) { return std::max((erg.zeta - distance) / span, 0.0); };
  Vector2 field = (r - v) / std::max((r - v).norm(), erg.eta);
  for (const ConstraintSet::HalfPlane& h : set.constraints())
    if (h.beta_v_norm > 0.0) field += weight(ConstraintSet::distance(h, v)) * (-h.beta_v / h.beta_v_norm);
  constexpr double kBlend = 1.0 * kDeg, kReach = 3.0 * kBlend;
  for (int g = 0; g < set.group_count(); ++g) {
    std::vector<double> distance;
    std::vector<Vector2> direction;
    for (std::size_t j = 0; j < a.polygons.size(); ++j) {
      if (set.group(j) != g) continue;
      direction.emplace_back();
      distance.push_back(set.polygon_distance(j, v, direction.back()));
    }
    const double nearest = *std::min_element(distance.begin(), distance.end());
    double total = 0.0;
    Vector2 away = Vector2::Zero();
    for (std::size_t k = 0; k < distance.size(); ++k) {
      const double w = std::max(std::exp(-(distance[k] - nearest) / kBlend) - std::exp(-kReach / kBlend), 0.0);
      total += w;
      away += w * direction[k];
    }
    field += weight(nearest) * away / total;
  }
  return field;
}

// Points near the pieces (within zeta of a random piece's box, where the groups repel) and over
// the whole joint-space box of the site, with random references.
std::vector<std::array<Vector2, 2>> draws(const Artifact& a, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::array<Vector2, 2>> out;
  for (int n = 0; n < count; ++n) {
    const PolygonConstraint& p = a.polygons[rng() % a.polygons.size()];
    Vector2 lo = p.vertices.front(), hi = lo;
    for (const Vector2& c : p.vertices) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
    lo.array() -= a.erg.zeta, hi.array() += a.erg.zeta;
    const Vector2 v(lo(0) + unit(rng) * (hi(0) - lo(0)), lo(1) + unit(rng) * (hi(1) - lo(1)));
    const Vector2 r(unit(rng) * 130.0 * kDeg, (unit(rng) - 0.5) * 360.0 * kDeg);
    out.push_back({r, v});
  }
  return out;
}

TEST(NavigationField, EqualsEq28OverEveryPiece) {
  const Artifact& a = testing::paper_artifact();
  const ExplicitReferenceGovernor erg(a);
  const ConstraintSet set(a);
  int repelled = 0;
  for (const auto& [r, v] : draws(a, 2000, 3)) {
    int repelling = -1;
    const Vector2 fast = erg.navigation_field(r, v, repelling);
    const Vector2 slow = field_over_every_piece(a, set, r, v);
    ASSERT_LE((fast - slow).norm(), 1e-12) << "v = " << v.transpose() / kDeg << " deg";
    repelled += repelling >= 0;
  }
  EXPECT_GT(repelled, 1000);  // the draws lie where the field repels
}

// Every piece listed 41 times: the field is the same (to rounding), though each group's near
// pieces now overflow the step's 32 kept distances.
TEST(NavigationField, APieceListedManyTimesRepelsAsOnce) {
  const Artifact& a = testing::paper_artifact();
  Artifact repeated = a;
  for (int copy = 0; copy < 40; ++copy) repeated.polygons.insert(repeated.polygons.end(), a.polygons.begin(), a.polygons.end());
  const ExplicitReferenceGovernor once(a), many(repeated);
  const ConstraintSet set(repeated);
  for (const auto& [r, v] : draws(a, 500, 4)) {
    int ignored = -1;
    const Vector2 field = once.navigation_field(r, v, ignored);
    ASSERT_LE((many.navigation_field(r, v, ignored) - field).norm(), 1e-12) << "v = " << v.transpose() / kDeg << " deg";
    ASSERT_LE((field_over_every_piece(repeated, set, r, v) - field).norm(), 1e-12) << "v = " << v.transpose() / kDeg << " deg";
  }
}

}  // namespace
}  // namespace boomgov
