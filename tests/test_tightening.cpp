// The tightening for a site's declared uncertainty (compiler/.../tightening.hpp,
// docs/robustness.md): each term as derived, the compiled constraints are the tightened site's
// while a run is judged against the declared limits, and bad declarations are refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/compiler/tightening.hpp"
#include "boomgov/runtime/integrator.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

// The gust frequency sweep's step [Hz]: coarser in sanitized builds (docs/robustness.md, "Sanitizers").
#ifdef BOOMGOV_SANITIZED
constexpr double kGustSweepStep = 0.03;
#else
constexpr double kGustSweepStep = 0.01;
#endif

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

// A tightening that leaves less than a quarter of a limit compiles with a warning naming it.
TEST(Tightening, ATighteningThatLeavesAlmostNothingIsWarnedOf) {
  Site site = paper();
  site.limits.torque_u3 = 100.0;
  ConstraintTightening t;
  t.swing = 0.5 * site.limits.swing, t.pitch = 1.0 * kDeg, t.torque_u3 = 10.0;
  EXPECT_TRUE(tightening_warnings(site, t).empty());
  t.swing = 0.99 * site.limits.swing;
  t.torque_u3 = 80.0;
  const std::vector<std::string> warnings = tightening_warnings(site, t);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("mason_wall.yaml: uncertainty: the tightening leaves 0.05 deg of limits.swing (5 deg, less than 25 %)"),
            std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[1].find("leaves 20 N m of limits.torque.u3 (100 N m"), std::string::npos) << warnings[1];
  // compile_site reports them: a yaw range whose ends lose 80 % of it to the wind's yaw offset
  // (the paper's start and references lie too near the wall for a wind's load radius).
  Site windy = paper();
  windy.uncertainty.wind_mean = 0.5;
  windy.limits.yaw_min = -170.0 * kDeg;
  windy.limits.yaw_max = 170.0 * kDeg;
  const double yaw_taken = tightening_for(windy).yaw;
  windy.limits.yaw_min = -yaw_taken / 0.8;
  windy.limits.yaw_max = yaw_taken / 0.8;
  windy.scenarios.clear();
  CompileReport report;
  compile_site(windy, report);
  bool warned = false;
  for (const std::string& w : report.warnings) warned |= w.find("of limits.yaw's range") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Tightening, NoiseTakesItsBoundOffEveryAngleAndWhatTheGainMakesOfIt) {
  Site site = paper();
  site.uncertainty.noise_angle = 0.2 * kDeg;
  const ConstraintTightening t = tightening_for(site);
  // The bound itself (the governor sees the measured angles) and the loop's answer to -K n.
  EXPECT_GT(t.swing, 0.2 * kDeg);
  EXPECT_GT(t.pitch, 0.2 * kDeg);
  // The tip L sqrt(2) noise, the load l sqrt(2) noise more, the reach lost to the swing margin,
  // and the tip's offset from the loop's answer.
  const double l = site.crane.rope_length, L = site.crane.boom_length;
  EXPECT_GT(t.load_radius, reach_difference(site, t.swing) + std::numbers::sqrt2 * (L + l) * 0.2 * kDeg);
  // The loop's answer is linear in the bound: twice the noise, twice the part beyond the bound.
  site.uncertainty.noise_angle = 0.4 * kDeg;
  const ConstraintTightening twice = tightening_for(site);
  EXPECT_NEAR(twice.swing - 0.4 * kDeg, 2.0 * (t.swing - 0.2 * kDeg), 1e-9);
  EXPECT_NEAR(twice.pitch - 0.4 * kDeg, 2.0 * (t.pitch - 0.2 * kDeg), 1e-9);
}

TEST(Tightening, RopeToleranceGrowsTheLoadByItsShare) {
  Site site = paper();
  site.uncertainty.rope_tolerance = 0.1;
  const ConstraintTightening t = tightening_for(site);
  EXPECT_EQ(t.swing, 0.0);
  EXPECT_EQ(t.pitch, 0.0);
  EXPECT_DOUBLE_EQ(t.load_radius, 0.1 * site.crane.rope_length);
}

// The wind's swing margin is the loop's L1 gain, at least the pendulum's step bound, within half
// the swing limit (the least damped pitches left out); its pitch and yaw margins the peak offsets.
TEST(Tightening, WindIsAtLeastTwiceTheDeflectionAndThePeakOffset) {
  Site site = paper();
  site.limits.yaw_min = -170.0 * kDeg;
  site.limits.yaw_max = 170.0 * kDeg;
  site.uncertainty.wind_mean = 0.3;
  site.uncertainty.wind_gust = 0.2;
  const ConstraintTightening t = tightening_for(site);
  const double mg = site.crane.payload_mass * site.crane.gravity;
  EXPECT_GT(t.swing, 2.0 * std::atan(0.5 / mg));  // the lightly damped pitches kept swing more
  EXPECT_LT(t.swing, 0.55 * site.limits.swing);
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
  site.scenarios.front().references[1].target(0) = 76.0 * kDeg;  // 88 deg is too near 90 deg under wind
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

// Each loop's wind swing is at least its true payload's pendulum step bound: the lightest true
// payload the site declares swings furthest.
TEST(Tightening, TheLightestDeclaredPayloadSetsTheWindsSwingMargin) {
  Site site = paper();
  site.uncertainty.wind_mean = 0.3;
  site.payload = {2.0, 5.0, 0.05, true};  // measured 2..5 kg to 5 %: the lightest true load 2 / 1.05 kg
  const double lightest = 2.0 / 1.05, floor = 2.0 * std::atan(0.3 / (lightest * site.crane.gravity));
  const Controller controller = design_controller(site, 2.0, schedules_gain(site));
  const DisturbanceOffsets light = disturbance_offsets(site, controller, lightest, 40.0 * kDeg);
  EXPECT_GE(light.angles.head<2>().maxCoeff(), floor);
  EXPECT_GT(floor, 2.0 * std::atan(0.3 / (site.crane.payload_mass * site.crane.gravity)));
  EXPECT_GE(tightening_for(site).swing, floor);
}

// Every source declared at once, with integral action (seven inputs of the loop): the loop's
// answer at a pitch is at least each source's alone, and the swing margin at least the wind's
// step bound plus the noise. (Until session 17 the seventh input overflowed a fixed-size matrix:
// the loop's gravity read 0 and the margin came out as the noise alone, or as 180 deg.)
TEST(Tightening, EverySourceAtOnceAnswersAtLeastAsMuchAsEachAlone) {
  Site all = paper();
  all.controller.weights.integral = kDefaultIntegralWeights;
  all.payload = {3.0, 4.0, 0.05, true};
  all.uncertainty.wind_mean = 0.2;
  all.uncertainty.noise_angle = 0.1 * kDeg;
  Site wind = all, noise = all;
  wind.uncertainty.noise_angle = 0.0;
  noise.uncertainty.wind_mean = 0.0;
  const Controller controller = design_controller(all, 3.0, schedules_gain(all));
  for (const double pitch : {20.0 * kDeg, 60.0 * kDeg, 110.0 * kDeg}) {
    const DisturbanceOffsets both = disturbance_offsets(all, controller, 3.0 / 1.05, pitch);
    for (const Site& alone : {wind, noise}) {
      const DisturbanceOffsets one = disturbance_offsets(alone, controller, 3.0 / 1.05, pitch);
      for (int i = 0; i < 4; ++i) EXPECT_GE(both.angles(i), one.angles(i)) << i;
      for (int i = 0; i < 2; ++i) EXPECT_GE(both.torque(i), one.torque(i)) << i;
    }
  }
  const ConstraintTightening t = tightening_for(all);
  EXPECT_GE(t.swing, 2.0 * std::atan(0.2 / (3.0 / 1.05 * all.crane.gravity)) + 0.1 * kDeg);
  EXPECT_LE(t.swing, 0.8 * all.limits.swing);
  EXPECT_GT(t.load_radius, 0.0);
}

// A gust at the loop's swing frequency pumps the load: near the certified gap, where the loop
// damps the swing little, beyond the pendulum's step bound 2 atan(F / (m g)) (which the swing
// margin was until session 17: 1.0 deg for 0.3 N, against 4.9 deg at 85 deg). The swing margin is
// the loop's L1 gain, which bounds every time course: the worst sinusoid of the declared bound,
// on the nonlinear crane held at the edges of the certified range, stays within it.
TEST(Tightening, AGustAtTheSwingFrequencyStaysWithinTheSwingMargin) {
  for (const bool integral : {false, true}) {
    Site site = paper();
    site.scenarios.front().references[1].target(0) = 76.0 * kDeg;  // 88 deg is too near 90 deg under wind
    if (integral) site.controller.weights.integral = kDefaultIntegralWeights;
    site.uncertainty.wind_gust = 0.3;
    CompileReport report;
    const Artifact artifact = compile_site(site, report).artifact;
    const ConstraintTightening t = tightening_for(site);
    ASSERT_EQ(artifact.load_cases.at(0).certified_pitch.size(), 2u);
    const Controller controller = design_controller(site, site.crane.payload_mass, schedules_gain(site));
    const double F = site.uncertainty.wind_gust;
    const double step_bound = 2.0 * std::atan(F / (site.crane.payload_mass * site.crane.gravity));
    double worst = 0.0;
    const auto& certified = artifact.load_cases.at(0).certified_pitch;
    for (const double pitch : {40.0 * kDeg, certified[0][1] - 0.2 * kDeg, certified[1][0] + 0.2 * kDeg}) {
      const double bound = disturbance_offsets(site, controller, site.crane.payload_mass, pitch).angles.head<2>().maxCoeff();
      const Vector2 v(pitch, 0.0);
      double peak = 0.0;
      for (int axis = 0; axis < 2; ++axis)
        for (double hz = 0.30; hz <= 0.60; hz += kGustSweepStep) {
          Vector8 x = equilibrium_state(v);
          Vector2 u = Vector2::Zero(), xi = Vector2::Zero();
          constexpr double h = 2e-3;
          for (int k = 0; k < 15000; ++k) {  // 30 s: the response has settled into the gust's period
            if (k % 5 == 0) {                 // the 10 ms control period
              u = controller.torque(x, v, xi);
              xi = controller.integrate(xi, x, v);
            }
            peak = std::max({peak, std::abs(x(0)), std::abs(x(1))});
            const Vector3 force = F * std::sin(2.0 * std::numbers::pi * hz * k * h) * Vector3::Unit(axis);
            ASSERT_TRUE(rk4_step(controller.model, x, u, force, h));
          }
        }
      std::printf("integral %d, pitch %.2f deg: worst gust's swing %.3f deg, bound %.3f, swing margin %.3f, step bound %.3f\n", integral,
                  pitch / kDeg, peak / kDeg, bound / kDeg, t.swing / kDeg, step_bound / kDeg);
      EXPECT_LE(peak, bound);
      EXPECT_LE(bound, t.swing);
      worst = std::max(worst, peak);
    }
    EXPECT_GT(worst, 1.5 * step_bound);  // the step bound alone would not hold it
  }
}

// A payload measured to +-a is declared uncertainty: the feed-forward holds the measured weight,
// the plant carries the true one. Measured exactly, a range tightens nothing.
TEST(Tightening, APayloadMeasuredToAnAccuracyIsDeclaredUncertainty) {
  Site site = paper();
  site.payload = {1.75, 5.25, 0.0, true};
  const ConstraintTightening exact = tightening_for(site);
  EXPECT_EQ(exact.swing, 0.0);
  EXPECT_EQ(exact.load_radius, 0.0);
  site.payload.accuracy = 0.05;
  const ConstraintTightening t = tightening_for(site);
  EXPECT_GT(t.swing, 0.0);
  EXPECT_GT(t.pitch, 0.0);
  EXPECT_GT(t.load_radius, 0.0);
  EXPECT_EQ(t.torque_u3, 0.0);  // no torque limit declared
  // Integral action leaves no offset at rest: a smaller margin for the same error.
  site.controller.weights.integral = kDefaultIntegralWeights;
  const ConstraintTightening integral = tightening_for(site);
  EXPECT_LT(integral.pitch, t.pitch);
  EXPECT_LT(integral.load_radius, t.load_radius);
}

// With integral action the integrator sums the measured angles: a constant bias n on them (noise
// at its bound, of the worst time course for an integrator) brings the boom to rest n off v. The
// bound covers the nonlinear crane's offset. (Here the gain's path alone, an L1 norm over any time
// course, is already larger: 0.94 deg without the xi rows' share, 1.14 with it; the xi rows make
// the bound hold whatever the gain.)
TEST(Tightening, WithIntegralActionAngleNoiseEntersThroughTheIntegrator) {
  Site site = paper();
  site.controller.weights.integral = kDefaultIntegralWeights;
  site.uncertainty.noise_angle = 0.2 * kDeg;
  const Controller controller = design_controller(site, site.crane.payload_mass, schedules_gain(site));
  ASSERT_TRUE(controller.integral.enabled);
  const double pitch = 60.0 * kDeg;
  const DisturbanceOffsets bound = disturbance_offsets(site, controller, site.crane.payload_mass, pitch);
  const Vector2 v(pitch, 0.0);
  Vector8 x = equilibrium_state(v), bias = Vector8::Zero();
  bias(2) = bias(3) = site.uncertainty.noise_angle;
  Vector2 u = Vector2::Zero(), xi = Vector2::Zero();
  double pitch_peak = 0.0, yaw_peak = 0.0;
  constexpr double h = 1e-3;
  for (int k = 0; k < 60000; ++k) {
    if (k % 10 == 0) {  // the 10 ms control period, on the biased measurement
      u = controller.torque(x + bias, v, xi);
      xi = controller.integrate(xi, x + bias, v);
    }
    pitch_peak = std::max(pitch_peak, std::abs(x(2) - pitch));
    yaw_peak = std::max(yaw_peak, std::abs(x(3)));
    ASSERT_TRUE(rk4_step(controller.model, x, u, h));
  }
  std::printf("pitch offset %.4f deg (bound %.4f), yaw %.4f deg (bound %.4f)\n", pitch_peak / kDeg, bound.angles(2) / kDeg,
              yaw_peak / kDeg, bound.angles(3) / kDeg);
  EXPECT_GE(pitch_peak, 0.99 * site.uncertainty.noise_angle);  // it rests n off v
  EXPECT_LE(pitch_peak, bound.angles(2));
  EXPECT_LE(yaw_peak, bound.angles(3));
}

// The offsets the compiler tightens by are those of the nonlinear crane: the heaviest measured
// payload 5.25 kg whose true weight is 5 % more, released at x_v (the load taken up at once), the
// loop closed at its control period. The bound (the linear loop's step response with 10 % for
// the nonlinearity, compiler/src/tightening.cpp) holds and is nearly attained.
TEST(Tightening, APayloadErrorMovesTheNonlinearCraneAsItsOffsetsSay) {
  Site site = paper();
  site.payload = {1.75, 5.25, 0.05, true};
  const Controller controller = design_controller(site, 5.25, schedules_gain(site));
  const double truth = 5.25 / 0.95;
  CraneModel plant = controller.model;
  plant.parameters.payload_mass = truth;
  for (const double pitch : {15.0 * kDeg, 30.0 * kDeg, 60.0 * kDeg, 75.0 * kDeg, 105.0 * kDeg, 110.0 * kDeg}) {
    const DisturbanceOffsets bound = disturbance_offsets(site, controller, truth, pitch);
    const Vector2 v(pitch, 0.0);
    Vector8 x = equilibrium_state(v);
    Vector2 u = Vector2::Zero();
    double pitch_peak = 0.0, swing_peak = 0.0, torque_peak = 0.0;
    constexpr double h = 1e-3;
    for (int k = 0; k < 60000; ++k) {
      if (k % 10 == 0) u = controller.torque(x, v);  // the 10 ms control period
      pitch_peak = std::max(pitch_peak, std::abs(x(2) - pitch));
      swing_peak = std::max({swing_peak, std::abs(x(0)), std::abs(x(1))});
      torque_peak = std::max(torque_peak, std::abs(u(0) - equilibrium_input(controller.model, pitch)(0)));
      ASSERT_TRUE(rk4_step(plant, x, u, h));
    }
    std::printf("pitch %.0f deg: pitch offset %.3f deg (bound %.3f), swing %.3f deg (bound %.3f), u3 %.2f N m (bound %.2f)\n", pitch / kDeg,
                pitch_peak / kDeg, bound.angles(2) / kDeg, swing_peak / kDeg, bound.angles.head<2>().maxCoeff() / kDeg, torque_peak,
                bound.torque(0));
    EXPECT_LE(pitch_peak, bound.angles(2));
    EXPECT_GE(pitch_peak, 0.75 * bound.angles(2));
    EXPECT_LE(swing_peak, bound.angles.head<2>().maxCoeff());
    EXPECT_GE(swing_peak, 0.75 * bound.angles.head<2>().maxCoeff());
    EXPECT_LE(torque_peak, bound.torque(0));
  }
}

// Torque limits lose what the loop can add to the commanded torque: the noise through the gain
// (angles and rates), the wind and the payload error. The artifact's torque constraints hold the
// tightened limit; a run is judged against the declared one.
TEST(Tightening, TorqueLimitsLoseWhatTheUncertaintyAddsToTheCommandedTorque) {
  Site site = paper();
  site.limits.torque_u3 = 100.0;
  site.limits.torque_u4 = 20.0;
  site.uncertainty.noise_rate = 1.0 * kDeg;
  const ConstraintTightening t = tightening_for(site);
  EXPECT_GT(t.torque_u3, 0.0);
  EXPECT_GT(t.torque_u4, 0.0);
  const Controller controller = design_controller(site);
  const Matrix28 K = controller.gain_at(site.controller.design_pitch);
  EXPECT_GT(t.torque_u3, K.row(0).tail<4>().cwiseAbs().sum() * 1.0 * kDeg);  // -K n itself, and the loop's answer
  const Site s = tightened(site, t);
  EXPECT_DOUBLE_EQ(*s.limits.torque_u3, 100.0 - t.torque_u3);
  CompileReport report;
  const Artifact a = compile_site(site, report).artifact;
  EXPECT_DOUBLE_EQ(a.limits.torque_max(0), 100.0);
  ASSERT_FALSE(a.torque_constraints.empty());
  for (const TorqueConstraint& c : a.torque_constraints)
    EXPECT_DOUBLE_EQ(c.limit, (c.input == 0 ? 100.0 - a.tightening.torque_u3 : 20.0 - a.tightening.torque_u4));
  site.limits.torque_u4 = 0.5 * t.torque_u4;
  try {
    tightening_for(site);
    ADD_FAILURE() << "a torque margin beyond the limit was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("uncertainty: the torque margin"), std::string::npos) << e.what();
  }
}

TEST(Tightening, AMarginLargerThanALimitIsRefusedWithOneLine) {
  Site site = paper();
  site.uncertainty.wind_mean = 5.0;
  try {
    tightening_for(site);
    FAIL() << "5 N leaves no swing range";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mason_wall.yaml: uncertainty: the declared uncertainty swings the load"), std::string::npos) << e.what();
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
  // The boom, hook block and ballast arm move with the boom's offset: their clearance grows.
  EXPECT_GT(a.tightening.body_clearance, 0.0);
  EXPECT_DOUBLE_EQ(a.bodies.boom_clearance, site.bodies.boom_clearance + a.tightening.body_clearance);
  EXPECT_DOUBLE_EQ(a.bodies.ballast_clearance, site.bodies.ballast_clearance + a.tightening.body_clearance);
  // The obstacles are inflated by the tightened load radius, and the artifact still loads.
  EXPECT_NEAR(a.obstacles.front().inflated.max(2) - a.obstacles.front().box.max(2), site.load_radius + a.tightening.load_radius, 1e-12);
  const CompiledSite untightened = compile_site(paper(), report);
  EXPECT_GT(a.obstacles.front().inflated.max(2), untightened.artifact.obstacles.front().inflated.max(2));
}

}  // namespace
}  // namespace boomgov
