// The certified pitch range of the inner loop (compiler/.../loop_certificate.hpp): the paper's
// fixed K is certified only below the horizontal boom, the schedule everywhere but a narrow band
// around 90 deg, the sampled loop matches an independent integration, and a slow control period
// fails where the continuous loop holds.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {


Site paper_site() { return load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml"); }

Controller fixed_gain(const Site& site) {
  Site fixed = site;
  fixed.controller.gain_schedule = false;
  return design_controller(fixed);
}

TEST(LoopCertificate, PapersFixedGainIsCertifiedOnlyBelowTheHorizontalBoom) {
  const Site site = paper_site();
  const Controller c = fixed_gain(site);
  ASSERT_TRUE(c.schedule.empty());
  const LoopCertificate l = certify_loop(c, 10 * kDeg, 160 * kDeg, 1e-3, 0.02);
  ASSERT_EQ(l.certified.size(), 1u);
  EXPECT_DOUBLE_EQ(l.certified[0].lo, 10 * kDeg);
  EXPECT_GT(l.certified[0].hi, 85 * kDeg);
  EXPECT_LT(l.certified[0].hi, 90 * kDeg);
  // The end is a certified point and just beyond it the margin fails (bisection to 1e-7 rad).
  EXPECT_GE(continuous_decay_rate(c, l.certified[0].hi), 0.02);
  EXPECT_LT(continuous_decay_rate(c, l.certified[0].hi + 2e-7), 0.02);
  EXPECT_LT(continuous_decay_rate(c, 105 * kDeg), 0.0);  // the paper's start: unstable with its K
  EXPECT_FALSE(l.contains(105 * kDeg));
  EXPECT_TRUE(l.contains(60 * kDeg));
  EXPECT_FALSE(l.sampling_fails);
}

TEST(LoopCertificate, ScheduleLeavesOnlyANarrowBandAroundNinetyDegrees) {
  const Site site = paper_site();
  Site scheduled = site;
  scheduled.controller.gain_schedule = true;
  const Controller c = design_controller(scheduled);
  ASSERT_FALSE(c.schedule.empty());
  const LoopCertificate l = certify_loop(c, 10 * kDeg, 160 * kDeg, 1e-3, 0.02);
  ASSERT_EQ(l.certified.size(), 2u);
  EXPECT_DOUBLE_EQ(l.certified[0].lo, 10 * kDeg);
  EXPECT_DOUBLE_EQ(l.certified[1].hi, 160 * kDeg);
  // At 90 deg the radial swing is uncontrollable (docs/model.md section 7): no gain helps.
  EXPECT_LT(l.certified[0].hi, 90 * kDeg);
  EXPECT_GT(l.certified[1].lo, 90 * kDeg);
  EXPECT_LT(l.certified[1].lo - l.certified[0].hi, 2 * kDeg);
  EXPECT_NEAR(continuous_decay_rate(c, 90 * kDeg), 0.0, 1e-9);
  EXPECT_TRUE(l.contains(105 * kDeg));
}

// Phi - Gamma K from integrating xdot = A x + B u with u = -K x(0) held over T (RK4, 1000
// substeps), column by column: an independent route to the zero-order-hold discretisation.
TEST(LoopCertificate, SampledRateMatchesAnIntegratedSampledLoop) {
  const Site site = paper_site();
  const Controller c = fixed_gain(site);
  for (const double theta3 : {30 * kDeg, 60 * kDeg, 85 * kDeg}) {
    for (const double period : {1e-3, 0.02, 0.05}) {
      const Linearization lin = linearize_at_equilibrium(c.model, Vector2(theta3, 0.0));
      const Matrix28 K = c.gain_at(theta3);
      Matrix8 sampled;
      for (int j = 0; j < 8; ++j) {
        Vector8 x = Vector8::Unit(j);
        const Vector2 u = -K * x;
        const int n = 1000;
        const double h = period / n;
        for (int i = 0; i < n; ++i) {
          auto f = [&](const Vector8& y) -> Vector8 { return lin.A * y + lin.B * u; };
          const Vector8 k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
          x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
        sampled.col(j) = x;
      }
      const double radius = Eigen::EigenSolver<Matrix8>(sampled, false).eigenvalues().cwiseAbs().maxCoeff();
      EXPECT_NEAR(sampled_decay_rate(c, theta3, period), -std::log(radius) / period, 1e-6) << theta3 << " " << period;
    }
  }
  // As T -> 0 the sampled loop decays as the continuous one.
  EXPECT_NEAR(sampled_decay_rate(c, 60 * kDeg, 1e-4), continuous_decay_rate(c, 60 * kDeg), 1e-3);
}

TEST(LoopCertificate, ThirtyMillisecondsFailWhereTheContinuousLoopHolds) {
  const Controller c = fixed_gain(paper_site());
  const LoopCertificate l = certify_loop(c, 10 * kDeg, 160 * kDeg, 0.03, 0.02);
  EXPECT_FALSE(l.continuous.empty());
  EXPECT_TRUE(l.sampling_fails);
  EXPECT_LT(l.sampling_worst_rate, 0.0);  // not only slow: the samples grow
}

}  // namespace
}  // namespace boomgov
