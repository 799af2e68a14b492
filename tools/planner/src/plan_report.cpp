#include "boomgov/planner/plan_report.hpp"
#include "boomgov/runtime/units.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

namespace boomgov::planner {
namespace {


nlohmann::json timing_json(const TimingLaw& t) {
  return {{"profile", to_string(t.profile)},
          {"speed", t.speed},
          {"acceleration", t.profile == TimingLaw::Profile::trapezoidal ? nlohmann::json(t.acceleration) : nlohmann::json(nullptr)}};
}

}  // namespace

std::string plan_json(const std::string& site, const std::string& scenario, const ScenarioPlan& plan,
                      const ExecutedPlan& executed) {
  using nlohmann::json;
  json j;
  j["format"] = "boomgov-plan/1";
  j["site"] = site;
  j["scenario"] = scenario;
  j["planner"] = to_string(plan.request.planner);
  j["ompl_name"] = ompl_planner_name(plan.request.planner);
  j["seed"] = plan.request.seed;
  j["iterations"] = plan.request.iterations;
  j["time_limit"] = plan.request.time_limit > 0.0 ? json(plan.request.time_limit) : json(nullptr);
  j["clearance"] = plan.request.map.clearance;
  j["true_images"] = plan.request.map.true_images;
  j["planning_seconds"] = plan.seconds;
  j["legs"] = json::array();
  for (const LegPlan& l : plan.legs) {
    json points = json::array();
    for (const Vector2& w : l.waypoints) points.push_back({w(0), w(1)});
    j["legs"].push_back({{"start", {l.start(0), l.start(1)}},
                         {"goal", {l.goal(0), l.goal(1)}},
                         {"status", l.status},
                         {"solved", l.solved},
                         {"waypoints", points},
                         {"raw_length", l.raw_length},
                         {"length", l.length},
                         {"clearance", l.clearance},
                         {"seconds", l.seconds},
                         {"graph_states", l.graph_states}});
  }
  j["timing"] = executed.safe ? timing_json(executed.timing) : json(nullptr);
  j["timing_candidates"] = json::array();
  for (const TimingCandidate& c : executed.candidates)
    j["timing_candidates"].push_back({{"timing", timing_json(c.timing)},
                                      {"safe", c.safe},
                                      {"finish", c.finish < 0.0 ? json(nullptr) : json(c.finish)}});
  j["timing_simulations"] = executed.simulations;
  j["timing_search_seconds"] = executed.seconds;
  return j.dump(2) + "\n";
}

std::string plan_summary(const ScenarioPlan& plan, const ExecutedPlan* executed) {
  std::string out;
  char line[256];
  for (std::size_t i = 0; i < plan.legs.size(); ++i) {
    const LegPlan& l = plan.legs[i];
    std::snprintf(line, sizeof line, "  leg %zu: %s, %ld states, length %.1f deg (raw %.1f), clearance %.2f deg, %.3f s\n", i + 1,
                  l.status.c_str(), l.graph_states, l.length * kDegPerRad, l.raw_length * kDegPerRad, l.clearance * kDegPerRad, l.seconds);
    out += line;
  }
  if (executed == nullptr) return out;
  out += "  timing search (" + std::to_string(executed->simulations) + " simulations, ";
  std::snprintf(line, sizeof line, "%.2f s):\n", executed->seconds);
  out += line;
  for (const TimingCandidate& c : executed->candidates) {
    const bool chosen = executed->safe && c.safe && c.timing.profile == executed->timing.profile &&
                        c.timing.acceleration == executed->timing.acceleration && c.timing.speed == executed->timing.speed;
    if (c.timing.profile == TimingLaw::Profile::constant)
      std::snprintf(line, sizeof line, "    %s constant speed      ", chosen ? "*" : " ");
    else
      std::snprintf(line, sizeof line, "    %s trapezoid %5.1f deg/s2", chosen ? "*" : " ", c.timing.acceleration * kDegPerRad);
    out += line;
    if (!c.safe) {
      out += ": no safe speed\n";
      continue;
    }
    std::snprintf(line, sizeof line, ": %6.2f deg/s, maneuver time %s\n", c.timing.speed * kDegPerRad,
                  c.finish < 0.0 ? "never" : (std::to_string(c.finish).substr(0, 6) + " s").c_str());
    out += line;
  }
  return out;
}

}  // namespace boomgov::planner
