#include "boomgov/planner/comparison.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include <ompl/base/PlannerStatus.h>
#include <ompl/config.h>

#include "boomgov/report/embedding_view.hpp"
#include "boomgov/report/numbers.hpp"
#include "boomgov/report/plot.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov::planner {
namespace {

using report::fixed;
using report::median;

std::string label(const MethodResult& m) {
  if (m.method == "erg") return "erg";
  return m.method + " #" + std::to_string(m.seed);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool kept_limits(const SimulationResult& r) { return r.violations.empty() && !r.plant_failed && !r.infeasible_start; }

// A planner's row (not one of the two governors): it has a timing law.
bool is_planner(const MethodResult& m) { return m.method != "erg" && m.method != "erg_assisted"; }

// The plan's legs, lengths and graph sizes into the method's row.
void take_plan(const ScenarioPlan& plan, MethodResult& m) {
  for (const LegPlan& l : plan.legs) {
    m.paths.push_back(l.waypoints);
    m.planned_length += l.length;
    m.raw_length += l.raw_length;
    m.graph_states += l.graph_states;
  }
}

}  // namespace

MethodMetrics metrics(const MethodResult& m) {
  MethodMetrics out;
  const SimulationResult& r = m.result;
  for (const ReferenceOutcome& o : r.references) out.reach.push_back(o.reached ? o.time_to_settled : -1.0);
  out.finish = maneuver_time(r);
  for (std::size_t i = 1; i < r.samples.size(); ++i)
    out.path_length += (r.samples[i].x.segment<2>(2) - r.samples[i - 1].x.segment<2>(2)).norm();
  out.peak_swing = std::max(r.peak_theta1, r.peak_theta2);
  out.peak_u3 = r.peak_u3, out.peak_u4 = r.peak_u4;
  out.min_clearance = r.min_clearance.empty() ? std::numeric_limits<double>::quiet_NaN()
                                              : *std::min_element(r.min_clearance.begin(), r.min_clearance.end());
  out.violations = static_cast<int>(r.violations.size());
  out.online_median = median(r.governor_step_seconds);
  out.online_max = r.governor_step_seconds.empty() ? 0.0
                                                   : *std::max_element(r.governor_step_seconds.begin(), r.governor_step_seconds.end());
  out.offline = m.planning_seconds + m.search_seconds + m.compile_seconds;
  return out;
}

std::vector<ReachRatio> reach_ratios(const std::vector<MethodResult>& methods) {
  std::vector<std::vector<double>> reach;  // each method's, computed once
  for (const MethodResult& m : methods) reach.push_back(metrics(m).reach);
  std::vector<ReachRatio> out;
  for (std::size_t g = 0; g < methods.size(); ++g) {
    if (is_planner(methods[g])) continue;
    for (std::size_t r = 0; r < reach[g].size(); ++r) {
      ReachRatio q;
      q.method = methods[g].method, q.reference = static_cast<int>(r), q.governed = reach[g][r];
      for (std::size_t p = 0; p < methods.size(); ++p) {
        if (!is_planner(methods[p]) || !methods[p].safe) continue;
        const std::vector<double>& k = reach[p];
        if (r < k.size() && k[r] >= 0.0 && (q.best < 0.0 || k[r] < q.best)) q.best = k[r], q.best_planner = label(methods[p]);
      }
      if (q.governed >= 0.0 && q.best > 0.0) q.ratio = q.governed / q.best;
      out.push_back(q);
    }
  }
  return out;
}

Comparison run_comparison(const CompiledSite& site, const Scenario& scenario, double compile_seconds,
                          const ComparisonSettings& settings, const ComparisonProgress& progress) {
  const Artifact& artifact = site.artifact;
  const auto t0 = std::chrono::steady_clock::now();
  Comparison c;
  c.site = artifact.site_name;
  c.scenario = scenario.name;
  c.torque_max = artifact.limits.torque_max;
  c.compile_seconds = compile_seconds;
  c.settings = settings;
  if (!c.settings.assist) c.settings.assist = default_assist(artifact);
  const AssistOptions& assist = *c.settings.assist;
  const Controller controller = artifact.controller();
  const CraneModel plant{artifact.crane, PlantModel::exact};
  auto say = [&](const std::string& what) {
    if (progress) progress(what);
  };

  {
    say("erg");
    MethodResult m;
    m.method = "erg";
    m.planner_name = "boomgov_ERG";
    ExplicitReferenceGovernor erg(artifact);
    m.result = simulate(plant, controller, scenario, artifact.limits, site.simulation, &erg);
    m.safe = kept_limits(m.result);
    if (m.result.stalled_at >= 0.0) {
      const std::string gap = erg.describe_gap(m.result.stalled_applied, m.result.stalled_requested);
      m.note = "stalled at " + fixed(m.result.stalled_at, 2) + " s, held by " + (gap.empty() ? erg.describe(m.result.stalled_repelling) : gap) +
               " (margin set by " + erg.describe(m.result.stalled_constraint) + ")";
    }
    m.compile_seconds = compile_seconds;
    c.methods.push_back(std::move(m));
  }
  if (settings.assisted) {
    say("erg_assisted");
    MethodResult m;
    m.method = "erg_assisted";
    m.planner_name = "boomgov_ERG_assisted_" + std::string(to_string(assist.plan.planner));
    m.seed = assist.plan.seed;
    const ScenarioPlan plan = plan_scenario(artifact, scenario, assist.plan);
    m.planned = plan.solved;
    m.planning_seconds = plan.seconds;
    take_plan(plan, m);
    m.compile_seconds = compile_seconds;
    if (plan.solved) {
      m.result = govern_along_plan(site, controller, plant, scenario, plan, assist.lookahead);
      m.safe = kept_limits(m.result);
      if (m.result.stalled_at >= 0.0) m.note = "stalled at " + fixed(m.result.stalled_at, 2) + " s";
    } else {
      m.note = plan.error;
    }
    c.methods.push_back(std::move(m));
  }
  for (PlannerKind kind : settings.planners)
    for (int s = 0; s < settings.seeds; ++s) {
      MethodResult m;
      m.method = to_string(kind);
      m.planner_name = ompl_planner_name(kind);
      m.seed = settings.first_seed + static_cast<unsigned>(s);
      say(label(m));
      PlanRequest request;
      request.planner = kind;
      request.seed = m.seed;
      request.iterations = settings.iterations;
      request.map = settings.map;
      const ScenarioPlan plan = plan_scenario(artifact, scenario, request);
      m.planned = plan.solved;
      m.planning_seconds = plan.seconds;
      m.compile_seconds = compile_seconds;
      take_plan(plan, m);
      if (!plan.solved) {
        m.note = plan.error;
        c.methods.push_back(std::move(m));
        continue;
      }
      ExecutedPlan executed = execute_fastest(site, controller, plant, scenario, plan, settings.search);
      m.search_seconds = executed.seconds;
      m.safe = executed.safe;
      m.timing = executed.timing;
      if (executed.safe) m.result = std::move(executed.result);
      else m.note = "no timing kept the limits (slowest tried " + fixed(settings.search.min_speed * kDegPerRad, 2) + " deg/s)";
      c.methods.push_back(std::move(m));
    }
  c.seconds = seconds_since(t0);
  return c;
}

std::string comparison_csv(const Comparison& c) {
  std::size_t refs = 0;
  for (const MethodResult& m : c.methods) refs = std::max(refs, m.result.references.size());
  std::string out = "method,seed,planned,safe";
  for (std::size_t r = 0; r < refs; ++r) out += ",reach_" + std::to_string(r + 1) + "_s";
  out += ",finish_s,path_length_deg,planned_length_deg,peak_swing_deg,min_clearance_m,violations,"
         "online_median_us,online_max_us,planning_s,timing_search_s,compile_s,offline_s,"
         "timing_profile,timing_speed_deg_s,timing_acceleration_deg_s2,note,peak_u3_nm,peak_u4_nm\n";
  for (const MethodResult& m : c.methods) {
    const MethodMetrics k = metrics(m);
    const bool ran = !m.result.samples.empty();
    const bool timed = is_planner(m) && m.safe;
    std::vector<std::string> cells{m.method, m.method == "erg" ? "" : std::to_string(m.seed), m.planned ? "1" : "0",
                                   m.safe ? "1" : "0"};
    for (std::size_t r = 0; r < refs; ++r) cells.push_back(r < k.reach.size() && k.reach[r] >= 0 ? fixed(k.reach[r], 3) : "");
    cells.push_back(k.finish >= 0 ? fixed(k.finish, 3) : "");
    cells.push_back(ran ? fixed(k.path_length * kDegPerRad, 2) : "");
    cells.push_back(fixed(m.planned_length * kDegPerRad, 2));
    cells.push_back(ran ? fixed(k.peak_swing * kDegPerRad, 3) : "");
    cells.push_back(ran && std::isfinite(k.min_clearance) ? fixed(k.min_clearance, 4) : "");
    cells.push_back(ran ? std::to_string(k.violations) : "");
    cells.push_back(ran ? fixed(k.online_median * 1e6, 3) : "");
    cells.push_back(ran ? fixed(k.online_max * 1e6, 3) : "");
    cells.push_back(fixed(m.planning_seconds, 4));
    cells.push_back(fixed(m.search_seconds, 4));
    cells.push_back(fixed(m.compile_seconds, 4));
    cells.push_back(fixed(k.offline, 4));
    cells.push_back(timed ? to_string(m.timing.profile) : "");
    cells.push_back(timed ? fixed(m.timing.speed * kDegPerRad, 3) : "");
    cells.push_back(timed && m.timing.profile == TimingLaw::Profile::trapezoidal ? fixed(m.timing.acceleration * kDegPerRad, 3) : "");
    std::string note = m.note;
    std::replace(note.begin(), note.end(), ',', ';');
    cells.push_back(note);
    cells.push_back(ran ? fixed(k.peak_u3, 3) : "");
    cells.push_back(ran ? fixed(k.peak_u4, 3) : "");
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) out.push_back(',');
      out.append(cells[i]);
    }
    out.push_back('\n');
  }
  return out;
}

std::string comparison_json(const Comparison& c) {
  using nlohmann::json;
  auto or_null = [](double v) { return v < 0.0 || !std::isfinite(v) ? json(nullptr) : json(v); };
  json j;
  j["format"] = "boomgov-comparison/1";
  j["site"] = c.site;
  j["scenario"] = c.scenario;
  j["compile_seconds"] = c.compile_seconds;
  j["torque_limit"] = {{"u3", std::isfinite(c.torque_max(0)) ? json(c.torque_max(0)) : json(nullptr)},
                       {"u4", std::isfinite(c.torque_max(1)) ? json(c.torque_max(1)) : json(nullptr)}};
  j["seconds"] = c.seconds;
  j["settings"] = {{"seeds", c.settings.seeds},
                   {"first_seed", c.settings.first_seed},
                   {"iterations", c.settings.iterations},
                   {"clearance", c.settings.map.clearance},
                   {"true_images", c.settings.map.true_images},
                   {"assist", {{"planner", to_string(c.settings.assist->plan.planner)},
                               {"iterations", c.settings.assist->plan.iterations},
                               {"clearance", c.settings.assist->plan.map.clearance},
                               {"lookahead", c.settings.assist->lookahead}}}};
  j["methods"] = json::array();
  for (const MethodResult& m : c.methods) {
    const MethodMetrics k = metrics(m);
    json row;
    row["method"] = m.method;
    row["ompl_name"] = m.planner_name;
    row["seed"] = m.method == "erg" ? json(nullptr) : json(m.seed);
    row["planned"] = m.planned;
    row["safe"] = m.safe;
    row["note"] = m.note;
    row["reach_seconds"] = json::array();
    for (double t : k.reach) row["reach_seconds"].push_back(or_null(t));
    row["finish_seconds"] = or_null(k.finish);
    row["path_length"] = k.path_length;
    row["planned_length"] = m.planned_length;
    row["peak_swing"] = k.peak_swing;
    row["peak_torque"] = {{"u3", k.peak_u3}, {"u4", k.peak_u4}};
    row["min_clearance"] = std::isfinite(k.min_clearance) ? json(k.min_clearance) : json(nullptr);
    row["violations"] = k.violations;
    row["online_step_seconds"] = {{"median", k.online_median}, {"max", k.online_max}, {"count", m.result.governor_step_seconds.size()}};
    row["offline_seconds"] = {{"planning", m.planning_seconds}, {"timing_search", m.search_seconds},
                              {"compile", m.compile_seconds}, {"total", k.offline}};
    if (is_planner(m) && m.safe)
      row["timing"] = {{"profile", to_string(m.timing.profile)}, {"speed", m.timing.speed},
                       {"acceleration", m.timing.profile == TimingLaw::Profile::trapezoidal ? json(m.timing.acceleration) : json(nullptr)}};
    row["paths"] = json::array();
    for (const auto& leg : m.paths) {
      json p = json::array();
      for (const Vector2& w : leg) p.push_back({w(0), w(1)});
      row["paths"].push_back(p);
    }
    j["methods"].push_back(row);
  }
  j["reach_ratios"] = json::array();
  for (const ReachRatio& q : reach_ratios(c.methods))
    j["reach_ratios"].push_back({{"method", q.method}, {"reference", q.reference + 1}, {"governed_seconds", or_null(q.governed)},
                                 {"best_planner", q.best_planner.empty() ? json(nullptr) : json(q.best_planner)},
                                 {"best_planner_seconds", or_null(q.best)}, {"ratio", std::isfinite(q.ratio) ? json(q.ratio) : json(nullptr)}});
  return j.dump(2) + "\n";
}

std::string comparison_svg(const Artifact& artifact, const Scenario& scenario, const Comparison& c) {
  // Every method's crane trajectory (solid) and planned path (dotted); planners of the first
  // seed only, so the figure stays readable.
  std::vector<report::JointSpacePath> paths;
  std::size_t colour = 0;
  for (const MethodResult& m : c.methods) {
    if (is_planner(m) && m.seed != c.settings.first_seed) continue;
    const std::string col = m.method == "erg" ? "#111111" : report::palette(2 + colour++);
    if (!m.result.samples.empty()) {
      report::JointSpacePath run{label(m) + " run", {}, col, ""};
      for (std::size_t i = 0; i < m.result.samples.size(); i += 5) run.points.push_back(m.result.samples[i].x.segment<2>(2));
      run.points.push_back(m.result.samples.back().x.segment<2>(2));
      paths.push_back(std::move(run));
    }
    report::JointSpacePath planned{label(m) + " path", {}, col, "2 3"};
    for (const auto& leg : m.paths) planned.points.insert(planned.points.end(), leg.begin(), leg.end());
    if (!planned.points.empty()) paths.push_back(std::move(planned));
  }
  return report::joint_space_svg(artifact, scenario, SimulationResult{},
                                 c.site + " / " + c.scenario + " - crane trajectories (solid) and planned paths (dotted)", paths);
}

std::string comparison_table(const Comparison& c) {
  std::size_t refs = 0;
  for (const MethodResult& m : c.methods) refs = std::max(refs, m.result.references.size());
  std::ostringstream out;
  out << c.site << " / " << c.scenario << ": " << c.methods.size() << " runs in " << fixed(c.seconds, 1) << " s";
  if (std::isfinite(c.torque_max(0)) || std::isfinite(c.torque_max(1)))
    out << " (torque limits |u3| " << (std::isfinite(c.torque_max(0)) ? fixed(c.torque_max(0), 1) : std::string("-")) << ", |u4| "
        << (std::isfinite(c.torque_max(1)) ? fixed(c.torque_max(1), 1) : std::string("-")) << " N m)";
  out << "\n";
  char line[512];
  std::string head = "  method            ";
  for (std::size_t r = 0; r < refs; ++r) head += "  ref" + std::to_string(r + 1) + " [s]";
  head += "  path [deg]  swing [deg]  clear [m]  |u3|/|u4| [N m]  viol  step med/max [us]  offline [s]\n";
  out << head;
  for (const MethodResult& m : c.methods) {
    const MethodMetrics k = metrics(m);
    std::snprintf(line, sizeof line, "  %-18s", label(m).c_str());
    out << line;
    for (std::size_t r = 0; r < refs; ++r) {
      std::snprintf(line, sizeof line, "  %9s", r < k.reach.size() && k.reach[r] >= 0 ? fixed(k.reach[r], 2).c_str() : "-");
      out << line;
    }
    if (m.result.samples.empty()) {
      out << "  not run: " << m.note << "\n";
      continue;
    }
    std::snprintf(line, sizeof line, "  %10.1f  %11.2f  %9.3f  %7.1f/%-7.1f  %4d  %8.2f/%-8.1f  %10.3f", k.path_length * kDegPerRad,
                  k.peak_swing * kDegPerRad, k.min_clearance, k.peak_u3, k.peak_u4, k.violations, k.online_median * 1e6, k.online_max * 1e6,
                  k.offline);
    out << line;
    if (!m.note.empty()) out << "  (" << m.note << ")";
    out << "\n";
  }
  // Issue 15's figure: governed reach time over the best planner's, per reference.
  std::string method;
  for (const ReachRatio& q : reach_ratios(c.methods)) {
    if (q.method != method) out << (method.empty() ? "" : "\n") << "  " << q.method << " / best planner:";
    method = q.method;
    out << "  ref" << q.reference + 1 << " "
        << (std::isfinite(q.ratio) ? fixed(q.ratio, 2) + " (" + fixed(q.governed, 2) + " / " + fixed(q.best, 2) + " s, " + q.best_planner + ")"
                                   : std::string("-"));
  }
  if (!method.empty()) out << "\n";
  return out.str();
}

std::string ompl_benchmark_log(const Comparison& c, const std::string& host) {
  std::ostringstream out;
  out.precision(10);
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  out << "OMPL version " << OMPL_MAJOR_VERSION << "." << OMPL_MINOR_VERSION << "." << OMPL_PATCH_VERSION << "\n";
  out << "Experiment " << c.site << "_" << c.scenario << "\n";
  out << "Running on " << (host.empty() ? "UNKNOWN" : host) << "\n";
  out << "Starting at " << date << "\n";
  out << "<<<|\nboomgov compare: site " << c.site << ", scenario " << c.scenario << "; planners in (theta3, theta4), "
      << c.settings.iterations << " iterations; the governor is the row boomgov_ERG\n|>>>\n";
  out << c.settings.first_seed << " is the random seed\n";
  out << "0 seconds per run\n";  // iteration-bounded, no time limit
  out << "0 MB per run\n";
  out << c.settings.seeds << " runs per planner\n";
  out << c.seconds << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (int i = 0; i < ompl::base::PlannerStatus::TYPE_COUNT; ++i)
    out << "|" << ompl::base::PlannerStatus(static_cast<ompl::base::PlannerStatus::StatusType>(i)).asString();
  out << "\n";
  // Planner rows in order of first appearance, runs grouped under them.
  std::vector<std::string> names;
  for (const MethodResult& m : c.methods)
    if (std::find(names.begin(), names.end(), m.planner_name) == names.end()) names.push_back(m.planner_name);
  out << names.size() << " planners\n";
  static const char* properties[] = {
      "compile time REAL",         "execution time REAL", "graph states INTEGER",   "min clearance REAL",
      "online step max REAL",      "online step median REAL", "path length REAL", "peak swing REAL",
      "simplified solution length REAL", "solution length REAL", "solved BOOLEAN", "status ENUM", "time REAL",
      "timing search time REAL",   "timing speed REAL",   "violations INTEGER"};
  for (const std::string& name : names) {
    out << name << "\n";
    out << "1 common properties\n";
    const int iterations = name == "boomgov_ERG" ? 0
                           : name.rfind("boomgov_ERG_assisted", 0) == 0 ? c.settings.assist->plan.iterations
                                                                       : c.settings.iterations;
    out << "iterations = " << iterations << "\n";
    out << std::size(properties) << " properties for each run\n";
    for (const char* p : properties) out << p << "\n";
    std::vector<const MethodResult*> runs;
    for (const MethodResult& m : c.methods)
      if (m.planner_name == name) runs.push_back(&m);
    out << runs.size() << " runs\n";
    for (const MethodResult* m : runs) {
      const MethodMetrics k = metrics(*m);
      const bool ran = !m->result.samples.empty();
      const bool solved = m->planned && m->safe && k.finish >= 0.0;
      const auto status = m->planned ? ompl::base::PlannerStatus::EXACT_SOLUTION : ompl::base::PlannerStatus::TIMEOUT;
      auto value = [&](bool known, double v) { return known && std::isfinite(v) ? std::to_string(v) : std::string(); };
      out << m->compile_seconds << "; " << value(k.finish >= 0.0, k.finish) << "; " << m->graph_states << "; "
          << value(ran, k.min_clearance) << "; " << value(ran, k.online_max) << "; " << value(ran, k.online_median) << "; "
          << value(ran, k.path_length) << "; " << value(ran, k.peak_swing) << "; " << m->planned_length << "; "
          << m->raw_length << "; "
          << (solved ? 1 : 0) << "; " << static_cast<int>(status) << "; " << m->planning_seconds << "; "
          << m->search_seconds << "; " << value(m->safe && m->timing.speed > 0.0 && is_planner(*m), m->timing.speed)
          << "; " << value(ran, k.violations) << "; \n";
    }
    out << ".\n";
  }
  return out.str();
}

}  // namespace boomgov::planner
