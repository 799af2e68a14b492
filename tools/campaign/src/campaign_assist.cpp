#include "boomgov/campaign/campaign_assist.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

#include "boomgov/planner/joint_space_map.hpp"
#include "boomgov/planner/path_planner.hpp"
#include "boomgov/planner/plan_execution.hpp"

namespace boomgov::campaign {
namespace {

constexpr int kRings = 64;       // radii clearance / 16 .. 4 clearance
constexpr int kDirections = 90;  // every 4 deg
constexpr int kRetryIterations = 30000;

}  // namespace

unsigned assist_seed(std::uint64_t maneuver_seed) { return static_cast<unsigned>(maneuver_seed % 4294967295ull) + 1u; }

bool escape_point(const Artifact& artifact, const Vector2& start, const Vector2& goal, double clearance, Vector2& out) {
  const planner::JointSpaceMap clear(artifact, {clearance});
  if (clear.valid(start)) {
    out = start;
    return true;
  }
  // The way out may not come nearer to any constraint than the start is: the ERG follows it
  // away from the constraint that is too near, not along another one.
  const double own = planner::JointSpaceMap(artifact, {0.0}).clearance(start);
  const planner::JointSpaceMap way(artifact, {0.99 * own});
  for (int ring = 1; ring <= kRings; ++ring) {
    const double radius = clearance * ring / 16.0;
    bool found = false;
    double best = 0.0;
    for (int k = 0; k < kDirections; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / kDirections;
      const Vector2 p = start + radius * Vector2(std::cos(angle), std::sin(angle));
      if (!clear.valid(p) || !way.segment_valid(start, p)) continue;
      const double to_goal = (goal - p).norm();
      if (!found || to_goal < best) {
        found = true;
        best = to_goal;
        out = p;
      }
    }
    if (found) return true;
  }
  return false;
}

AssistPath assist_path(const Artifact& artifact, const Vector2& start, const Vector2& goal, std::uint64_t maneuver_seed) {
  const auto t0 = std::chrono::steady_clock::now();
  AssistPath out;
  planner::AssistOptions assist = planner::default_assist(artifact);
  assist.plan.seed = assist_seed(maneuver_seed);
  out.lookahead = assist.lookahead;
  auto seconds = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  // The planner lowers a leg's clearance to 0.99 of its start's: the escape point is searched
  // that much clearer, so that the path from it keeps the full delta.
  const double clearance = assist.plan.map.clearance;
  Vector2 from = start;
  if (!escape_point(artifact, start, goal, clearance / 0.99, from)) {
    out.reason = "no point delta clear within 4 delta of the start";
    out.seconds = seconds();
    return out;
  }
  out.escape = (from - start).norm();
  Scenario scenario;
  scenario.name = "campaign";
  scenario.initial_state = equilibrium_state(from);
  scenario.references = {{goal, ReferenceTrigger::at_time, 0.0}};
  planner::ScenarioPlan plan = planner::plan_scenario(artifact, scenario, assist.plan);
  if (!plan.solved) {
    // RRT* at 3000 iterations misses some narrow passages that are delta wide (seed 4, site 149
    // of docs/robustness.md's 1000: 5 seeds of 8 missed it, 20000 iterations found it): one more
    // try, the same seed with kRetryIterations, before the plain governor takes the maneuver.
    assist.plan.iterations = kRetryIterations;
    plan = planner::plan_scenario(artifact, scenario, assist.plan);
    out.retried = true;
  }
  out.seconds = seconds();
  if (!plan.solved) {
    out.reason = "no path delta clear: " + plan.error;
    return out;
  }
  std::vector<Vector2> waypoints = plan.legs.front().waypoints;
  if (out.escape > 0.0) waypoints.insert(waypoints.begin(), start);
  out.legs.push_back({goal, ReferencePath(waypoints), TimingLaw{}});
  out.length = out.legs.front().path.length();
  out.planned = true;
  return out;
}

}  // namespace boomgov::campaign
