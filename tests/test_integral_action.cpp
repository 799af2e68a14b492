// Integral action (LQI) in the inner loop (docs/erg.md, "Integral action"): the augmented
// design and its certificate, the artifact, the augmented margin, and what it is for: no steady
// pitch or yaw offset under a payload error or a constant wind.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/lqr.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/units.hpp"
#include "boomgov/simulation/simulator.hpp"
#include "integral_site.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

TEST(IntegralAction, TheAugmentedLqrDecouplesAndStabilises) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  LqrWeights weights;
  weights.integral = kDefaultIntegralWeights;
  for (const double deg : {20.0, 60.0, 88.0, 92.0, 120.0}) {
    const LqrDesign d = design_lqr(model, deg * kDeg, weights);
    ASSERT_TRUE(d.ok) << deg << ": " << d.message;
    EXPECT_LT(d.relative_residual, 1e-9);
    // u3 acts on xi3 only, u4 on xi4 only: xi3 joins the (theta1, theta3) block, xi4 the other.
    EXPECT_LE(std::abs(d.K_i(0, 1)), 1e-12 * d.K_i.norm()) << deg;
    EXPECT_LE(std::abs(d.K_i(1, 0)), 1e-12 * d.K_i.norm()) << deg;
    EXPECT_GT(d.K_i(0, 0), 0.0) << deg;  // pushes theta3 back when it has stayed above v3
    EXPECT_GT(d.K_i(1, 1), 0.0) << deg;
    Controller c{model, d.K, {}, {true, d.K_i, 1.0, 1e-3}};
    const Matrix10 loop = augmented_closed_loop(c, deg * kDeg);
    EXPECT_LT(Eigen::EigenSolver<Matrix10>(loop, false).eigenvalues().real().maxCoeff(), 0.0) << deg;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        if ((i + j) % 2 == 1) {
          EXPECT_LE(std::abs(loop(i, j)), 1e-12 * loop.norm()) << deg << " (" << i << ", " << j << ")";
        }
  }
  // Without integral weights the design is the plain LQR, bit for bit.
  const LqrDesign plain = design_lqr(model, std::numbers::pi / 3, LqrWeights{});
  const LqrDesign again = design_lqr(model, std::numbers::pi / 3, LqrWeights{});
  EXPECT_EQ(plain.K, again.K);
  EXPECT_EQ(plain.K_i, Matrix2::Zero());
}

TEST(IntegralAction, TheSampledCertificateIsTheLoopTheControllerRuns) {
  // The sampled augmented loop, stepped by RK4 under the controller as it runs (torque from
  // xi(k), then Controller::integrate), decays at the rate sampled_decay_rate gives.
  const Controller c = design_controller(testing::integral_paper_site());
  ASSERT_TRUE(c.integral.enabled);
  const double T = c.integral.period;
  for (const double deg : {40.0, 75.0, 110.0}) {
    const double v3 = deg * kDeg;
    const Linearization lin = linearize_at_equilibrium(c.model, Vector2(v3, 0.0));
    // Linear plant, sampled loop: power iteration over 40 s from a generic start.
    Vector8 x = Vector8::Zero();
    x << 0.01, -0.02, 0.03, 0.01, 0.0, 0.02, -0.01, 0.0;
    Vector2 xi(0.01, -0.01);
    Controller unclamped = c;
    unclamped.integral.limit = 1e9;
    const Vector2 v(v3, 0.0);
    double log_norm0 = 0.0;
    const int steps = static_cast<int>(std::lround(40.0 / T));
    for (int k = 0; k <= steps; ++k) {
      if (k == steps / 2) log_norm0 = std::log(std::hypot(x.norm(), xi.norm()));
      const Vector2 u = -unclamped.gain_at(v3) * x - unclamped.integral_gain_at(v3) * xi;
      xi = unclamped.integrate(xi, x + equilibrium_state(v), v);
      // Exact zero-order hold over T by RK4 on the linear system, 10 substeps.
      for (int s = 0; s < 10; ++s) {
        const double h = T / 10;
        auto f = [&](const Vector8& y) { return Vector8(lin.A * y + lin.B * u); };
        const Vector8 k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
        x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    }
    const double measured = -(std::log(std::hypot(x.norm(), xi.norm())) - log_norm0) / 20.0;
    const double predicted = sampled_decay_rate(c, v3, T);
    std::printf("%.0f deg: sampled augmented rate %.4f 1/s, simulated %.4f 1/s, continuous %.4f 1/s\n", deg, predicted, measured,
                continuous_decay_rate(c, v3));
    EXPECT_NEAR(measured, predicted, 0.05 * std::abs(predicted) + 2e-3) << deg;
    EXPECT_NEAR(predicted, continuous_decay_rate(c, v3), 0.02 * std::abs(predicted)) << deg;
  }
}

TEST(IntegralAction, TheArtifactCarriesTheAugmentedLoopAndRoundTrips) {
  const CompiledSite& site = testing::integral_site();
  const Artifact& a = site.artifact;
  ASSERT_TRUE(a.integral.enabled);
  ASSERT_FALSE(a.load_cases.at(0).gain_schedule.empty());  // the paper's range reaches past 90 deg
  EXPECT_EQ(a.load_cases.at(0).gain_schedule.integral_gains.size(), a.load_cases.at(0).gain_schedule.theta3.size());
  // The certified pitch keeps its gap around 90 deg on both sides.
  ASSERT_EQ(a.load_cases.at(0).certified_pitch.size(), 2u);
  EXPECT_LT(a.load_cases.at(0).certified_pitch[0][1], std::numbers::pi / 2);
  EXPECT_GT(a.load_cases.at(0).certified_pitch[1][0], std::numbers::pi / 2);
  std::printf("certified pitch with integral action: [%.2f, %.2f] and [%.2f, %.2f] deg\n", a.load_cases.at(0).certified_pitch[0][0] / kDeg,
              a.load_cases.at(0).certified_pitch[0][1] / kDeg, a.load_cases.at(0).certified_pitch[1][0] / kDeg, a.load_cases.at(0).certified_pitch[1][1] / kDeg);
  for (const auto* list : {&a.constraints, &a.edges})
    for (const LinearConstraint& c : *list) {
      Vector10 beta = Vector10::Zero();
      beta.head<8>() = c.beta;
      ASSERT_NEAR(beta.dot(c.P_augmented.ldlt().solve(beta)), 1.0, 1e-9) << c.name;
      ASSERT_GT(Eigen::SelfAdjointEigenSolver<Matrix10>(c.P_augmented).eigenvalues().minCoeff(), 0.0) << c.name;
      for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j)
          if ((i + j) % 2 == 1) {
            ASSERT_EQ(c.P_augmented(i, j), 0.0) << c.name;  // blocks of 5
          }
    }
  const std::string text = serialize_artifact(a, nlohmann::json::object());
  Artifact back;
  std::string error;
  ASSERT_TRUE(parse_artifact(text, "integral.json", back, error)) << error;
  EXPECT_TRUE(back.integral.enabled);
  EXPECT_EQ(back.integral.gain, a.integral.gain);
  EXPECT_EQ(back.integral.limit, a.integral.limit);
  EXPECT_EQ(back.load_cases.at(0).gain_schedule.integral_gains, a.load_cases.at(0).gain_schedule.integral_gains);
  for (std::size_t i = 0; i < a.edges.size(); ++i) ASSERT_EQ(back.edges[i].P_augmented, a.edges[i].P_augmented);
  nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["constraints"][0]["P"].size(), 10u);
}

TEST(IntegralAction, TheMarginIsTheAugmentedOneWithBlocksOf5) {
  Site site = testing::integral_paper_site();
  site.compiler.pitch_table = false;  // the constraints' own P_augmented (the tables' margin: PitchTable)
  CompileReport report;
  const CompiledSite compiled = compile_site(site, report);
  const Artifact& a = compiled.artifact;
  const ConstraintSet set(a);
  EXPECT_TRUE(set.integral());
  EXPECT_GT(set.shape_count(), 0);
  for (const ConstraintSet::HalfPlane& h : set.edges()) ASSERT_GE(h.shape[0], 0);  // every P in blocks of 5
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), yaw(-3.0, 3.0), small(-0.05, 0.05);
  for (int n = 0; n < 200; ++n) {
    const Vector2 v(pitch(rng), yaw(rng)), xi(small(rng), small(rng));
    Vector8 x = equilibrium_state(Vector2(v(0) + small(rng), v(1) + small(rng)));
    for (int i : {0, 1, 4, 5, 6, 7}) x(i) = small(rng);
    Vector10 e;
    e << x - equilibrium_state(v), xi;
    // Brute force: min over stand-alone constraints and polygons (max over their edges).
    double expected = std::numeric_limits<double>::infinity();
    auto delta = [&](const LinearConstraint& c) {
      const double t = std::max(c.d - c.beta.dot(equilibrium_state(v)), 0.0);
      return t * t - e.dot(c.P_augmented * e);
    };
    for (const LinearConstraint& c : a.constraints) expected = std::min(expected, delta(c));
    for (const PolygonConstraint& p : a.polygons) {
      double best = -std::numeric_limits<double>::infinity();
      for (const int k : p.edges) best = std::max(best, delta(a.edges[static_cast<std::size_t>(k)]));
      expected = std::min(expected, best);
    }
    int limiting = -1;
    ConstraintSet::Evaluated evaluated;
    const double got = set.margin(x, xi, v, limiting, evaluated);
    ASSERT_NEAR(got, expected, 1e-9 * (1.0 + std::abs(expected))) << n;
  }
}

TEST(IntegralAction, OffIgnoresTheIntegratorStateBitForBit) {
  // Without integral action (the paper's site) xi changes nothing: torque, integrator, margin and
  // the governor's step are those of the loop without it.
  const Artifact& a = testing::paper_artifact();
  ASSERT_FALSE(a.integral.enabled);
  const Controller c = a.controller();
  const ConstraintSet set(a);
  ExplicitReferenceGovernor with_xi(a), without(a);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pitch(0.3, 2.5), yaw(-3.0, 3.0), small(-0.05, 0.05);
  for (int n = 0; n < 200; ++n) {
    const Vector2 v(pitch(rng), yaw(rng)), xi(small(rng), small(rng)), r(pitch(rng), yaw(rng));
    Vector8 x = equilibrium_state(Vector2(v(0) + small(rng), v(1) + small(rng)));
    for (int i : {0, 1, 4, 5, 6, 7}) x(i) = small(rng);
    ASSERT_EQ(c.torque(x, v, xi), c.torque(x, v));
    ASSERT_EQ(c.integrate(xi, x, v), xi);
    int l1 = -1, l2 = -1;
    ConstraintSet::Evaluated e1, e2;
    ASSERT_EQ(set.margin(x, xi, v, l1, e1), set.margin(x, v, l2, e2));
    ASSERT_EQ(l1, l2);
    if (with_xi.reset(x, v).status != GovernorStatus::ok) continue;
    without.reset(x, v);
    const GovernorOutput a1 = with_xi.step(x, xi, r), a2 = without.step(x, r);
    ASSERT_EQ(a1.applied, a2.applied);
    ASSERT_EQ(a1.safety_margin, a2.safety_margin);
  }
}

// Holds v with the boom at rest at v on a plant that differs from the design (payload) or under
// a constant wind, ungoverned; returns |theta - v| at the end [rad].
Vector2 steady_offset(const CompiledSite& site, double mass_scale, const WindSettings& wind, const Vector2& v) {
  const Artifact& a = site.artifact;
  CraneParameters p = a.crane;
  p.payload_mass *= mass_scale;
  const CraneModel plant{p, PlantModel::exact};
  Scenario hold{"hold", equilibrium_state(v), {{v, ReferenceTrigger::at_time, 0.0}}, 90.0};
  PlantConditions conditions;
  conditions.wind = wind;
  const SimulationResult r = simulate(plant, a.controller(), hold, a.limits, site.simulation, nullptr, conditions);
  EXPECT_FALSE(r.plant_failed) << r.failure;
  const Vector8& x = r.samples.back().x;
  return Vector2(std::abs(x(2) - v(0)), std::abs(x(3) - v(1)));
}

TEST(IntegralAction, NoSteadyOffsetUnderAPayloadError) {
  for (const double deg : {40.0, 70.0, 115.0}) {  // both sides of 90 deg
    const Vector2 v(deg * kDeg, 0.3);
    const Vector2 without = steady_offset(testing::paper_site(), 1.2, {}, v);
    const Vector2 with = steady_offset(testing::integral_site(), 1.2, {}, v);
    std::printf("payload x1.2 at %.0f deg: pitch offset %.3f deg without integral action, %.5f deg with\n", deg, without(0) / kDeg,
                with(0) / kDeg);
    EXPECT_GT(without(0), 1.0 * kDeg) << deg;
    EXPECT_LT(with(0), 0.01 * kDeg) << deg;
    EXPECT_LT(with(1), 0.01 * kDeg) << deg;
  }
}

// What integral action cannot do: a load far from the one the feed-forward holds, taken up at
// rest with v held, swings by the loop's answer alone before any governor could act (v is held;
// docs/robustness.md, "The payload unknown over 0.5-1.5 x"). The paper's crane and gains: twice
// the feed-forward's payload swings the load past the 5 deg limit at 60 deg, 1.5 x sags the
// boom 15 deg, half of it past the limit at 100 deg; 10 % off swings it under 1 deg.
TEST(IntegralAction, ALoadFarFromTheFeedForwardsSwingsPastTheLimitAtLiftOff) {
  const CompiledSite& site = testing::integral_site();
  const Artifact& a = site.artifact;
  auto lift_off = [&](double mass_scale, double pitch_deg) -> Vector2 {
    CraneParameters p = a.crane;
    p.payload_mass *= mass_scale;
    const CraneModel plant{p, PlantModel::exact};
    const Vector2 v(pitch_deg * kDeg, 0.0);
    const Scenario hold{"hold", equilibrium_state(v), {{v, ReferenceTrigger::at_time, 0.0}}, 20.0};
    const SimulationResult r = simulate(plant, a.controller(), hold, a.limits, site.simulation, nullptr, {});
    double swing = 0.0, pitch = 0.0;
    for (const auto& sample : r.samples) {
      swing = std::max({swing, std::abs(sample.x(0)), std::abs(sample.x(1))});
      pitch = std::max(pitch, std::abs(sample.x(2) - v(0)));
    }
    return Vector2(swing, pitch) / kDeg;
  };
  // Every cell simulated once: the table printed, then the claims read from it.
  std::map<std::pair<double, double>, Vector2> peak;
  for (const double scale : {0.5, 0.9, 1.1, 1.5, 2.0}) {
    std::printf("payload x%.1f of the feed-forward's, peak swing / pitch offset [deg] at applied pitch:", scale);
    for (const double pitch : {30.0, 60.0, 80.0, 100.0, 120.0}) {
      const Vector2& p = peak[{scale, pitch}] = lift_off(scale, pitch);
      std::printf("  %.0f: %.2f / %.1f", pitch, p(0), p(1));
    }
    std::printf("\n");
  }
  EXPECT_GT(peak.at({2.0, 60.0})(0), a.limits.swing_limit / kDeg);
  EXPECT_GT(peak.at({0.5, 100.0})(0), a.limits.swing_limit / kDeg);
  EXPECT_GT(peak.at({1.5, 60.0})(1), 15.0);
  for (const double pitch : {30.0, 60.0, 80.0, 100.0, 120.0}) {
    EXPECT_LT(peak.at({1.1, pitch})(0), 1.0) << pitch;
    EXPECT_LT(peak.at({0.9, pitch})(0), 1.0) << pitch;
  }
}

TEST(IntegralAction, NoSteadyOffsetUnderAConstantWind) {
  // 1 N towards the boom's side (tangential: yaw) and outwards (radial: pitch).
  for (const double deg : {50.0, 110.0}) {
    const Vector2 v(deg * kDeg, 0.3);
    for (const double direction : {v(1), v(1) + std::numbers::pi / 2}) {
      const WindSettings wind{1.0, 0.0, direction, 1};
      const Vector2 without = steady_offset(testing::paper_site(), 1.0, wind, v);
      const Vector2 with = steady_offset(testing::integral_site(), 1.0, wind, v);
      std::printf("wind 1 N at %.0f deg, azimuth %+.0f deg off the boom: offset (pitch, yaw) (%.3f, %.3f) deg without, (%.5f, %.5f) with\n",
                  deg, (direction - v(1)) / kDeg, without(0) / kDeg, without(1) / kDeg, with(0) / kDeg, with(1) / kDeg);
      EXPECT_GT(without.maxCoeff(), 0.1 * kDeg);
      EXPECT_LT(with.maxCoeff(), 0.01 * kDeg);
    }
  }
}

// The integral torque a payload error makes xi hold would, counted from 0, cost margin for good
// and stall v beside the wall (it did at 5 %); measured from the disturbance estimate's
// equilibrium (docs/erg.md, eq I7) both references are reached, and nothing breaks.
TEST(IntegralAction, ThePaperScenarioGovernedWithAPayloadErrorReachesBothReferencesSafely) {
  const CompiledSite& site = testing::integral_site();
  const Artifact& a = site.artifact;
  for (const double scale : {0.8, 0.95, 1.05, 1.2}) {
    CraneParameters p = a.crane;
    p.payload_mass *= scale;
    ExplicitReferenceGovernor erg(a);
    const SimulationResult r = simulate(CraneModel{p, PlantModel::exact}, a.controller(), *site.find_scenario("paper"), a.limits,
                                        site.simulation, &erg);
    ASSERT_FALSE(r.plant_failed) << r.failure;
    EXPECT_TRUE(r.violations.empty()) << scale;
    ASSERT_EQ(r.references.size(), 2u);
    EXPECT_TRUE(r.references[0].reached) << scale;
    EXPECT_TRUE(r.references[1].reached) << scale;
    std::printf("payload x%.2f, integral action: references after %.2f s and %.2f s, peak swing %.2f / %.2f deg\n", scale,
                r.references[0].time_to_within, r.references[1].time_to_within, r.peak_theta1 / kDeg, r.peak_theta2 / kDeg);
    const TrajectorySample& last = r.samples.back();
    std::printf("  end %.1f s: x (%.2f %.2f %.2f %.2f) deg, v (%.2f %.2f) deg, r (%.2f %.2f), xi (%.4f %.4f), stalled at %.1f, status %s\n",
                last.time, last.x(0) / kDeg, last.x(1) / kDeg, last.x(2) / kDeg, last.x(3) / kDeg, last.applied(0) / kDeg,
                last.applied(1) / kDeg, last.requested(0) / kDeg, last.requested(1) / kDeg, last.xi(0), last.xi(1), r.stalled_at,
                to_string(last.status));
  }
}

}  // namespace
}  // namespace boomgov
