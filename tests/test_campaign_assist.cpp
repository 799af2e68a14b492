// The planner-assisted governor in the campaign (tools/campaign/.../campaign_assist.hpp,
// docs/robustness.md "The planner-assisted campaign"): it reaches the goals the plain governor
// stalls on, with no violation; a start nearer than delta to a constraint is left by an escape
// to the nearest delta-clear point, from which the path keeps the full delta; a plan that fails
// is recorded and the maneuver governed by the plain ERG; the files say which governor ran.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "boomgov/campaign/campaign.hpp"
#include "boomgov/campaign/campaign_assist.hpp"
#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/planner/joint_space_map.hpp"
#include "boomgov/planner/path_planner.hpp"
#include "boomgov/planner/plan_execution.hpp"

namespace boomgov::campaign {
namespace {

// A campaign site (docs/robustness.md's seed 4 campaign draws such sites) compiled as the
// campaign compiles it.
const Artifact& campaign_artifact() {
  static const Artifact artifact = [] {
    CompileReport report;
    return compile_site(campaign_site(CampaignSettings{}, random_site(3, 3, 3)), report).artifact;
  }();
  return artifact;
}

// A point `gap` [rad] outside the middle of a polygon edge, admissible and nearer than delta to
// that polygon only: a start of the kind the campaign draws (a positive margin, not delta).
bool start_near_a_polygon(const Artifact& a, double gap, Vector2& out) {
  const planner::JointSpaceMap plain(a, {0.0});
  for (const PolygonConstraint& p : a.polygons)
    for (std::size_t i = 0; i < p.vertices.size(); ++i) {
      const Vector2 edge = p.vertices[(i + 1) % p.vertices.size()] - p.vertices[i];
      const Vector2 outward = Vector2(edge(1), -edge(0)).normalized();  // counter-clockwise vertices
      const Vector2 v = p.vertices[i] + 0.5 * edge + gap * outward;
      if (plain.valid(v) && std::abs(plain.clearance(v) - gap) < 1e-9 && v(0) > a.limits.theta3_min + 0.5 &&
          v(0) < a.limits.theta3_max - 0.5) {
        out = v;
        return true;
      }
    }
  return false;
}

// The admissible point farthest from `from` on a grid, at least 1.2 delta clear (as the
// campaign's goals are).
Vector2 far_goal(const Artifact& a, const Vector2& from) {
  const planner::JointSpaceMap clear(a, {1.2 * a.erg.delta});
  Vector2 best = from;
  for (double pitch = a.limits.theta3_min; pitch <= a.limits.theta3_max; pitch += 0.05)
    for (double yaw = -3.0; yaw <= 3.0; yaw += 0.05) {
      const Vector2 v(pitch, yaw);
      if (clear.valid(v) && (v - from).norm() > (best - from).norm()) best = v;
    }
  return best;
}

TEST(CampaignAssist, AStartNearerThanDeltaIsLeftByAnEscapeAndThePathKeepsDelta) {
  const Artifact& a = campaign_artifact();
  const double delta = a.erg.delta;
  Vector2 start;
  ASSERT_TRUE(start_near_a_polygon(a, 0.01, start)) << "no polygon edge with room beside it";
  const Vector2 goal = far_goal(a, start);
  ASSERT_GT((goal - start).norm(), 0.5);

  // Planned from the start itself, the leg's clearance is the start's: the path would hug the
  // constraints where the field stalls (the problem the escape solves).
  planner::AssistOptions options = planner::default_assist(a);
  Scenario direct;
  direct.initial_state = equilibrium_state(start);
  direct.references = {{goal, ReferenceTrigger::at_time, 0.0}};
  const planner::ScenarioPlan hugging = planner::plan_scenario(a, direct, options.plan);
  ASSERT_TRUE(hugging.solved) << hugging.error;
  EXPECT_LT(hugging.legs.front().clearance, 0.011);

  // The escape: delta clear, no nearer than it must be (the clearance grows at most as fast as
  // the distance), reached in a straight line that comes no nearer to a constraint than the start.
  Vector2 escape;
  ASSERT_TRUE(escape_point(a, start, goal, delta, escape));
  EXPECT_TRUE(planner::JointSpaceMap(a, {delta}).valid(escape));
  EXPECT_GE((escape - start).norm(), delta - 0.01 - 1e-9);
  EXPECT_LE((escape - start).norm(), 1.5 * delta);
  EXPECT_TRUE(planner::JointSpaceMap(a, {0.0099}).segment_valid(start, escape));
  Vector2 same;
  ASSERT_TRUE(escape_point(a, escape, goal, delta, same));  // a delta-clear start is its own
  EXPECT_EQ(same, escape);

  const AssistPath path = assist_path(a, start, goal, 17);
  ASSERT_TRUE(path.planned) << path.reason;
  ASSERT_EQ(path.legs.size(), 1u);
  const std::vector<Vector2>& w = path.legs.front().path.waypoints();
  ASSERT_GE(w.size(), 3u);
  EXPECT_EQ(w.front(), start);
  EXPECT_EQ(w.back(), goal);
  EXPECT_EQ(path.legs.front().target, goal);
  EXPECT_NEAR(path.escape, (w[1] - start).norm(), 1e-12);
  EXPECT_GT(path.escape, 0.0);
  const planner::JointSpaceMap full(a, {delta});
  for (std::size_t i = 1; i + 1 < w.size(); ++i) EXPECT_TRUE(full.segment_valid(w[i], w[i + 1])) << "segment " << i;
  EXPECT_NEAR(path.length, path.legs.front().path.length(), 1e-12);
  EXPECT_GT(path.seconds, 0.0);

  // Seeded: the same seed gives the same path.
  EXPECT_EQ(assist_path(a, start, goal, 17).legs.front().path.waypoints(), w);
}

TEST(CampaignAssist, APlanThatFailsSaysWhy) {
  const Artifact& a = campaign_artifact();
  Vector2 start;
  ASSERT_TRUE(start_near_a_polygon(a, 0.01, start));
  // A goal inside a polygon: no path reaches it.
  Vector2 inside = Vector2::Zero();
  for (const Vector2& v : a.polygons.front().vertices) inside += v / static_cast<double>(a.polygons.front().vertices.size());
  const AssistPath failed = assist_path(a, start, inside, 1);
  EXPECT_FALSE(failed.planned);
  EXPECT_TRUE(failed.retried);  // the second try (30000 iterations) failed too
  EXPECT_TRUE(failed.legs.empty());
  EXPECT_EQ(failed.reason.rfind("no path delta clear: ", 0), 0u) << failed.reason;
  EXPECT_EQ(assist_seed(0), 1u);  // OMPL ignores a seed of 0
  EXPECT_EQ(assist_seed(4294967295ull), 1u);
}

// One site of docs/robustness.md's seed 4 campaign, replayed (--first-site): `maneuvers` pairs.
CampaignSettings one_site(int site, int maneuvers) {
  CampaignSettings s;
  s.seed = 4;
  s.first_site = site;
  s.sites = 1;
  s.maneuvers_per_site = maneuvers;
  s.integral = true;
  s.threads = 1;
  return s;
}

// The same maneuvers with the plain and the assisted governor: maneuver `stalling` stalls with
// the plain one (the field at rest beside a polygon), and the assisted one reaches every goal,
// along its path, with no violation. `assisted`: that campaign.
void assisted_reaches_what_the_plain_governor_stalls_on(CampaignSettings s, std::size_t stalling, CampaignResult& assisted) {
  const CampaignResult plain = run_campaign(s);
  s.assisted = true;
  assisted = run_campaign(s);
  const std::size_t n = static_cast<std::size_t>(s.maneuvers_per_site);
  ASSERT_EQ(plain.maneuvers.size(), n) << campaign_table(plain);
  ASSERT_EQ(assisted.maneuvers.size(), n) << campaign_table(assisted);
  const ManeuverRecord& stalled = plain.maneuvers[stalling];
  EXPECT_TRUE(stalled.stalled) << campaign_table(plain);
  EXPECT_FALSE(stalled.reached);
  EXPECT_EQ(stalled.stall_reason.rfind("field at rest (nearest: polygon", 0), 0u) << stalled.stall_reason;
  EXPECT_EQ(stalled.assist, "");
  for (std::size_t k = 0; k < n; ++k) {
    const ManeuverRecord& m = assisted.maneuvers[k];
    EXPECT_EQ(m.start_pitch, plain.maneuvers[k].start_pitch);  // the same maneuvers
    EXPECT_EQ(m.goal_yaw, plain.maneuvers[k].goal_yaw);
    EXPECT_EQ(m.payload_measured, plain.maneuvers[k].payload_measured);
    EXPECT_EQ(m.assist, "path") << m.assist_reason;
    EXPECT_TRUE(m.reached) << campaign_table(assisted);
    EXPECT_EQ(m.violations, 0);
    EXPECT_FALSE(m.plant_failed);
    EXPECT_GT(m.path_length, 0.0);
  }
  const CampaignTotals t = totals(assisted);
  EXPECT_EQ(t.along_path, static_cast<int>(n));
  EXPECT_EQ(t.fell_back, 0);
  EXPECT_EQ(t.reached_along_path, static_cast<int>(n));

  // The files say which governor ran; the plain campaign's have no trace of the assisted one.
  const nlohmann::json a = nlohmann::json::parse(campaign_json(assisted));
  EXPECT_EQ(a["settings"]["governor"], "assisted");
  EXPECT_EQ(a["assist"]["along_path"], n);
  EXPECT_EQ(a["assist"]["fell_back"], 0);
  EXPECT_GT(a["assist"]["planning_s"]["total"].get<double>(), 0.0);
  const nlohmann::json p = nlohmann::json::parse(campaign_json(plain));
  EXPECT_FALSE(p["settings"].contains("governor"));
  EXPECT_FALSE(p.contains("assist"));
  const std::string csv = campaign_csv(assisted);
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",assist,assist_reason,plan_retried,escape_rad,path_length_rad"), std::string::npos);
  EXPECT_EQ(campaign_csv(plain).find("assist"), std::string::npos);
  EXPECT_NE(campaign_table(assisted).find(std::to_string(n) + " along a planned path"), std::string::npos) << campaign_table(assisted);
}

// Site 2, the default 5 % load cell: the plain field comes to rest on maneuver 1.
TEST(CampaignAssist, ReachesWhatThePlainGovernorStallsOn) {
  CampaignResult assisted;
  assisted_reaches_what_the_plain_governor_stalls_on(one_site(2, 2), 1, assisted);
}

// Site 12, the payload measured exactly: maneuver 0 starts nearer than delta to a polygon; the
// plain field comes to rest, the assisted governor escapes and reaches the goal.
TEST(CampaignAssist, ReachesWhatThePlainGovernorStallsOnFromAStartNearerThanDelta) {
  CampaignSettings s = one_site(12, 1);
  s.payload_accuracy = 0.0;
  CampaignResult assisted;
  assisted_reaches_what_the_plain_governor_stalls_on(s, 0, assisted);
  ASSERT_EQ(assisted.maneuvers.size(), 1u);
  EXPECT_GT(assisted.maneuvers[0].escape, 0.0);
  EXPECT_EQ(totals(assisted).escaped, 1);
}

// A fallen-back maneuver is counted as one, with its reason, and as reached only if the plain
// ERG reached it.
TEST(CampaignAssist, AFallbackIsCountedWithItsReason) {
  CampaignResult r;
  r.settings.assisted = true;
  ManeuverRecord m;
  m.ran = true;
  m.assist = "fallback";
  m.assist_reason = "no path delta clear: leg 1: Invalid goal";
  m.plan_seconds = 0.25;
  r.maneuvers = {m, m};
  r.maneuvers[1].reached = true;
  r.maneuvers[1].time_to_goal = 10.0;
  const CampaignTotals t = totals(r);
  EXPECT_EQ(t.fell_back, 2);
  EXPECT_EQ(t.along_path, 0);
  EXPECT_EQ(t.reached, 1);
  EXPECT_EQ(t.fallback_reasons.at("no path delta clear: leg #: Invalid goal"), 2);
  const nlohmann::json j = nlohmann::json::parse(campaign_json(r));
  EXPECT_EQ(j["assist"]["fell_back"], 2);
  EXPECT_EQ(j["assist"]["fallback_reasons"]["no path delta clear: leg #: Invalid goal"], 2);
  EXPECT_DOUBLE_EQ(j["assist"]["planning_s"]["total"].get<double>(), 0.5);
  EXPECT_NE(campaign_table(r).find("2 fell back to the plain ERG; 2 no path delta clear"), std::string::npos) << campaign_table(r);
  EXPECT_NE(campaign_csv(r).find(",fallback,no path delta clear: leg 1: Invalid goal,"), std::string::npos);
}

}  // namespace
}  // namespace boomgov::campaign
