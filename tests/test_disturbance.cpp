// Wind on the payload, measurement noise and model mismatch in the simulated plant
// (runtime/include/boomgov/simulation/disturbance.hpp, docs/robustness.md).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/simulation/simulator.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

TEST(Wind, GustsStayWithinTheirBoundAndRepeatForASeed) {
  const WindSettings settings{1.5, 0.8, 0.7, 42};
  const WindField wind(settings), again(settings), other(WindSettings{1.5, 0.8, 0.7, 43});
  const Vector3 mean = 1.5 * Vector3(std::cos(0.7), std::sin(0.7), 0.0);
  double largest = 0.0, largest_difference = 0.0;
  for (double t = 0.0; t < 200.0; t += 0.01) {
    const Vector3 f = wind.force(t);
    EXPECT_EQ(f, again.force(t));
    EXPECT_EQ(f(2), 0.0);
    largest = std::max(largest, (f - mean).norm());
    largest_difference = std::max(largest_difference, (f - other.force(t)).norm());
  }
  EXPECT_LE(largest, 0.8 + 1e-12);
  EXPECT_GT(largest, 0.3);  // the gusts are not negligible against their bound
  EXPECT_GT(largest_difference, 0.1);
  EXPECT_FALSE(WindField(WindSettings{}).active());
  EXPECT_EQ(WindField(WindSettings{}).force(3.0), Vector3::Zero());
}

// A band of one frequency makes the gust periodic at it: every mode repeats after 1 / f.
TEST(Wind, AGustBandOfOneFrequencyRepeatsAtItsPeriod) {
  const WindField wind(WindSettings{0.2, 0.5, 0.0, 9, 0.5, 0.5});
  double largest = 0.0;
  for (double t = 0.0; t < 20.0; t += 0.01) {
    EXPECT_NEAR((wind.force(t) - wind.force(t + 2.0)).norm(), 0.0, 1e-9) << t;
    largest = std::max(largest, (wind.force(t) - 0.2 * Vector3::UnitX()).norm());
  }
  EXPECT_LE(largest, 0.5 + 1e-12);
  EXPECT_GT(largest, 0.2);
}

TEST(Wind, IsTheGeneralisedForceOfAForceOnThePayload) {
  // xdot with F minus xdot without = [0; M^-1 J(q)^T F], J at the true yaw.
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  Vector8 x;
  x << 0.03, -0.02, 1.1, 2.4, 0.1, -0.2, 0.05, 0.3;
  const Vector2 u(-40.0, 1.0);
  const Vector3 F(0.7, -1.3, 0.2);
  Vector8 with, without;
  ASSERT_TRUE(state_derivative(model, x, u, F, with));
  ASSERT_TRUE(state_derivative(model, x, u, without));
  const Vector4 q = x.head<4>();
  const Vector4 expected = mass_matrix(model, q).llt().solve(load_jacobian(model, q).transpose() * F);
  EXPECT_EQ((with - without).head<4>().norm(), 0.0);
  EXPECT_LT(((with - without).tail<4>() - expected).norm(), 1e-12);
}

TEST(Wind, SteadyWindDeflectsTheLoadByAtanFOverMg) {
  // Boom held at rest, wind blowing radially outwards: the load hangs at atan(F / (m g)).
  const CompiledSite& site = testing::paper_site();
  const Artifact& a = site.artifact;
  const Controller controller = a.controller();
  const CraneModel plant{a.crane, PlantModel::exact};
  const Vector2 v(1.0, 0.4);
  Scenario hold{"hold", equilibrium_state(v), {{v, ReferenceTrigger::at_time, 0.0}}, 60.0};
  PlantConditions conditions;
  conditions.wind = {1.0, 0.0, 0.4, 1};
  const SimulationResult r = simulate(plant, controller, hold, a.limits, site.simulation, nullptr, conditions);
  ASSERT_FALSE(r.plant_failed);
  const Vector8& x = r.samples.back().x;
  const double angle = std::asin(x(0)), expected = std::atan(1.0 / (a.crane.payload_mass * a.crane.gravity));
  EXPECT_NEAR(angle, expected, 0.02 * expected);
  EXPECT_NEAR(x(1), 0.0, 1e-3);
  // A step of wind on a lightly damped pendulum overshoots towards twice the static angle, the
  // factor tighten_for() takes (tools/campaign).
  EXPECT_GT(r.peak_theta1, 1.3 * std::sin(expected));
  EXPECT_LT(r.peak_theta1, 2.0 * std::sin(expected));
}

TEST(Noise, IsBoundedSeededAndOffByDefault) {
  MeasurementNoise noise(NoiseSettings{0.01, 0.05, 9}), again(NoiseSettings{0.01, 0.05, 9});
  double largest_angle = 0.0, largest_rate = 0.0;
  for (int k = 0; k < 10000; ++k) {
    Vector8 x = Vector8::Zero(), y = Vector8::Zero();
    noise.corrupt(x);
    again.corrupt(y);
    ASSERT_EQ(x, y);
    largest_angle = std::max(largest_angle, x.head<4>().cwiseAbs().maxCoeff());
    largest_rate = std::max(largest_rate, x.tail<4>().cwiseAbs().maxCoeff());
  }
  EXPECT_LE(largest_angle, 0.01);
  EXPECT_GT(largest_angle, 0.0099);
  EXPECT_LE(largest_rate, 0.05);
  EXPECT_GT(largest_rate, 0.0495);
  MeasurementNoise none(NoiseSettings{});
  Vector8 x = Vector8::Constant(0.3);
  none.corrupt(x);
  EXPECT_EQ(x, Vector8::Constant(0.3));
}

// The paper scenario, governed, first 20 s.
SimulationResult paper_run(const PlantConditions* conditions, const CraneParameters* plant_parameters = nullptr) {
  const CompiledSite& site = testing::paper_site();
  const Artifact& a = site.artifact;
  const Controller controller = a.controller();
  ExplicitReferenceGovernor erg(a);
  Scenario s = *site.find_scenario("paper");
  s.duration = 20.0;
  const CraneModel plant{plant_parameters ? *plant_parameters : a.crane, PlantModel::exact};
  return conditions ? simulate(plant, controller, s, a.limits, site.simulation, &erg, *conditions)
                    : simulate(plant, controller, s, a.limits, site.simulation, &erg);
}

TEST(PlantConditions, NoneLeavesASimulationBitForBitAsItWas) {
  const PlantConditions none;
  const SimulationResult a = paper_run(nullptr), b = paper_run(&none);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].x, b.samples[i].x) << i;
    ASSERT_EQ(a.samples[i].applied, b.samples[i].applied) << i;
  }
}

TEST(PlantConditions, WindAndNoiseChangeTheRunAndRepeatForTheirSeeds) {
  PlantConditions c;
  c.wind = {0.5, 0.5, 1.0, 3};
  c.noise = {0.1 * std::numbers::pi / 180, 0.5 * std::numbers::pi / 180, 4};
  const SimulationResult a = paper_run(nullptr), b = paper_run(&c), again = paper_run(&c);
  ASSERT_EQ(b.samples.size(), again.samples.size());
  for (std::size_t i = 0; i < b.samples.size(); ++i) ASSERT_EQ(b.samples[i].x, again.samples[i].x) << i;
  EXPECT_GT((a.samples.back().x - b.samples.back().x).norm(), 1e-4);
}

TEST(PlantConditions, MismatchedPayloadAndRopeAreTheTrueLoad) {
  // The violation check uses the plant's own rope: with a longer rope the load hangs lower.
  CraneParameters p = testing::paper_artifact().crane;
  p.rope_length *= 1.1;
  p.payload_mass *= 1.5;
  const SimulationResult nominal = paper_run(nullptr), mismatched = paper_run(nullptr, &p);
  EXPECT_NEAR(nominal.samples.front().load(2) - mismatched.samples.front().load(2), 0.1, 1e-9);
  EXPECT_FALSE(mismatched.plant_failed);
}

// SimulationSettings::stop_at_rest (the campaigns' early end, docs/robustness.md): a payload 10 %
// heavier than the controller's leaves the boom off r for good; the run that stops at rest ends
// well before its duration with what the full run ends with, and with gusts it never stops.
TEST(AtRest, ARunEndsOnceNothingChangesWithWhatTheFullRunEndsWith) {
  const CompiledSite& site = testing::paper_site();
  const Artifact& a = site.artifact;
  CraneModel plant{a.crane, PlantModel::exact};
  plant.parameters.payload_mass *= 1.1;
  const Scenario& paper = *site.find_scenario("paper");
  Scenario s;
  s.initial_state = paper.initial_state;
  const Vector2 start(paper.initial_state(2), paper.initial_state(3));
  s.references = {{start + Vector2(0.0, 10.0 * std::numbers::pi / 180), ReferenceTrigger::at_time, 0.0}};
  s.duration = 60.0;
  auto run = [&](double stop_at_rest, const PlantConditions& conditions) {
    SimulationSettings settings = site.simulation;
    settings.stop_at_rest = stop_at_rest;
    ExplicitReferenceGovernor erg(a);
    return simulate(plant, a.controller(), s, a.limits, settings, &erg, conditions);
  };
  const SimulationResult full = run(0.0, {}), stopped = run(a.erg.stall_time + 1.0, {});
  EXPECT_FALSE(full.stopped_at_rest);
  EXPECT_EQ(full.end_time, 60.0);
  ASSERT_TRUE(stopped.stopped_at_rest);
  EXPECT_LT(stopped.end_time, 40.0);
  ASSERT_EQ(stopped.references.size(), 1u);
  EXPECT_FALSE(full.references[0].reached);
  EXPECT_EQ(stopped.references[0].time_to_within, full.references[0].time_to_within);
  EXPECT_EQ(stopped.references[0].reached, full.references[0].reached);
  EXPECT_EQ(stopped.violations.size(), full.violations.size());
  EXPECT_EQ(stopped.peak_theta1, full.peak_theta1);
  EXPECT_EQ(stopped.peak_theta2, full.peak_theta2);
  EXPECT_EQ(stopped.theta3_min, full.theta3_min);
  EXPECT_EQ(stopped.theta3_max, full.theta3_max);
  ASSERT_EQ(stopped.min_clearance.size(), full.min_clearance.size());
  for (std::size_t b = 0; b < full.min_clearance.size(); ++b) EXPECT_EQ(stopped.min_clearance[b], full.min_clearance[b]);
  // Where it stopped is where the full run ends: the boom off r by the payload's sag.
  const TrajectorySample &at_stop = stopped.samples.back(), &at_end = full.samples.back();
  EXPECT_LT((at_stop.x - at_end.x).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(at_stop.applied, at_end.applied);
  EXPECT_GT(std::abs(at_end.x(2) - at_end.requested(0)), site.simulation.reach_tolerance);
  std::printf("stopped at rest at %.2f s of 60, the boom's pitch %.2f deg off r\n", stopped.end_time,
              std::abs(at_end.requested(0) - at_end.x(2)) * 180 / std::numbers::pi);

  PlantConditions gusts;
  gusts.wind = {0.0, 0.05, 0.0, 7};
  EXPECT_FALSE(run(a.erg.stall_time + 1.0, gusts).stopped_at_rest);
}

}  // namespace
}  // namespace boomgov
