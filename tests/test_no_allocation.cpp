// The real-time path does not allocate: the plant step, the controller, and the governor step.
#include <gtest/gtest.h>

#include <numbers>

#include "allocation_counter.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/integrator.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

TEST(NoAllocation, PlantStepAndController) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  const Controller controller{model, design_lqr(model, std::numbers::pi / 3, LqrWeights{}).K, {}};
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
  const Controller controller{model, design_lqr(model, std::numbers::pi / 3, LqrWeights{}).K, {}};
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

TEST(NoAllocation, GovernorStep) {
  const Artifact& artifact = testing::paper_artifact();
  const Controller controller = artifact.controller();
  ExplicitReferenceGovernor erg(artifact);
  const Scenario& scenario = *testing::paper_site().find_scenario("paper");
  Vector8 x = scenario.initial_state;
  erg.reset(x, Vector2(x(2), x(3)));
  const CraneModel plant{artifact.crane, PlantModel::exact};
  std::size_t allocations = 0;
  for (int k = 0; k < 500; ++k) {
    GovernorOutput out;
    {
      testing::CountAllocations guard;
      out = erg.step(x, scenario.references[0].target);
      allocations += guard.count();
    }
    ASSERT_NE(out.status, GovernorStatus::invalid_input);
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(rk4_step(plant, x, controller.torque(x, out.applied), 1e-3));
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace boomgov
