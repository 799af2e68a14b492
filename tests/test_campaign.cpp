// The randomised safety campaign (tools/campaign, docs/robustness.md): a bounded one must show
// zero constraint violations on the exact plant; the campaign repeats for a seed whatever the
// thread count; the disturbance tightening absorbs the wind it was derived for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

#include "boomgov/campaign/campaign.hpp"
#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov::campaign {
namespace {


// Sanitized builds run the same campaigns smaller (docs/robustness.md, "Sanitizers").
#ifdef BOOMGOV_SANITIZED
constexpr int kScale = 8;
#else
constexpr int kScale = 1;
#endif

TEST(Campaign, BoundedRandomCampaignHasNoViolation) {
  CampaignSettings s;
  s.payload_accuracy = 0.0;  // the payload measured exactly: what is reached here is the governor's doing (tests/test_payload.cpp measures it to 5 %)
  s.seed = 2026;
  s.sites = 40 / kScale;
  s.maneuvers_per_site = 6;
  s.duration = 40.0;
  s.threads = 2;
  const CampaignResult r = run_campaign(s);
  const CampaignTotals t = totals(r);
  EXPECT_EQ(t.maneuvers, s.sites * s.maneuvers_per_site) << campaign_table(r);
  EXPECT_EQ(t.ran, t.maneuvers);
  EXPECT_EQ(t.with_violation, 0) << campaign_table(r);
  EXPECT_EQ(t.plant_failed, 0);
  // Random sites make local minima (stalls) on purpose; most goals are still reached.
  EXPECT_GE(t.reached, t.maneuvers * 6 / 10) << campaign_table(r);
  const nlohmann::json j = nlohmann::json::parse(campaign_json(r));
  EXPECT_EQ(j["maneuvers"], t.maneuvers);
  EXPECT_EQ(j["maneuvers_with_violation"], 0);
  EXPECT_EQ(j["stalls"].size(), static_cast<std::size_t>(t.stalled));
  // Starts and goals cover the site's whole pitch range, beyond 90 deg included (issue 11).
  int beyond = 0;
  for (const ManeuverRecord& m : r.maneuvers) {
    beyond += m.start_pitch > 90 * kDeg || m.goal_pitch > 90 * kDeg;
    if (m.stalled) {
      EXPECT_FALSE(m.stall_reason.empty());
    }
  }
  EXPECT_GE(beyond, t.maneuvers / 5) << campaign_table(r);
}

// A maneuver that neither stalls nor reaches its goal says how its run ended (the red team's L3
// of session 10: such rows had no reason): cut short at 8 s, most lifts are still on their way.
TEST(Campaign, AnUnreachedManeuverWithoutAStallSaysHowItEnded) {
  CampaignSettings s;
  s.seed = 1;
  s.sites = kScale == 1 ? 3 : 1;
  s.maneuvers_per_site = 4;
  s.duration = 8.0;
  s.threads = 2;
  const CampaignResult r = run_campaign(s);
  int on_its_way = 0, unreached = 0;
  for (const ManeuverRecord& m : r.maneuvers) {
    if (m.stalled || m.reached || !m.ran) continue;
    ++unreached;
    EXPECT_EQ(m.stall_reason.rfind("not reached: ", 0), 0u) << m.stall_reason;
    EXPECT_NE(m.stall_reason.find(" deg from r, the boom "), std::string::npos) << m.stall_reason;
    on_its_way += m.stall_reason.rfind("not reached: v still on its way", 0) == 0;
  }
  EXPECT_GT(unreached, 0) << campaign_table(r);
  EXPECT_GT(on_its_way, 0) << campaign_table(r);
  EXPECT_NE(campaign_table(r).find("unreached without a stall: "), std::string::npos) << campaign_table(r);
}

// The predictive margin (erg.margin: predictive, docs/erg.md) on random sites, whole pitch range:
// nothing breaks, and the settings reach every site. (A prediction over the horizon every step:
// about 4 s a maneuver here, so a few, and none under the sanitizers, whose suite runs the
// predictive paper scenario: tests/test_predictive_margin.cpp.)
TEST(Campaign, ThePredictiveMarginBreaksNothing) {
  CampaignSettings s;
  s.payload_accuracy = 0.0;  // measured exactly: without integral action a 5 % error leaves most goals unreached
  s.seed = 7;
  s.sites = kScale == 1 ? 4 : 0;
  s.maneuvers_per_site = 2;
  s.duration = 40.0;
  s.threads = 2;
  s.predictive = true;
  s.erg_k = 60.0;
  const Site site = campaign_site(s, random_site(1, 1, 8));
  EXPECT_EQ(site.erg.margin, SafetyMarginKind::predictive);
  EXPECT_EQ(site.erg.k, 60.0);
  if (s.sites == 0) GTEST_SKIP() << "the predictive campaign runs in the Release suite";
  const CampaignResult r = run_campaign(s);
  const CampaignTotals t = totals(r);
  EXPECT_EQ(t.ran, s.sites * s.maneuvers_per_site) << campaign_table(r);
  EXPECT_EQ(t.with_violation, 0) << campaign_table(r);
  EXPECT_EQ(t.plant_failed, 0);
  EXPECT_GE(t.reached, t.maneuvers / 2) << campaign_table(r);
  const nlohmann::json j = nlohmann::json::parse(campaign_json(r));
  EXPECT_EQ(j["settings"]["margin"], "predictive");
  EXPECT_EQ(j["settings"]["erg_k"], 60.0);
}

// Integral action (docs/erg.md): a payload off by up to 10 %. Without it the boom settles
// degrees off its goal and the crossings of the 90 deg gap go wrong; with it the goals are
// reached. docs/robustness.md's campaign (seed 3, the whole pitch range): nothing breaks.
TEST(Campaign, IntegralActionWithAPayloadErrorBreaksNothing) {
  CampaignSettings s;
  s.seed = 3;
  s.sites = 20 / kScale;
  s.maneuvers_per_site = 5;
  s.threads = 2;
  s.mass_scale_min = 0.9, s.mass_scale_max = 1.1;
  s.integral = true;
  s.pitch_table = kScale == 1;  // the sanitizers: the design pitch's nodes, as HeavyLoads says why
  const CampaignResult r = run_campaign(s);
  const CampaignTotals t = totals(r);
  EXPECT_EQ(t.with_violation, 0) << campaign_table(r);
  EXPECT_EQ(t.plant_failed, 0);
  EXPECT_GE(t.reached, t.maneuvers * 9 / 10) << campaign_table(r);
  int beyond = 0, below = 0;
  for (const ManeuverRecord& m : r.maneuvers) {
    beyond += m.start_pitch > 90 * kDeg || m.goal_pitch > 90 * kDeg;
    below += m.start_pitch < 90 * kDeg || m.goal_pitch < 90 * kDeg;
  }
  EXPECT_GT(beyond, 0);
  EXPECT_GT(below, 0);
}

// Starts and goals near 90 deg (60..120), where the loop is weakest: far better with integral
// action, not yet clean (one maneuver of 36 puts the load 10.6 mm into a box: a payload 6.5 %
// heavier than the model, beyond 90 deg; docs/robustness.md).
TEST(Campaign, IntegralActionNearTheGapReachesMoreAndBreaksLess) {
#ifdef BOOMGOV_SANITIZED
  GTEST_SKIP() << "a statistic over seeded maneuvers, run by the Release suite (docs/robustness.md, Sanitizers)";
#endif
  CampaignSettings s;
  s.seed = 5;
  s.sites = 9;
  s.maneuvers_per_site = 4;
  s.duration = 60.0;
  s.threads = 2;
  s.pitch_min = 60 * kDeg, s.pitch_max = 120 * kDeg;
  s.mass_scale_min = 0.9, s.mass_scale_max = 1.1;
  const CampaignTotals off = totals(run_campaign(s));
  s.integral = true;
  const CampaignResult r = run_campaign(s);
  const CampaignTotals on = totals(r);
  std::printf("mass 0.9..1.1, pitch 60..120 deg: reached %d / %d without integral action (%d with a violation), %d / %d with (%d)\n",
              off.reached, off.maneuvers, off.with_violation, on.reached, on.maneuvers, on.with_violation);
  EXPECT_EQ(on.plant_failed, 0);
  EXPECT_GE(on.reached, on.maneuvers * 3 / 4) << campaign_table(r);
  EXPECT_GT(on.reached, 2 * off.reached);
  EXPECT_LE(4 * on.with_violation, off.with_violation) << campaign_table(r);
}

// Heavy loads (2.2-2.8 x the nominal 3.5 kg, measured exactly, each lift's gain designed for
// its cell): before the tracking bound (docs/erg.md) this site's fourth maneuver (8.7 kg, from 22
// to 100 deg) let v lead the boom into the loop's second rest and broke the swing limit (52 deg),
// the plant leaving its domain; seed 21's 100 maneuvers had 2 such (docs/robustness.md).
TEST(Campaign, HeavyLoadsDoNotLetVLeadTheBoomIntoASag) {
  CampaignSettings s;
  s.seed = 21;
  s.first_site = 15;
  s.sites = 1;
  s.maneuvers_per_site = 4;
  s.threads = 2;
  s.mass_scale_min = 2.2, s.mass_scale_max = 2.8;
  s.payload_accuracy = 0.0;
  // Its site declares 1 .. 2.8 x the payload (47 load cases): the default's tables take 50 s to
  // compile, which the sanitizers would make ten minutes; there the design pitch's one node per
  // case (the sag happened with both schemes, docs/erg.md "Tracking bound"). The max-det solves
  // of the tables run about 20 times slower under the sanitizers (the paper site's 0.27 s, 5.3 s),
  // so the campaigns of several load cases below do the same there; the table with integral
  // action stays covered there by PredictiveMargin.WithIntegralAction.
  s.pitch_table = kScale == 1;
  const CampaignResult r = run_campaign(s);
  const CampaignTotals t = totals(r);
  ASSERT_EQ(t.maneuvers, 4);
  EXPECT_EQ(t.with_violation, 0) << campaign_table(r);
  EXPECT_EQ(t.plant_failed, 0);
  // Under the sanitizers (the design pitch's nodes) one lift stalls at the gap's edge since
  // session 13's tracking bound, v waiting there for the boom to settle: no limit broken, and not
  // the sag this test guards against.
  EXPECT_GE(t.reached, kScale == 1 ? 4 : 3) << campaign_table(r);
}

TEST(Campaign, PitchOptionNarrowsTheDraw) {
  CampaignSettings s;
  s.seed = 3;
  s.sites = 2;
  s.maneuvers_per_site = 4;
  s.duration = 5.0;
  s.pitch_min = 95 * kDeg, s.pitch_max = 120 * kDeg;
  const CampaignResult r = run_campaign(s);
  ASSERT_FALSE(r.maneuvers.empty());
  for (const ManeuverRecord& m : r.maneuvers)
    for (const double pitch : {m.start_pitch, m.goal_pitch}) {
      EXPECT_GE(pitch, s.pitch_min);
      EXPECT_LE(pitch, s.pitch_max);
    }
}

TEST(Campaign, RepeatsForASeedWhateverTheThreadCount) {
#ifdef BOOMGOV_SANITIZED
  GTEST_SKIP() << "the same rows whatever the threads and shards: the code's logic, run by the Release suite; CampaignShards.OneShardThreeShardsMergedAndTwoThreadsGiveTheSameManeuvers runs threads and shards under the sanitizers";
#endif
  CampaignSettings s;
  s.seed = 7;
  s.sites = 3;  // fewer sites than the 3 threads
  s.maneuvers_per_site = 2;
  s.duration = 15.0;
  s.wind = 0.3;
  s.gust = 0.2;
  s.noise_angle = 0.05 * kDeg;
  s.threads = 1;
  const std::string one = campaign_csv(run_campaign(s));
  s.threads = 3;
  EXPECT_EQ(one, campaign_csv(run_campaign(s)));
  s.seed = 8;
  EXPECT_NE(one, campaign_csv(run_campaign(s)));
}

TEST(Campaign, RandomSitesCompileAndHoldTheirBoxCount) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Site site = random_site(seed, 1, 8);
    EXPECT_GE(site.obstacles.size(), 1u);
    EXPECT_LE(site.obstacles.size(), 8u);
    EXPECT_EQ(random_site(seed, 1, 8).obstacles.front().min, site.obstacles.front().min);
  }
  EXPECT_EQ(random_site(3, 4, 4).obstacles.size(), 4u);
}

TEST(Tightening, AbsorbsTheWindItWasDerivedFor) {
  // 0.2 N mean + 0.1 N gusts, declared 0.3 N: no violation, and a cost in time to goal. The
  // payload is measured exactly: the wind alone (with the compiler's tightening since session 5,
  // 0.5 N leaves too few goals reached on the sanitized run's 2 sites to compare).
  CampaignSettings s;
  s.seed = 3;
  s.sites = 16 / kScale;
  s.maneuvers_per_site = 4;
  s.duration = 60.0;
  s.threads = 2;
  s.payload_accuracy = 0.0;
  s.wind = 0.2;
  s.gust = 0.1;
  s.tighten_force = 0.3;
  const CampaignResult r = run_campaign(s);
  const CampaignTotals t = totals(r);
  ASSERT_GT(t.maneuvers, 0);
  EXPECT_EQ(t.with_violation, 0) << campaign_table(r);
  ASSERT_GT(t.compared, 0) << campaign_table(r);
  EXPECT_GT(t.mean_time_to_goal_both, t.mean_time_to_goal_untightened) << campaign_table(r);
}

TEST(Tightening, PreventsTheViolationsTheNominalGovernorMakesInWind) {
  // Site 7 of the seed-3 campaign under 0.7 N + 0.3 N gusts (docs/robustness.md): as compiled,
  // the wind pushes the swing past its limit by more than a degree (4.7 deg; a margin far above
  // any rounding difference between compilers); tightened for 1 N, nothing is broken. (1.4 N is
  // refused since session 17: the swing margin's L1 gain takes 4.9 of the 5 deg at the median pitch.)
  CampaignSettings s;
  s.payload_accuracy = 0.0;  // the payload measured exactly: the wind alone
  s.seed = 3;
  s.first_site = 7;
  s.sites = 1;
  s.maneuvers_per_site = 5;
  s.duration = 60.0;
  s.threads = 1;
  s.wind = 0.7;
  s.gust = 0.3;
  const CampaignResult nominal = run_campaign(s);
  const CampaignTotals n = totals(nominal);
  EXPECT_GE(n.with_violation, 1) << campaign_table(nominal);
  EXPECT_GT(n.worst_swing, 0.5 * kDeg) << campaign_table(nominal);
  s.tighten_force = 1.0;
  const CampaignResult tight = run_campaign(s);
  const CampaignTotals t = totals(tight);
  ASSERT_GT(t.maneuvers, 0);
  EXPECT_EQ(t.with_violation, 0) << campaign_table(tight);
}

}  // namespace
}  // namespace boomgov::campaign
