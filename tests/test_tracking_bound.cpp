// The tracking bound (runtime/.../tracking_bound.hpp, docs/erg.md "Tracking bound"): E(v) is
// the largest pitch error (on its 0.25 deg step, up to 30 deg) over which the loop's secant
// stiffness keeps half of its linear stiffness on both sides; heavier loads on the same gain
// shrink it.
#include <gtest/gtest.h>

#include <cmath>

#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/tracking_bound.hpp"
#include "boomgov/runtime/units.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

// Whether the secant stiffness at error e (both signs) keeps half of the linear one at v.
bool holds(const Controller& c, double v, double e) {
  const double gain = c.gain_at(v)(0, 2);
  const double held = equilibrium_input(c.model, v)(0);
  auto secant = [&](double d) { return (equilibrium_input(c.model, v + d)(0) - held) / d; };
  const double linear = gain + 0.5 * (secant(1e-6) + secant(-1e-6));
  return gain + secant(e) >= 0.5 * linear && gain + secant(-e) >= 0.5 * linear;
}

TEST(TrackingBound, IsTheLargestErrorTheGainHoldsTheLoadOver) {
  const Artifact& a = testing::paper_artifact();
  for (const double payload : {3.5, 5.0, 7.0, 8.5}) {
    Controller c = a.controller();
    c.model.parameters.payload_mass = payload;
    TrackingBound bound(a.limits.theta3_min, a.limits.theta3_max);
    bound.compute(c);
    for (double v = a.limits.theta3_min; v <= a.limits.theta3_max; v += TrackingBound::kStep) {
      const double e = bound.at(v + 1e-9);  // at a grid point: that point's own value or its neighbour's, if smaller
      if (e > 0.0) {
        EXPECT_TRUE(holds(c, v, e)) << payload << " kg at " << v / kDeg << " deg";
      }
    }
    // On the grid: E itself holds and one step more does not (unless E is the cap).
    for (int i = 0; i < 100; i += 7) {
      const double v = a.limits.theta3_min + i * TrackingBound::kStep;
      TrackingBound one(v, v);
      one.compute(c);
      const double e = one.at(v);
      EXPECT_TRUE(e == 0.0 || holds(c, v, e));
      if (e + TrackingBound::kErrorStep <= TrackingBound::kMaxError) {
        EXPECT_FALSE(holds(c, v, e + TrackingBound::kErrorStep)) << v / kDeg;
      }
    }
  }
}

TEST(TrackingBound, HeavierLoadsOnTheSameGainShrinkIt) {
  const Artifact& a = testing::paper_artifact();
  double previous[2] = {1e9, 1e9};
  for (const double payload : {3.5, 5.0, 7.0, 8.0}) {
    Controller c = a.controller();
    c.model.parameters.payload_mass = payload;
    TrackingBound bound(a.limits.theta3_min, a.limits.theta3_max);
    bound.compute(c);
    const double at[2] = {bound.at(60 * kDeg), bound.at(85 * kDeg)};
    for (int k = 0; k < 2; ++k) {
      EXPECT_LE(at[k], previous[k]) << payload << " kg";
      previous[k] = at[k];
    }
  }
  // The paper's own load on its gain: at least 23 deg everywhere (the paper run's largest lag is
  // 10.3 deg, so the bound never sets its margin: its trajectory is byte for byte the same).
  TrackingBound paper(a.limits.theta3_min, a.limits.theta3_max);
  paper.compute(a.controller());
  for (double v = a.limits.theta3_min; v <= 126 * kDeg; v += kDeg) EXPECT_GE(paper.at(v), 23 * kDeg) << v / kDeg;
}

}  // namespace
}  // namespace boomgov
