#include "boomgov/report/run_report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "boomgov/report/numbers.hpp"
#include "boomgov/report/plot.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov::report {
namespace {


nlohmann::json time_or_null(double t) { return t < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(t); }

Series column(const SimulationResult& r, const std::string& label, const std::string& color, double scale,
              double (*get)(const TrajectorySample&), const std::string& dash = "") {
  Series s;
  s.label = label;
  s.style.color = color;
  s.style.dash = dash;
  for (const TrajectorySample& p : r.samples) {
    s.x.push_back(p.time);
    s.y.push_back(scale * get(p));
  }
  return s;
}

}  // namespace

std::string trajectory_csv(const SimulationResult& result) {
  std::string out =
      "t,theta1,theta2,theta3,theta4,dtheta1,dtheta2,dtheta3,dtheta4,u3,u4,"
      "applied_theta3,applied_theta4,requested_theta3,requested_theta4,load_x,load_y,load_z,"
      "governor_status,safety_margin,limiting_constraint\n";
  out.reserve(result.samples.size() * 300);
  // Shortest text that reads back as the same double: a replay (verify, Python, a reader of
  // the file) sees the run's values exactly.
  char buf[64];
  auto add = [&](double v) {
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf - 1, v);
    *r.ptr = ',';
    out.append(buf, static_cast<std::size_t>(r.ptr + 1 - buf));
  };
  for (const TrajectorySample& s : result.samples) {
    add(s.time);
    for (int i = 0; i < 8; ++i) add(s.x(i));
    add(s.u(0));
    add(s.u(1));
    add(s.applied(0));
    add(s.applied(1));
    add(s.requested(0));
    add(s.requested(1));
    for (int i = 0; i < 3; ++i) add(s.load(i));
    out += to_string(s.status);
    out += ',';
    add(s.safety_margin);
    out += std::to_string(s.limiting_constraint);
    out += '\n';
  }
  return out;
}

bool payload_consistent(const RunDescription& run, const SimulationResult& result) {
  if (!(run.payload > 0.0) || std::isnan(result.payload_at_rest_min)) return true;
  const double lo = run.payload / (1.0 + run.payload_accuracy) * (1.0 - kWeighAllowance);
  const double hi = run.payload / (1.0 - run.payload_accuracy) * (1.0 + kWeighAllowance);
  return result.payload_at_rest_min >= lo && result.payload_at_rest_max <= hi;
}

std::string summary_json(const RunDescription& run, const SimulationResult& result) {
  nlohmann::json j;
  j["format"] = "boomgov-summary/1";
  j["site"] = run.site;
  j["scenario"] = run.scenario;
  j["governor"] = run.governor;
  j["plant"] = run.plant;
  j["duration"] = run.duration;
  j["end_time"] = result.end_time;
  j["infeasible_start"] = result.infeasible_start;
  j["plant_failed"] = result.plant_failed;
  j["failure"] = result.failure;
  j["warnings"] = run.warnings;
  j["references"] = nlohmann::json::array();
  for (const ReferenceOutcome& o : result.references) {
    j["references"].push_back({{"target", {o.target(0), o.target(1)}},
                               {"requested_at", o.requested_at < 0 ? nlohmann::json(nullptr) : nlohmann::json(o.requested_at)},
                               {"reached", o.reached},
                               {"time_to_within", time_or_null(o.time_to_within)},
                               {"time_to_settled", time_or_null(o.time_to_settled)}});
  }
  j["peak"] = {{"theta1", result.peak_theta1}, {"theta2", result.peak_theta2}, {"u3", result.peak_u3}, {"u4", result.peak_u4}};
  j["theta3_range"] = {result.theta3_min, result.theta3_max};
  j["limits"] = {{"swing", run.limits.swing_limit}, {"pitch", {run.limits.theta3_min, run.limits.theta3_max}}};
  // The actuators' limits where the site has them (null: none); the peaks above are commanded.
  for (int i = 0; i < 2; ++i)
    j["limits"]["torque"][i == 0 ? "u3" : "u4"] =
        std::isfinite(run.limits.torque_max(i)) ? nlohmann::json(run.limits.torque_max(i)) : nlohmann::json(nullptr);
  j["min_clearance"] = nlohmann::json::object();
  for (std::size_t b = 0; b < run.limits.boxes.size(); ++b) j["min_clearance"][run.limits.boxes[b].name] = result.min_clearance[b];
  j["violations"] = nlohmann::json::array();
  for (const ViolationEvent& v : result.violations)
    j["violations"].push_back({{"kind", to_string(v.kind)}, {"name", v.name}, {"start", v.start}, {"end", v.end}, {"worst", v.worst}});
  j["violation_count"] = result.violations.size();
  const auto& steps = result.governor_step_seconds;
  j["governor_holding_steps"] = result.governor_holding_steps;
  j["governor_negative_margin"] = {{"steps", result.governor_negative_margin_steps},
                                   {"longest_s", result.governor_negative_margin_longest}};
  j["governor_steps"] = {{"full", result.governor_steps[0]},
                         {"halved", std::vector<int>(result.governor_steps.begin() + 1, result.governor_steps.begin() + kStepHeld)},
                         {"held", result.governor_steps[kStepHeld]}};
  j["stalled_at"] = time_or_null(result.stalled_at);
  j["stalled_constraint"] = result.stalled_constraint;
  if (result.stalled_at < 0.0) {
    j["stall"] = nullptr;
  } else {
    j["stall"] = {{"at", result.stalled_at},
                  {"held_by", run.stalled_gap.empty() ? run.stalled_repelling : run.stalled_gap},
                  {"held_by_index", result.stalled_repelling},
                  {"refused_by", run.stalled_refused.empty() ? std::string("none") : run.stalled_refused},
                  {"refused_by_index", result.stalled_refused},
                  {"applied", {result.stalled_applied(0), result.stalled_applied(1)}},
                  {"distance_to_reference", result.stalled_distance},
                  {"margin_set_by", run.stalled_constraint}};
  }
  const double worst = steps.empty() ? 0.0 : *std::max_element(steps.begin(), steps.end());
  const bool weighed = !std::isnan(result.payload_at_rest);
  j["payload"] = {{"told", run.payload > 0.0 ? nlohmann::json(run.payload) : nlohmann::json(nullptr)},
                  {"accuracy", run.payload_accuracy},
                  {"at_rest", weighed ? nlohmann::json(result.payload_at_rest) : nlohmann::json(nullptr)},
                  {"at_rest_range", weighed ? nlohmann::json({result.payload_at_rest_min, result.payload_at_rest_max}) : nlohmann::json(nullptr)},
                  {"consistent", payload_consistent(run, result)}};
  j["governor_step"] = {{"count", steps.size()}, {"median", median(steps)}, {"max", worst}};
  if (run.governor_period > 0.0) {
    j["governor_step"]["period"] = run.governor_period;
    j["governor_step"]["max_over_period"] = worst / run.governor_period;
    j["governor_step"]["overruns"] = std::count_if(steps.begin(), steps.end(), [&](double s) { return s > run.governor_period; });
  }
  return j.dump(2) + "\n";
}

std::string time_series_svg(const RunDescription& run, const SimulationResult& result) {
  Figure f;
  f.title = run.site + " / " + run.scenario + " - governor: " + run.governor + ", plant: " + run.plant;
  f.columns = 2;
  f.panel_width = 620;
  f.panel_height = 280;
  const LineStyle limit_style{"#444444", 1.0, "6 4", 1.0};

  Panel pitch;
  pitch.title = "Boom pitch theta3";
  pitch.x_label = "time [s]";
  pitch.y_label = "theta3 [deg]";
  pitch.series.push_back(column(result, "requested r", "#d62728", kDegPerRad, [](const TrajectorySample& s) { return s.requested(0); }, "5 3"));
  pitch.series.push_back(column(result, "applied v", "#2ca02c", kDegPerRad, [](const TrajectorySample& s) { return s.applied(0); }));
  pitch.series.push_back(column(result, "theta3", "#1f77b4", kDegPerRad, [](const TrajectorySample& s) { return s.x(2); }));
  pitch.hlines.push_back({run.limits.theta3_min * kDegPerRad, limit_style, "pitch limits"});
  pitch.hlines.push_back({run.limits.theta3_max * kDegPerRad, limit_style, ""});
  f.panels.push_back(pitch);

  Panel yaw;
  yaw.title = "Boom yaw theta4";
  yaw.x_label = "time [s]";
  yaw.y_label = "theta4 [deg]";
  yaw.series.push_back(column(result, "requested r", "#d62728", kDegPerRad, [](const TrajectorySample& s) { return s.requested(1); }, "5 3"));
  yaw.series.push_back(column(result, "applied v", "#2ca02c", kDegPerRad, [](const TrajectorySample& s) { return s.applied(1); }));
  yaw.series.push_back(column(result, "theta4", "#1f77b4", kDegPerRad, [](const TrajectorySample& s) { return s.x(3); }));
  f.panels.push_back(yaw);

  for (int i = 0; i < 2; ++i) {
    Panel swing;
    swing.title = i == 0 ? "Radial swing theta1" : "Tangential swing theta2";
    swing.x_label = "time [s]";
    swing.y_label = i == 0 ? "theta1 [deg]" : "theta2 [deg]";
    swing.series.push_back(i == 0 ? column(result, "theta1", "#1f77b4", kDegPerRad, [](const TrajectorySample& s) { return s.x(0); })
                                  : column(result, "theta2", "#1f77b4", kDegPerRad, [](const TrajectorySample& s) { return s.x(1); }));
    swing.hlines.push_back({run.limits.swing_limit * kDegPerRad, limit_style, "swing limit"});
    swing.hlines.push_back({-run.limits.swing_limit * kDegPerRad, limit_style, ""});
    f.panels.push_back(swing);
  }
  for (int i = 0; i < 2; ++i) {
    Panel torque;
    torque.title = i == 0 ? "Pitch torque u3" : "Yaw torque u4";
    torque.x_label = "time [s]";
    torque.y_label = i == 0 ? "u3 [N m]" : "u4 [N m]";
    torque.series.push_back(i == 0 ? column(result, "u3", "#9467bd", 1.0, [](const TrajectorySample& s) { return s.u(0); })
                                   : column(result, "u4", "#9467bd", 1.0, [](const TrajectorySample& s) { return s.u(1); }));
    if (std::isfinite(run.limits.torque_max(i))) {
      torque.hlines.push_back({run.limits.torque_max(i), limit_style, "torque limit"});
      torque.hlines.push_back({-run.limits.torque_max(i), limit_style, ""});
    }
    f.panels.push_back(torque);
  }
  return render_svg(f);
}

std::string operational_space_svg(const RunDescription& run, const SimulationResult& result) {
  Figure f;
  f.title = run.site + " / " + run.scenario + " - load path (" + run.governor + ")";
  f.columns = 2;
  f.panel_width = 560;
  f.panel_height = 520;
  Panel top, side;
  top.title = "Seen from above";
  top.x_label = "x [m]";
  top.y_label = "y [m]";
  side.title = "Seen from the side (horizontal distance from the pivot)";
  side.x_label = "r = sqrt(x^2 + y^2) [m]";
  side.y_label = "z [m]";
  top.equal_aspect = side.equal_aspect = true;
  for (std::size_t b = 0; b < run.limits.boxes.size(); ++b) {
    const Box& box = run.limits.boxes[b];
    Polygon p;
    p.label = box.name;
    p.style.color = palette(b + 3);
    p.style.opacity = 0.3;
    p.style.stroke = palette(b + 3);
    const Vector3 centre = 0.5 * (box.min + box.max), half = 0.5 * (box.max - box.min);
    const double c = std::cos(box.yaw), s = std::sin(box.yaw);
    const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& k : corners) {
      const double lx = k[0] * half(0), ly = k[1] * half(1);
      p.x.push_back(centre(0) + c * lx - s * ly);
      p.y.push_back(centre(1) + s * lx + c * ly);
    }
    top.polygons.push_back(p);
  }
  Series path_top, path_side;
  path_top.label = path_side.label = "load";
  for (const TrajectorySample& s : result.samples) {
    path_top.x.push_back(s.load(0));
    path_top.y.push_back(s.load(1));
    path_side.x.push_back(std::hypot(s.load(0), s.load(1)));
    path_side.y.push_back(s.load(2));
  }
  top.series.push_back(path_top);
  side.series.push_back(path_side);
  if (!result.samples.empty()) {
    const Vector3& a = result.samples.front().load;
    const Vector3& b = result.samples.back().load;
    top.markers.push_back({"start", a(0), a(1), "#000000", "circle", 5});
    top.markers.push_back({"end", b(0), b(1), "#d62728", "square", 5});
    side.markers.push_back({"start", std::hypot(a(0), a(1)), a(2), "#000000", "circle", 5});
    side.markers.push_back({"end", std::hypot(b(0), b(1)), b(2), "#d62728", "square", 5});
  }
  top.markers.push_back({"pivot", 0.0, 0.0, "#444444", "cross", 6});
  // The side view unrolls the yaw, so boxes are drawn as their radial extent.
  for (std::size_t b = 0; b < run.limits.boxes.size(); ++b) {
    const Box& box = run.limits.boxes[b];
    double r_min = 1e300, r_max = 0.0;
    const Vector3 centre = 0.5 * (box.min + box.max), half = 0.5 * (box.max - box.min);
    const double c = std::cos(box.yaw), s = std::sin(box.yaw);
    for (int i = 0; i <= 20; ++i)
      for (int k = 0; k <= 20; ++k) {
        const double lx = (2.0 * i / 20 - 1) * half(0), ly = (2.0 * k / 20 - 1) * half(1);
        const double r = std::hypot(centre(0) + c * lx - s * ly, centre(1) + s * lx + c * ly);
        r_min = std::min(r_min, r);
        r_max = std::max(r_max, r);
      }
    Polygon p;
    p.label = box.name + " (radial extent)";
    p.style.color = palette(b + 3);
    p.style.opacity = 0.2;
    p.style.stroke = palette(b + 3);
    p.x = {r_min, r_max, r_max, r_min};
    p.y = {box.min(2), box.min(2), box.max(2), box.max(2)};
    side.polygons.push_back(p);
  }
  if (run.limits.ground_z > -1e8) side.hlines.push_back({run.limits.ground_z, {"#8c564b", 1.5, "", 1.0}, "ground"});
  f.panels.push_back(top);
  f.panels.push_back(side);
  return render_svg(f);
}

std::string terminal_table(const RunDescription& run, const SimulationResult& result) {
  std::ostringstream out;
  out << run.site << " / " << run.scenario << "  governor " << run.governor << ", plant " << run.plant << "\n";
  for (const std::string& w : run.warnings) out << "  WARNING: " << w << "\n";
  if (result.infeasible_start) out << "  INFEASIBLE START: " << result.failure << "\n";
  if (result.plant_failed) out << "  PLANT FAILED: " << result.failure << "\n";
  out << "  reference              reached  within 0.5 deg  settled\n";
  for (const ReferenceOutcome& o : result.references) {
    char line[160];
    std::snprintf(line, sizeof line, "  (%6.1f, %6.1f) deg   %-7s  %-14s  %s\n", o.target(0) * kDegPerRad, o.target(1) * kDegPerRad,
                  o.reached ? "yes" : "no", o.time_to_within < 0 ? "-" : (fixed(o.time_to_within, 2) + " s").c_str(),
                  o.time_to_settled < 0 ? "-" : (fixed(o.time_to_settled, 2) + " s").c_str());
    out << line;
  }
  out << "  peak |theta1| " << fixed(result.peak_theta1 * kDegPerRad, 2) << " deg, |theta2| " << fixed(result.peak_theta2 * kDegPerRad, 2)
      << " deg (limit " << fixed(run.limits.swing_limit * kDegPerRad, 2) << ")\n";
  auto limit_text = [&](int i) {
    return std::isfinite(run.limits.torque_max(i)) ? " (limit " + fixed(run.limits.torque_max(i), 1) + ")" : std::string();
  };
  out << "  peak |u3| " << fixed(result.peak_u3, 1) << " N m" << limit_text(0) << ", |u4| " << fixed(result.peak_u4, 1) << " N m"
      << limit_text(1) << "\n";
  if (run.limits.boxes.size() <= 12) {
    for (std::size_t b = 0; b < run.limits.boxes.size(); ++b)
      out << "  min clearance to " << run.limits.boxes[b].name << ": " << fixed(result.min_clearance[b], 3) << " m\n";
  } else if (!result.min_clearance.empty()) {  // a scanned site: hundreds of boxes, name the nearest
    const auto nearest = std::min_element(result.min_clearance.begin(), result.min_clearance.end()) - result.min_clearance.begin();
    out << "  min clearance to the " << run.limits.boxes.size() << " boxes: " << fixed(result.min_clearance[static_cast<std::size_t>(nearest)], 3)
        << " m (" << run.limits.boxes[static_cast<std::size_t>(nearest)].name << ")\n";
  }
  out << "  violations: " << result.violations.size();
  for (std::size_t i = 0; i < std::min<std::size_t>(result.violations.size(), 5); ++i) {
    const ViolationEvent& v = result.violations[i];
    out << (i == 0 ? " (" : ", ") << to_string(v.kind) << " " << v.name << " " << fixed(v.start, 2) << "-" << fixed(v.end, 2) << " s";
  }
  if (!result.violations.empty()) out << (result.violations.size() > 5 ? ", ...)" : ")");
  out << "\n";
  if (result.stalled_at >= 0.0) {
    const bool repelled = result.stalled_repelling >= 0;
    out << "  STALLED at t = " << fixed(result.stalled_at, 2) << " s, v = (" << fixed(result.stalled_applied(0) * kDegPerRad, 2) << ", "
        << fixed(result.stalled_applied(1) * kDegPerRad, 2) << ") deg, " << fixed(result.stalled_distance * kDegPerRad, 2) << " deg from r: held by "
        << (!run.stalled_gap.empty() ? "the " + run.stalled_gap + ": v waits at the gap's edge and the jump across keeps failing its check"
            : repelled               ? "the repulsion of " + run.stalled_repelling
                                     : "the one-step check (nothing repels; it refuses v's steps on " +
                                           (run.stalled_refused.empty() ? std::string("none") : run.stalled_refused) + ")")
        << " (safety margin set by " << run.stalled_constraint << ")\n";
  }
  int stepped = 0;
  for (const int n : result.governor_steps) stepped += n;
  if (stepped > 0) {
    int halved = 0;
    std::string depths;
    for (int k = 1; k <= kMaxStepHalvings; ++k) {
      halved += result.governor_steps[static_cast<std::size_t>(k)];
      depths += (k == 1 ? "" : " / ") + std::to_string(result.governor_steps[static_cast<std::size_t>(k)]);
    }
    out << "  governor steps: " << result.governor_steps[0] << " full, " << halved << " halved (" << depths << " after 1.."
        << kMaxStepHalvings << " halvings), " << result.governor_steps[kStepHeld] << " held\n";
  }
  if (result.governor_negative_margin_steps > 0)
    out << "  safety margin negative in " << result.governor_negative_margin_steps << " governor steps (longest "
        << fixed(result.governor_negative_margin_longest, 2)
        << (run.predictive_margin
                ? " s): the prediction from the state with v held broke a constraint, left v's side of the gap or ended outside a"
                  " level set, where the governor's argument does not hold\n"
                : " s): the state was outside a level set at v, where the governor's argument does not hold\n");
  if (!std::isnan(result.payload_at_rest)) {
    out << "  payload weighed at rest: " << fixed(result.payload_at_rest, 3) << " kg (" << fixed(result.payload_at_rest_min, 3) << " .. "
        << fixed(result.payload_at_rest_max, 3) << " over the run)";
    if (run.payload > 0.0) {
      out << ", told " << fixed(run.payload, 3) << " kg +- " << fixed(100.0 * run.payload_accuracy, 1) << " %";
      // The reading farthest from the told payload: the one that disagrees most.
      const double lo = result.payload_at_rest_min, hi = result.payload_at_rest_max;
      const double farthest = std::abs(hi / run.payload - 1.0) >= std::abs(lo / run.payload - 1.0) ? hi : lo;
      if (!payload_consistent(run, result))
        out << "\n  WARNING: the boom's torque at rest held " << fixed(farthest, 3) << " kg, "
            << fixed(100.0 * (farthest / run.payload - 1.0), 1)
            << " % from the payload the runtime was told, beyond its accuracy: the governor's certificate assumes the told payload"
               " (check the load cell, --payload, or wind on the load)";
    }
    out << "\n";
  }
  const auto& steps = result.governor_step_seconds;
  if (!steps.empty()) {
    const double worst = *std::max_element(steps.begin(), steps.end());
    out << "  governor step: median " << fixed(median(steps) * 1e6, 2) << " us, max " << fixed(worst * 1e6, 2) << " us";
    if (run.governor_period > 0.0) {
      out << " = " << fixed(100.0 * worst / run.governor_period, 1) << " % of its " << fixed(run.governor_period * 1e3, 1) << " ms period";
      const auto overruns = std::count_if(steps.begin(), steps.end(), [&](double s) { return s > run.governor_period; });
      if (overruns > 0)
        out << "\n  WARNING: " << overruns << " of " << steps.size()
            << " governor steps took longer than the period: on this machine the governor cannot keep its rate";
    }
    out << "\n";
  }
  return out.str();
}

std::string report_html(const RunDescription& run, const SimulationResult& result, const std::vector<std::string>& figures) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < result.references.size(); ++i) {
    const ReferenceOutcome& o = result.references[i];
    rows.push_back({std::to_string(i + 1), fixed(o.target(0) * kDegPerRad, 1) + ", " + fixed(o.target(1) * kDegPerRad, 1),
                    o.requested_at < 0 ? "-" : fixed(o.requested_at, 2), o.reached ? "yes" : "no",
                    o.time_to_within < 0 ? "-" : fixed(o.time_to_within, 2), o.time_to_settled < 0 ? "-" : fixed(o.time_to_settled, 2)});
  }
  std::vector<std::vector<std::string>> peaks{
      {"peak |theta1| [deg]", fixed(result.peak_theta1 * kDegPerRad, 2), fixed(run.limits.swing_limit * kDegPerRad, 2)},
      {"peak |theta2| [deg]", fixed(result.peak_theta2 * kDegPerRad, 2), fixed(run.limits.swing_limit * kDegPerRad, 2)},
      {"theta3 range [deg]", fixed(result.theta3_min * kDegPerRad, 1) + " .. " + fixed(result.theta3_max * kDegPerRad, 1),
       fixed(run.limits.theta3_min * kDegPerRad, 1) + " .. " + fixed(run.limits.theta3_max * kDegPerRad, 1)},
      {"peak |u3| [N m]", fixed(result.peak_u3, 1), std::isfinite(run.limits.torque_max(0)) ? fixed(run.limits.torque_max(0), 1) : "-"},
      {"peak |u4| [N m]", fixed(result.peak_u4, 1), std::isfinite(run.limits.torque_max(1)) ? fixed(run.limits.torque_max(1), 1) : "-"},
      {"violations", std::to_string(result.violations.size()), "0"}};
  for (std::size_t b = 0; b < run.limits.boxes.size(); ++b)
    peaks.push_back({"min clearance to " + run.limits.boxes[b].name + " [m]", fixed(result.min_clearance[b], 3), "> 0"});
  std::vector<std::vector<std::string>> violations;
  for (const ViolationEvent& v : result.violations)
    violations.push_back({to_string(v.kind), v.name, fixed(v.start, 3), fixed(v.end, 3), fixed(v.worst, 4)});
  std::vector<std::pair<std::string, std::string>> sections{
      {"References", html_table({"#", "target (theta3, theta4) [deg]", "requested at [s]", "reached", "within 0.5 deg after [s]", "settled after [s]"}, rows)},
      {"Limits", html_table({"quantity", "value", "limit"}, peaks)}};
  if (!violations.empty())
    sections.push_back({"Violations", html_table({"kind", "name", "from [s]", "to [s]", "worst [rad or m]"}, violations)});
  for (const std::string& f : figures) sections.push_back({f, "<img src=\"" + f + "\" style=\"max-width:100%\">"});
  return html_page(run.site + " / " + run.scenario + " - governor " + run.governor + ", plant " + run.plant, sections);
}

}  // namespace boomgov::report
