// Acceptance on the paper's scenario: governed, the crane reaches both references with no
// violation on the exact plant (also on the paper's small-swing plant and with gain
// scheduling); ungoverned, it breaks the swing limit.
#include <gtest/gtest.h>

#include <cmath>

#include "boomgov/runtime/explicit_reference_governor.hpp"

#include "paper_artifact.hpp"

namespace boomgov {
namespace {

using testing::paper_artifact;

bool inside_polygon(const Artifact& a, const PolygonConstraint& p, const Vector2& v) {
  for (const int e : p.edges) {
    const LinearConstraint& c = a.edges[static_cast<std::size_t>(e)];
    if (c.beta(2) * v(0) + c.beta(3) * v(1) <= c.d) return false;
  }
  return true;
}

SimulationResult run(PlantModel plant, bool governed, bool gain_schedule) {
  const CompiledSite& site = testing::paper_site();
  Artifact a = site.artifact;
  if (gain_schedule) {
    std::string error;
    EXPECT_TRUE(design_gain_schedule(a.design_model(), LqrWeights{}, a.limits.theta3_min, a.limits.theta3_max, 57,
                                     2.0 * 3.14159265358979 / 180, a.gain_schedule, error))
        << error;
  }
  const Controller controller = a.controller();
  ExplicitReferenceGovernor erg(a);  // the governor predicts with the loop's own gain
  return simulate(CraneModel{a.crane, plant}, controller, *site.find_scenario("paper"), a.limits, site.simulation,
                  governed ? &erg : nullptr);
}

void expect_safe_and_reached(const SimulationResult& r) {
  const Artifact& a = paper_artifact();
  EXPECT_FALSE(r.plant_failed) << r.failure;
  EXPECT_FALSE(r.infeasible_start);
  for (const ViolationEvent& v : r.violations)
    ADD_FAILURE() << v.kind << " " << v.name << " violated from " << v.start << " to " << v.end << " s, worst " << v.worst;
  EXPECT_LE(r.peak_theta1, a.limits.swing_limit);
  EXPECT_LE(r.peak_theta2, a.limits.swing_limit);
  EXPECT_GE(r.theta3_min, a.limits.theta3_min);
  EXPECT_LE(r.theta3_max, a.limits.theta3_max);
  for (double clearance : r.min_clearance) EXPECT_GT(clearance, 0.0);
  ASSERT_EQ(r.references.size(), 2u);
  for (const ReferenceOutcome& o : r.references) {
    EXPECT_TRUE(o.reached) << "reference (" << o.target.transpose() << ") not reached and settled";
    EXPECT_GE(o.time_to_within, 0.0);
  }
  ASSERT_EQ(testing::paper_site().simulation.record_every, a.timing.governor_every);  // every applied v is sampled
  for (const TrajectorySample& s : r.samples)
    for (const PolygonConstraint& p : a.polygons)
      ASSERT_FALSE(inside_polygon(a, p, s.applied)) << "v inside a polygon at t = " << s.time;
  // Every applied pitch lies where the inner loop is certified (docs/erg.md): never in the gap
  // around 90 deg, which v crosses from 105 deg towards reference 1.
  for (const TrajectorySample& s : r.samples) {
    bool certified = false;
    for (const auto& [lo, hi] : a.certified_pitch) certified |= s.applied(0) >= lo && s.applied(0) <= hi;
    ASSERT_TRUE(certified) << "applied pitch " << s.applied(0) << " rad not certified at t = " << s.time;
  }
}

TEST(PaperScenario, GovernedOnTheExactPlantIsSafeAndReachesBothReferences) {
  const SimulationResult r = run(PlantModel::exact, true, false);
  expect_safe_and_reached(r);
  std::printf("exact plant: reference 1 within 0.5 deg after %.2f s, settled %.2f s; reference 2 %.2f s / %.2f s; "
              "peak swing %.2f / %.2f deg\n",
              r.references[0].time_to_within, r.references[0].time_to_settled, r.references[1].time_to_within,
              r.references[1].time_to_settled, r.peak_theta1 * 180 / 3.14159265, r.peak_theta2 * 180 / 3.14159265);
}

TEST(PaperScenario, GovernedOnThePapersSmallSwingPlant) { expect_safe_and_reached(run(PlantModel::paper, true, false)); }

TEST(PaperScenario, GovernedWithGainScheduling) { expect_safe_and_reached(run(PlantModel::exact, true, true)); }

// The paper's range reaches past 90 deg, where its fixed K is unstable: the compiler schedules K
// by default and certifies everything but a gap around 90 deg, with the start at 105 deg inside.
TEST(PaperScenario, DefaultGainIsScheduledAndCertifiesTheStart) {
  const Artifact& a = paper_artifact();
  EXPECT_FALSE(a.gain_schedule.empty());
  ASSERT_EQ(a.certified_pitch.size(), 2u);
  const double deg = 3.14159265358979 / 180;
  EXPECT_LT(a.certified_pitch[0][1], 90 * deg);
  EXPECT_GT(a.certified_pitch[1][0], 90 * deg);
  EXPECT_LE(a.certified_pitch[1][0], 105 * deg);
}

TEST(PaperScenario, UngovernedBreaksTheSwingLimit) {
  const SimulationResult r = run(PlantModel::exact, false, false);
  bool swing_broken = false;
  for (const ViolationEvent& v : r.violations) swing_broken |= v.kind == "swing_radial" || v.kind == "swing_tangential";
  EXPECT_TRUE(swing_broken);
  EXPECT_GT(std::max(r.peak_theta1, r.peak_theta2), 2.0 * paper_artifact().limits.swing_limit);
}

}  // namespace
}  // namespace boomgov
