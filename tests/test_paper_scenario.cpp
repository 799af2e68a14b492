// Acceptance on the paper's scenario: governed, the crane reaches both references with no
// violation on the exact plant (also on the paper's small-swing plant and with gain
// scheduling); ungoverned, it breaks the swing limit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "boomgov/runtime/explicit_reference_governor.hpp"

#include "boomgov/runtime/units.hpp"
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
                                     2.0 * 3.14159265358979 / 180, a.load_cases.at(0).gain_schedule, error))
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
    ADD_FAILURE() << to_string(v.kind) << " " << v.name << " violated from " << v.start << " to " << v.end << " s, worst " << v.worst;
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
    for (const auto& [lo, hi] : a.load_cases.at(0).certified_pitch) certified |= s.applied(0) >= lo && s.applied(0) <= hi;
    ASSERT_TRUE(certified) << "applied pitch " << s.applied(0) << " rad not certified at t = " << s.time;
  }
}

TEST(PaperScenario, GovernedOnTheExactPlantIsSafeAndReachesBothReferences) {
  const SimulationResult r = run(PlantModel::exact, true, false);
  expect_safe_and_reached(r);
  // The state never leaves the level set at v: the governor's argument holds at every step.
  EXPECT_EQ(r.governor_negative_margin_steps, 0);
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
  ASSERT_EQ(a.load_cases.size(), 1u);  // no payload range declared: the nominal payload only
  const LoadCase& c = a.load_cases[0];
  EXPECT_FALSE(c.gain_schedule.empty());
  ASSERT_EQ(c.certified_pitch.size(), 2u);
  const double deg = 3.14159265358979 / 180;
  EXPECT_LT(c.certified_pitch[0][1], 90 * deg);
  EXPECT_GT(c.certified_pitch[1][0], 90 * deg);
  EXPECT_LE(c.certified_pitch[1][0], 105 * deg);
}

// Issue 15: the field repels once per obstacle (docs/erg.md), so the governed motion follows the
// geometry, not its decomposition. The site compiled at a quarter of the embedding tolerance
// (twice the pieces, each standing at most 0.13 deg outside the images instead of 0.52) reaches
// both references too, and the path of v (the trace the field decides: vdot = Delta rho, the
// margin sets only the speed along it) stays within kBound of the default one. Measured: 0.134
// deg (Hausdorff, points 0.05 deg apart; 0.066 when first written); with one repulsion per piece
// it was 0.465 deg and v stalled 0.3 deg short of reference 2. kBound is measured, not derived: the two distance
// functions differ by at most the coarse excess (0.52 deg), but streamlines need not stay that
// close. The times differ (the margin's edge lines move with the pieces: docs/erg.md).
TEST(PaperScenario, ThePathOfVDoesNotDependOnTheDecomposition) {
  const Artifact& coarse = paper_artifact();
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.compiler.tolerance *= 0.25;
  CompileReport report;
  const CompiledSite fine_site = compile_site(site, report);
  const Artifact& fine = fine_site.artifact;
  EXPECT_GE(fine.polygons.size(), 2 * coarse.polygons.size() - 10);
  const CompiledSite& paper = testing::paper_site();
  auto governed = [&](const Artifact& a) {
    ExplicitReferenceGovernor erg(a);
    return simulate(CraneModel{a.crane, PlantModel::exact}, a.controller(), *paper.find_scenario("paper"), a.limits, paper.simulation, &erg);
  };
  const SimulationResult a = governed(coarse), b = governed(fine);
  expect_safe_and_reached(a);
  EXPECT_FALSE(b.plant_failed) << b.failure;
  for (const ViolationEvent& v : b.violations) ADD_FAILURE() << to_string(v.kind) << " " << v.name << " at " << v.start << " s";
  for (const ReferenceOutcome& o : b.references) EXPECT_TRUE(o.reached) << o.target.transpose();
  // The traces as points 0.05 deg apart (adds at most 0.025 deg), then their Hausdorff distance.
  constexpr double kBound = 0.15 * kDeg;
  auto trace = [&](const SimulationResult& r) {
    std::vector<Vector2> points{r.samples.front().applied};
    for (const TrajectorySample& s : r.samples)
      if ((s.applied - points.back()).norm() >= 0.05 * kDeg) points.push_back(s.applied);
    return points;
  };
  const std::vector<Vector2> pa = trace(a), pb = trace(b);
  auto directed = [](const std::vector<Vector2>& p, const std::vector<Vector2>& q) {
    double worst = 0.0;
    for (const Vector2& x : p) {
      double nearest = 1e300;
      for (const Vector2& y : q) nearest = std::min(nearest, (x - y).norm());
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  const double hausdorff = std::max(directed(pa, pb), directed(pb, pa));
  EXPECT_LE(hausdorff, kBound);
  std::printf("%zu and %zu pieces: paths of v %.3f deg apart (Hausdorff); reference 1 after %.2f / %.2f s, reference 2 %.2f / %.2f s\n",
              coarse.polygons.size(), fine.polygons.size(), hausdorff / kDeg, a.references[0].time_to_within,
              b.references[0].time_to_within, a.references[1].time_to_within, b.references[1].time_to_within);
}

TEST(PaperScenario, UngovernedBreaksTheSwingLimit) {
  const SimulationResult r = run(PlantModel::exact, false, false);
  bool swing_broken = false;
  for (const ViolationEvent& v : r.violations) swing_broken |= v.kind == ViolationKind::swing_radial || v.kind == ViolationKind::swing_tangential;
  EXPECT_TRUE(swing_broken);
  EXPECT_GT(std::max(r.peak_theta1, r.peak_theta2), 2.0 * paper_artifact().limits.swing_limit);
}

// A refused start says which test refused it (issue 14's red team: a pitch the payload's loop is
// not certified for was reported as "violates a constraint").
TEST(PaperScenario, ARefusedStartSaysWhy) {
  const Artifact& a = paper_artifact();
  ExplicitReferenceGovernor erg(a);
  const Vector8 start = testing::paper_site().find_scenario("paper")->initial_state;
  const Vector2 v0(start(2), start(3));
  EXPECT_EQ(erg.reset(start, v0).status, GovernorStatus::ok);
  EXPECT_EQ(erg.start_problem(start, v0), "");

  Vector8 swinging = start;
  swinging(0) = 1.2 * a.limits.swing_limit;
  EXPECT_EQ(erg.reset(swinging, v0).status, GovernorStatus::infeasible_start);
  EXPECT_NE(erg.start_problem(swinging, v0).find("the state violates swing"), std::string::npos) << erg.start_problem(swinging, v0);

  // In the gap of the certified pitch range around 90 deg, at rest.
  const std::vector<std::array<double, 2>>& certified = erg.certified_pitch();
  ASSERT_GE(certified.size(), 2u);
  const double gap = 0.5 * (certified[0][1] + certified[1][0]);
  Vector8 in_gap = start;
  in_gap(2) = gap;
  const Vector2 v_gap(gap, start(3));
  EXPECT_EQ(erg.reset(in_gap, v_gap).status, GovernorStatus::infeasible_start);
  const std::string why = erg.start_problem(in_gap, v_gap);
  EXPECT_NE(why.find("applied pitch " + number_text(gap / kDeg, "%.2f") + " deg is not certified for the payload 3.5 kg"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find(number_text(certified[0][1] / kDeg, "%.2f")), std::string::npos) << why;
  // Just outside an end, where two decimals would print the refused pitch as the end itself
  // (red team, session 10: "90.96 deg is not certified ... 90.96 .. 126.87"): four decimals.
  const double below_end = certified[1][0] - 1e-5;
  Vector8 at_end = start;
  at_end(2) = below_end;
  const std::string edge = erg.start_problem(at_end, Vector2(below_end, start(3)));
  EXPECT_NE(edge.find("applied pitch " + number_text(below_end / kDeg, "%.4f") + " deg"), std::string::npos) << edge;
  EXPECT_NE(edge.find(number_text(certified[1][0] / kDeg, "%.4f") + " .. "), std::string::npos) << edge;

  const Vector8 not_finite = Vector8::Constant(std::nan(""));
  EXPECT_EQ(erg.start_problem(not_finite, v0), "the state or the applied reference is not finite");
}

}  // namespace
}  // namespace boomgov
