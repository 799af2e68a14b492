// The tracking bound (runtime/.../tracking_bound.hpp, docs/erg.md "Tracking bound"): E(v) is
// the largest pitch error (on its 0.25 deg step, up to 30 deg) over which the loop's secant
// stiffness keeps half of its linear stiffness on both sides, and beyond 90 deg stays within 20 %
// of it; heavier loads on the same gain shrink it; a heavy load's fast descent beyond 90 deg,
// which broke the swing limit while the bound kept only half the stiffness, keeps it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/tracking_bound.hpp"
#include "boomgov/runtime/units.hpp"
#include "boomgov/simulation/simulator.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

// Whether the secant stiffness at error e (both signs) keeps half of the linear one at v, and
// beyond 90 deg lies within 20 % of it.
bool holds(const Controller& c, double v, double e) {
  const double gain = c.gain_at(v)(0, 2);
  const double held = equilibrium_input(c.model, v)(0);
  auto secant = [&](double d) { return (equilibrium_input(c.model, v + d)(0) - held) / d; };
  const double linear = gain + 0.5 * (secant(1e-6) + secant(-1e-6));
  for (const double d : {e, -e}) {
    const double k = gain + secant(d);
    if (k < 0.5 * linear) return false;
    if (v > 90 * kDeg + 1e-9 && std::abs(k - linear) > 0.2 * linear) return false;  // (at 90 deg itself: either rule)
  }
  return true;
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
  // The paper's own load on its gain: at least 23 deg below 90 deg, more than the paper run's
  // largest lag of 10.3 deg, and beyond it at least 9.25 deg (at 90-95 deg; 11 at its start, 105
  // deg): the paper run is byte for byte what it was with half the stiffness everywhere.
  TrackingBound paper(a.limits.theta3_min, a.limits.theta3_max);
  paper.compute(a.controller());
  for (double v = a.limits.theta3_min; v <= 126 * kDeg; v += kDeg)
    EXPECT_GE(paper.at(v), (v < 89.5 * kDeg ? 23.0 : 9.25) * kDeg - 1e-9) << v / kDeg;
}

// Session 12's red team, B3 and B4: the paper's site with 30 or 40 kg, the swing weights lowered
// to 100 (rates 10), erg.k 100, from rest at 122.8 deg down to 10.5 deg. With the bound that kept
// half the stiffness v ran 10-14 deg ahead, the boom overshot the held v by as much, outside where
// the node's linearisation holds (the margin negative in 305 and 420 governor steps), and the
// swing reached 5.05 and 5.04 deg against its 5 deg limit; within 20 % of the stiffness beyond 90
// deg the swing peaks at 3.25 and 3.40 deg, the state outside a level set in 0 and 85 steps.
// (Their tables compile in 3-4 s, a minute or more under the sanitizers: Release only.)
TEST(TrackingBound, AHeavyFastDescentKeepsTheSwingLimit) {
#ifdef BOOMGOV_SANITIZED
  GTEST_SKIP() << "3-4 s compiles, minutes under the sanitizers (docs/robustness.md, Sanitizers)";
#endif
  std::ifstream in(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  std::stringstream text;
  text << in.rdbuf();
  for (const int payload : {30, 40}) {
    std::string yaml = text.str();
    auto replace = [&](const std::string& from, const std::string& to) {
      const std::size_t at = yaml.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      yaml.replace(at, from.size(), to);
    };
    replace("  payload_mass: 3.5", "  payload_mass: " + std::to_string(payload));
    replace("    state: [1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3]", "    state: [100, 100, 1e3, 1e3, 10, 10, 1e3, 1e3]");
    replace("  k: 30\n", "  k: 100\n");
    yaml.erase(yaml.find("scenarios:"));
    yaml += "scenarios:\n  - name: down\n    initial_state: [0, 0, 2.142848579344017, 180 deg, 0, 0, 0, 0]\n"
            "    references:\n      - {target: [10.5 deg, 180 deg], at: 0}\n    duration: 40\n";
    CompileReport report;
    const CompiledSite compiled = compile_site(parse_site(yaml, "heavy_descent.yaml"), report);
    const Artifact& a = compiled.artifact;
    ExplicitReferenceGovernor erg(a);
    const SimulationResult r = simulate(CraneModel{a.crane, PlantModel::exact}, a.controller(), *compiled.find_scenario("down"),
                                        a.limits, compiled.simulation, &erg);
    ASSERT_FALSE(r.plant_failed) << r.failure;
    EXPECT_TRUE(r.violations.empty()) << payload << " kg: " << r.violations.size() << " violations, peak swing " << r.peak_theta1 / kDeg << " deg";
    EXPECT_LT(r.peak_theta1, 4.0 * kDeg) << payload << " kg: the swing within a degree of its limit";
    EXPECT_LT(r.governor_negative_margin_steps, payload == 30 ? 1 : 200) << payload << " kg";
    // Not frozen: v reaches the edge of this loop's gap (at 30 kg certified 10-68.5 and
    // 106.4-126.9 deg) in seconds, as with the old bound, and waits there for the weakly damped
    // swing to settle.
    EXPECT_LT(r.theta3_min, 108 * kDeg) << payload << " kg";
  }
}

}  // namespace
}  // namespace boomgov
