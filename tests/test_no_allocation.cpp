// The real-time path does not allocate: the plant step, the controller, and the governor step.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "allocation_counter.hpp"
#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/integrator.hpp"
#include "integral_site.hpp"
#include "paper_artifact.hpp"
#include "payload_site.hpp"

namespace boomgov {
namespace {

TEST(NoAllocation, PlantStepAndController) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  const Controller controller{model, design_lqr(model, std::numbers::pi / 3, LqrWeights{}).K, {}, {}};
  Vector8 x = equilibrium_state(Vector2(1.8, 1.5));
  const Vector2 v(1.0, -0.8);
  testing::CountAllocations guard;
  for (int i = 0; i < 1000; ++i) {
    const Vector2 u = controller.torque(x, v);
    ASSERT_TRUE(rk4_step(model, x, u, 1e-3));
  }
  EXPECT_EQ(guard.count(), 0u);
}

TEST(NoAllocation, PlantStepWithWindAndNoise) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  const Controller controller{model, design_lqr(model, std::numbers::pi / 3, LqrWeights{}).K, {}, {}};
  const WindField wind(WindSettings{1.0, 0.5, 0.3, 7});
  MeasurementNoise noise(NoiseSettings{1e-3, 1e-2, 8});
  Vector8 x = equilibrium_state(Vector2(1.8, 1.5));
  const Vector2 v(1.0, -0.8);
  testing::CountAllocations guard;
  for (int i = 0; i < 1000; ++i) {
    Vector8 measured = x;
    noise.corrupt(measured);
    const Vector2 u = controller.torque(measured, v);
    ASSERT_TRUE(rk4_step(model, x, u, wind.force(i * 1e-3), 1e-3));
  }
  EXPECT_EQ(guard.count(), 0u);
}

// The heap allocations of `steps` governor steps of the paper scenario's first reference on the
// exact plant (the loop closed at 10 ms between them), and how many steps moved v.
struct GovernedSteps {
  std::size_t allocations = 0;
  int moved = 0;
};
GovernedSteps govern_paper_scenario(const Artifact& artifact, int steps) {
  GovernedSteps out;
  const Controller controller = artifact.controller();
  ExplicitReferenceGovernor erg(artifact);
  const Scenario& scenario = *testing::paper_site().find_scenario("paper");
  Vector8 x = scenario.initial_state;
  erg.reset(x, Vector2(x(2), x(3)));
  const CraneModel plant{artifact.crane, PlantModel::exact};
  for (int k = 0; k < steps; ++k) {
    GovernorOutput step;
    {
      testing::CountAllocations guard;
      step = erg.step(x, scenario.references[0].target);
      out.allocations += guard.count();
    }
    EXPECT_NE(step.status, GovernorStatus::invalid_input);
    out.moved += step.status == GovernorStatus::ok;
    for (int i = 0; i < 10; ++i)
      if (!rk4_step(plant, x, controller.torque(x, step.applied), 1e-3)) {
        ADD_FAILURE() << "the plant left its domain at step " << k;
        return out;
      }
  }
  return out;
}

TEST(NoAllocation, GovernorStep) {
  const Artifact& artifact = testing::paper_artifact();
  EXPECT_EQ(govern_paper_scenario(artifact, 500).allocations, 0u);
}

// The predictive margin (erg.margin predictive, docs/erg.md): a 2 s prediction per step, with
// its constraint samples and terminal Lyapunov margin, allocates nothing either; with torque
// limits its torque rows too.
TEST(NoAllocation, GovernorStepWithThePredictiveMargin) {
  for (const bool torque_limited : {false, true}) {
    Artifact artifact = testing::paper_artifact();
    artifact.erg.margin = SafetyMarginKind::predictive;
    artifact.erg.horizon = 2.0;
    if (torque_limited) {
      artifact.limits.torque_max(0) = 84.0;
      for (const double sign : {1.0, -1.0}) artifact.torque_constraints.push_back({0, sign, 84.0, artifact.constraints[0].P, Matrix10::Identity(), {0.0, 0.0}});
    }
    ASSERT_EQ(ExplicitReferenceGovernor(artifact).prediction_grid().steps, 2000);
    const GovernedSteps steps = govern_paper_scenario(artifact, 200);
    EXPECT_EQ(steps.allocations, 0u) << (torque_limited ? "with torque limits" : "");
    EXPECT_GT(steps.moved, 0);
  }
}

// With the Lyapunov sets over the pitch range (compiler.lyapunov: pitch_table, docs/erg.md): the
// margin looks up the node serving v and its scalings; 500 steps from 105 deg cross many nodes.
TEST(NoAllocation, GovernorStepWithThePitchTable) {
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.compiler.pitch_table = true;
  CompileReport report;
  const Artifact artifact = compile_site(site, report).artifact;
  ASSERT_GT(artifact.lyapunov_tables.at(0).nodes.size(), 20u);
#ifdef BOOMGOV_SANITIZED
  EXPECT_EQ(govern_paper_scenario(artifact, 150).allocations, 0u);  // CI's time budget: the compile is most of it
#else
  EXPECT_EQ(govern_paper_scenario(artifact, 500).allocations, 0u);
#endif
}

// With torque limits: the margin and the field evaluate them through the controller (its gain at
// v3 and its torque at x_v) and the prediction saturates the torque: nothing allocates either.
TEST(NoAllocation, GovernorStepWithTorqueLimits) {
  Artifact artifact = testing::paper_artifact();
  artifact.limits.torque_max(0) = 84.0;
  for (const double sign : {1.0, -1.0}) artifact.torque_constraints.push_back({0, sign, 84.0, artifact.constraints[0].P, Matrix10::Identity(), {0.0, 0.0}});
  EXPECT_EQ(govern_paper_scenario(artifact, 500).allocations, 0u);
}

// A lift's payload switches the governor to its load case's precomputed controller and
// certified range (docs/erg.md, "Payload"): set_payload allocates nothing, in either direction
// and across many cases, and the governor steps on with the new case allocation-free.
TEST(NoAllocation, PayloadCaseSwitch) {
  const Artifact& artifact = testing::payload_paper_site().artifact;
  ASSERT_GE(artifact.load_cases.size(), 3u);
  ExplicitReferenceGovernor erg(artifact);
  const Scenario& scenario = *testing::payload_paper_site().find_scenario("paper");
  const Vector8 x = scenario.initial_state;
  std::size_t allocations = 0, switched = 0;
  for (int lift = 0; lift < 40; ++lift) {
    // Down and up the range, every case visited.
    const double mass = testing::kPayloadLo + (testing::kPayloadHi - testing::kPayloadLo) * std::abs(std::sin(0.37 * lift));
    {
      testing::CountAllocations guard;
      const std::vector<std::array<double, 2>>* before = &erg.certified_pitch();
      ASSERT_EQ(erg.set_payload(mass, testing::kPayloadAccuracy), PayloadStatus::ok);
      switched += before != &erg.certified_pitch();
      const GovernorOutput reset = erg.reset(x, Vector2(x(2), x(3)));
      ASSERT_EQ(reset.status, GovernorStatus::ok);
      for (int k = 0; k < 5; ++k) erg.step(x, scenario.references[0].target);
      (void)erg.controller().torque(x, reset.applied);
      allocations += guard.count();
    }
    EXPECT_EQ(erg.payload(), mass);
    EXPECT_EQ(erg.controller().model.parameters.payload_mass, mass);
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GE(switched, 10u) << "the lifts did not switch between load cases";
}

// With integral action: the controller's integrator, the augmented margin (blocks of 5) and the
// prediction that carries xi allocate nothing either.
// Both margins: the predictive one advances xi over its horizon; with and without torque limits
// (their rows on the augmented state).
TEST(NoAllocation, GovernorStepWithIntegralAction) {
 for (const bool torque_limited : {false, true})
 for (const SafetyMarginKind kind : {SafetyMarginKind::lyapunov, SafetyMarginKind::predictive}) {
  const CompiledSite& site = testing::integral_site();
  Artifact artifact = site.artifact;
  artifact.erg.margin = kind;
  if (torque_limited) {
    artifact.limits.torque_max(0) = 95.0;
    for (const double sign : {1.0, -1.0})
      artifact.torque_constraints.push_back({0, sign, 95.0, Matrix8::Identity(), artifact.constraints[0].P_augmented, {0.0, 0.0}});
  }
  ASSERT_TRUE(artifact.integral.enabled);
  const Controller controller = artifact.controller();
  ExplicitReferenceGovernor erg(artifact);
  const Scenario& scenario = *site.find_scenario("paper");
  Vector8 x = scenario.initial_state;
  Vector2 xi = Vector2::Zero();
  erg.reset(x, Vector2(x(2), x(3)));
  CraneParameters heavier = artifact.crane;
  heavier.payload_mass *= 1.2;  // so that xi grows
  const CraneModel plant{heavier, PlantModel::exact};
  std::size_t allocations = 0;
  for (int k = 0; k < 500; ++k) {
    testing::CountAllocations guard;
    const GovernorOutput out = erg.step(x, xi, scenario.references[0].target);
    ASSERT_NE(out.status, GovernorStatus::invalid_input);
    for (int i = 0; i < 10; ++i) {
      const Vector2 u = controller.torque(x, out.applied, xi);
      xi = controller.integrate(xi, x, out.applied);
      ASSERT_TRUE(rk4_step(plant, x, u, 1e-3));
    }
    allocations += guard.count();
  }
  EXPECT_EQ(allocations, 0u) << (torque_limited ? "with torque limits" : "");
  EXPECT_GT(xi.norm(), 0.0);
 }
}

// Steps whose candidate the one-step check refuses (swinging starts beside the constraints):
// the halvings and the hold allocate nothing either, and every kind of step occurs.
TEST(NoAllocation, GovernorStepThatHalvesOrHolds) {
  // The DSM gain k raised 1000-fold: full steps overshoot what the one-step check accepts, so
  // halvings happen often and not by a knife-edge of rounding (one in 1600 steps at the paper's k,
  // none under clang's rounding).
  Artifact artifact = testing::paper_artifact();
  artifact.erg.k *= 1000.0;
  ExplicitReferenceGovernor erg(artifact);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pitch(artifact.limits.theta3_min, artifact.limits.theta3_max), yaw(-3.0, 3.0),
      swing(-0.8 * artifact.limits.swing_limit, 0.8 * artifact.limits.swing_limit), rate(-0.3, 0.3);
  std::array<int, kStepHeld + 1> kinds{};
  std::size_t allocations = 0;
  for (int n = 0; n < 4000; ++n) {
    const Vector2 v(pitch(rng), yaw(rng));
    Vector8 x = equilibrium_state(v);
    x(0) = swing(rng), x(1) = swing(rng), x(4) = rate(rng), x(5) = rate(rng);
    if (erg.reset(x, v).status != GovernorStatus::ok) continue;
    GovernorOutput out;
    {
      testing::CountAllocations guard;
      out = erg.step(x, Vector2(pitch(rng), yaw(rng)));
      allocations += guard.count();
    }
    if (out.halvings >= 0) ++kinds[static_cast<std::size_t>(out.halvings)];
  }
  EXPECT_EQ(allocations, 0u);
  std::printf("steps: %d full, %d / %d / %d / %d halved 1..4 times, %d held\n", kinds[0], kinds[1], kinds[2], kinds[3], kinds[4],
              kinds[kStepHeld]);
  EXPECT_GT(kinds[0], 0);
  EXPECT_GT(kinds[1], 0) << "no step was halved: the test does not reach the halving";
  EXPECT_GT(kinds[kStepHeld], 0);
}

}  // namespace
}  // namespace boomgov
