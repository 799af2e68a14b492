// The tightening for a site's declared uncertainty (compiler/.../tightening.hpp,
// docs/robustness.md): each term as derived, the compiled constraints are the tightened site's
// while a run is judged against the declared limits, and bad declarations are refused.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/compiler/tightening.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

Site paper() { return load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml"); }

// Horizontal reach l sqrt(2) (tm - tm') plus the difference of the rises (exact kinematics).
double reach_difference(const Site& site, double swing) {
  const double l = site.crane.rope_length, tm = site.limits.swing;
  const SwingMargin full = swing_margin(l, tm, site.design_kinematics), reduced = swing_margin(l, tm - swing, site.design_kinematics);
  return (full.horizontal - reduced.horizontal) + (full.vertical_rise - reduced.vertical_rise);
}

TEST(Tightening, NothingDeclaredTightensNothing) {
  const ConstraintTightening t = tightening_for(paper());
  EXPECT_EQ(t.swing, 0.0);
  EXPECT_EQ(t.pitch, 0.0);
  EXPECT_EQ(t.yaw, 0.0);
  EXPECT_EQ(t.load_radius, 0.0);
}

TEST(Tightening, NoiseTakesItsBoundOffEveryAngleAndMovesTheLoad) {
  Site site = paper();
  site.uncertainty.noise_angle = 0.2 * kDeg;
  const ConstraintTightening t = tightening_for(site);
  EXPECT_DOUBLE_EQ(t.swing, 0.2 * kDeg);
  EXPECT_DOUBLE_EQ(t.pitch, 0.2 * kDeg);
  // The tip L sqrt(2) noise, the load l sqrt(2) noise more, and the reach lost to the swing margin.
  const double l = site.crane.rope_length, L = site.crane.boom_length;
  EXPECT_NEAR(t.load_radius, reach_difference(site, t.swing) + std::numbers::sqrt2 * (L + l) * 0.2 * kDeg, 1e-12);
}

TEST(Tightening, RopeToleranceGrowsTheLoadByItsShare) {
  Site site = paper();
  site.uncertainty.rope_tolerance = 0.1;
  const ConstraintTightening t = tightening_for(site);
  EXPECT_EQ(t.swing, 0.0);
  EXPECT_EQ(t.pitch, 0.0);
  EXPECT_DOUBLE_EQ(t.load_radius, 0.1 * site.crane.rope_length);
}

TEST(Tightening, WindIsTwiceTheDeflectionAndThePeakOffset) {
  Site site = paper();
  site.limits.yaw_min = -170.0 * kDeg;
  site.limits.yaw_max = 170.0 * kDeg;
  site.uncertainty.wind_mean = 0.6;
  site.uncertainty.wind_gust = 0.4;
  const ConstraintTightening t = tightening_for(site);
  const double mg = site.crane.payload_mass * site.crane.gravity;
  EXPECT_NEAR(t.swing, 2.0 * std::atan(1.0 / mg), 1e-15);
  EXPECT_GT(t.pitch, 0.0);  // the inner loop gives way to a force
  EXPECT_GT(t.yaw, 0.0);           // the yaw range declared above
  // The lightly damped pitches near 90 deg are left out: the stability margin is raised.
  EXPECT_GT(t.stability_margin, site.compiler.stability_margin);
  EXPECT_GT(t.load_radius, reach_difference(site, t.swing));  // and the boom's offset moves the load
  const Site s = tightened(site, t);
  EXPECT_DOUBLE_EQ(s.limits.swing, site.limits.swing - t.swing);
  EXPECT_DOUBLE_EQ(s.load_radius, site.load_radius + t.load_radius);
  EXPECT_DOUBLE_EQ(s.limits.pitch_min, site.limits.pitch_min + t.pitch);
  EXPECT_DOUBLE_EQ(s.limits.pitch_max, site.limits.pitch_max - t.pitch);
  EXPECT_DOUBLE_EQ(*s.limits.yaw_max, *site.limits.yaw_max - t.yaw);
  EXPECT_DOUBLE_EQ(s.compiler.stability_margin, t.stability_margin);
}

TEST(Tightening, UnderWindTheGovernorAppliesNoLightlyDampedPitch) {
  Site site = paper();
  site.scenarios.front().references[1].target(0) = 80.0 * kDeg;  // 88 deg is too near 90 deg under wind
  CompileReport report;
  const Artifact calm = compile_site(site, report).artifact;
  site.uncertainty.wind_mean = 0.3;
  const Artifact windy = compile_site(site, report).artifact;
  ASSERT_EQ(calm.load_cases.at(0).certified_pitch.size(), 2u);
  ASSERT_EQ(windy.load_cases.at(0).certified_pitch.size(), 2u);
  // The gap around 90 deg widens, the margin certified is the raised one.
  EXPECT_LT(windy.load_cases.at(0).certified_pitch[0][1], calm.load_cases.at(0).certified_pitch[0][1] - 1.0 * kDeg);
  EXPECT_GT(windy.load_cases.at(0).certified_pitch[1][0], calm.load_cases.at(0).certified_pitch[1][0] + 1.0 * kDeg);
  EXPECT_DOUBLE_EQ(windy.stability_margin, windy.tightening.stability_margin);
  EXPECT_GT(windy.tightening.load_radius, 0.0);
}

TEST(Tightening, TheLightestDeclaredPayloadSetsTheSwingMargin) {
  Site site = paper();
  site.uncertainty.wind_mean = 0.3;
  const double nominal = tightening_for(site).swing;
  site.payload = {2.0, 5.0, 0.05, true};  // measured 2..5 kg to 5 %: the lightest true load 2 / 1.05 kg
  const double lightest = tightening_for(site).swing;
  EXPECT_NEAR(lightest, 2.0 * std::atan(0.3 / (2.0 / 1.05 * site.crane.gravity)), 1e-15);
  EXPECT_GT(lightest, nominal);
}

TEST(Tightening, AMarginLargerThanALimitIsRefusedWithOneLine) {
  Site site = paper();
  site.uncertainty.wind_mean = 5.0;
  try {
    tightening_for(site);
    FAIL() << "5 N leaves no swing range";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mason_wall.yaml: uncertainty: the swing margin"), std::string::npos) << e.what();
  }
}

TEST(Tightening, TheArtifactEmbedsTheTightenedSiteAndJudgesByTheDeclaredOne) {
  Site site = paper();
  site.uncertainty.noise_angle = 0.1 * kDeg;
  site.uncertainty.rope_tolerance = 0.05;
  CompileReport report;
  const Artifact a = compile_site(site, report).artifact;
  EXPECT_DOUBLE_EQ(a.limits.swing_limit, site.limits.swing);
  EXPECT_DOUBLE_EQ(a.limits.theta3_max, site.limits.pitch_max);
  EXPECT_DOUBLE_EQ(a.uncertainty.rope_tolerance, 0.05);
  const SafetyLimits constrained = a.constrained_limits();
  EXPECT_DOUBLE_EQ(constrained.swing_limit, site.limits.swing - a.tightening.swing);
  for (const LinearConstraint& c : a.constraints) {
    if (c.kind == ConstraintKind::swing) {
      EXPECT_DOUBLE_EQ(c.d, constrained.swing_limit);
    }
    if (c.kind == ConstraintKind::pitch_max) {
      EXPECT_DOUBLE_EQ(c.d, site.limits.pitch_max - a.tightening.pitch);
    }
  }
  // The obstacles are inflated by the tightened load radius, and the artifact still loads.
  EXPECT_NEAR(a.obstacles.front().inflated.max(2) - a.obstacles.front().box.max(2), site.load_radius + a.tightening.load_radius, 1e-12);
  const CompiledSite untightened = compile_site(paper(), report);
  EXPECT_GT(a.obstacles.front().inflated.max(2), untightened.artifact.obstacles.front().inflated.max(2));
}

}  // namespace
}  // namespace boomgov
