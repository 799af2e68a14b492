// boomgov design: the inner loop of a site before it is compiled. Designs the LQR, then sweeps
// the closed loop linearised at every theta3v of the pitch range (1 deg steps) with the fixed K
// and with K recomputed by LQR at theta3v (docs/model.md, "Closed loop over the pitch range").
// The analysis is the design library's (boomgov/compiler/loop_sweep.hpp); this file formats it.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/loop_sweep.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/report/plot.hpp"
#include "boomgov/compiler/lqr.hpp"
#include "commands.hpp"
#include "output_directory.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov::cli {
namespace {

struct DesignOptions {
  std::string site;
  std::string output = "out/design";
};

// printf of one number, never "-0.0000": a value that rounds to zero prints without its sign.
std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  if (v < 0.0) {
    std::string digits(buf);
    if (digits.find_first_of("123456789") == std::string::npos) std::snprintf(buf, sizeof buf, format, 0.0);
  }
  return buf;
}

// An angle [rad] in degrees: whole degrees without decimals (the sweep's grid), others with two.
std::string degrees(double theta) {
  const double deg = theta / kDeg;
  return std::abs(deg - std::round(deg)) < 1e-9 ? fmt("%.0f", deg) : fmt("%.2f", deg);
}

std::string eigenvalue_text(std::complex<double> z) {
  if (!std::isfinite(z.real())) return "-";
  if (z.imag() < 1e-12) return fmt("%.4f", z.real());
  return fmt("%.4f", z.real()) + " +/- " + fmt("%.4f", z.imag()) + "i";
}

nlohmann::json loop_json(const SlowestMode& c) {
  nlohmann::json j;
  j["status"] = c.status == LoopStatus::no_lqr ? "no_lqr" : to_string(c.status);
  j["stable"] = c.stable();
  if (c.status == LoopStatus::no_lqr) {
    j["max_real_part"] = nullptr;
    j["slowest_eigenvalue"] = nullptr;
    j["damping_ratio"] = nullptr;
    j["message"] = c.message;
  } else {
    j["max_real_part"] = c.max_real();
    j["slowest_eigenvalue"] = {c.slowest.real(), c.slowest.imag()};
    j["damping_ratio"] = c.damping();
  }
  return j;
}

std::string ranges_text(const std::vector<std::pair<double, double>>& ranges) {
  if (ranges.empty()) return "nowhere";
  std::string s;
  for (const auto& [lo, hi] : ranges) s += (s.empty() ? "" : ", ") + degrees(lo) + " .. " + degrees(hi) + " deg";
  return s;
}

// Both panels share the x axis and the colours; the legend sits in the first one, above the data.
std::string plot_svg(const Site& site, const std::vector<SweepPoint>& sweep, double design_pitch) {
  using report::Panel;
  const bool with_table = !sweep.empty() && sweep.front().table.has_value();
  using Value = double (*)(const SlowestMode&);
  auto add_series = [&](Panel& panel, Value value) {
    // Drawn bottom to top: the table (dashed) only shows where it departs from the pointwise LQR.
    if (with_table) {
      panel.series.push_back(report::Series{"schedule table (interpolated)", {}, {}, {"#2ca02c", 1.5, "5 3", 1.0}});
      for (const SweepPoint& p : sweep) panel.series.back().y.push_back(value(*p.table));
    }
    panel.series.push_back(report::Series{"K by LQR at theta3v", {}, {}, {"#1f77b4", 1.5, "", 1.0}});
    for (const SweepPoint& p : sweep) panel.series.back().y.push_back(value(p.scheduled));  // NaN: no LQR
    panel.series.push_back(report::Series{"fixed K (design point)", {}, {}, {"#d62728", 1.5, "", 1.0}});
    for (const SweepPoint& p : sweep) panel.series.back().y.push_back(value(p.fixed));
    double lo = 0.0, hi = 0.0;
    for (report::Series& s : panel.series) {
      for (const SweepPoint& p : sweep) s.x.push_back(p.theta3 / kDeg);
      for (const double y : s.y)
        if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
    }
    panel.hlines.push_back({0.0, {"#000000", 1.0, "", 1.0}, ""});
    panel.vlines.push_back({90.0, {"#7f7f7f", 1.0, "2 3", 1.0}, "boom horizontal (90 deg)"});
    panel.vlines.push_back({design_pitch / kDeg, {"#9467bd", 1.0, "6 3", 1.0}, "design point"});
    return std::pair{lo, hi};
  };

  Panel real_part;
  real_part.title = "Slowest closed-loop eigenvalue of A(theta3v) - B(theta3v) K";
  real_part.x_label = "theta3v [deg]";
  real_part.y_label = "max Re lambda [1/s]";
  const auto [lo, hi] = add_series(real_part, [](const SlowestMode& c) { return c.max_real(); });
  const double span = std::max(hi - lo, 1e-3);
  real_part.y_range = std::pair{lo - 0.05 * span, hi + 0.8 * span};  // head room for the legend

  Panel damping;
  damping.title = "Damping ratio of the slowest mode, zeta = -Re lambda / |lambda|";
  damping.x_label = real_part.x_label;
  damping.y_label = "zeta [-]";
  damping.legend = false;
  add_series(damping, [](const SlowestMode& c) { return c.damping(); });

  report::Figure figure;
  figure.title = "boomgov design " + site.name + ": closed loop linearised at the equilibrium theta3v";
  figure.panels = {real_part, damping};
  return report::render_svg(figure);
}

void design(const DesignOptions& options) {
  check_outputs({options.site}, {}, {{"-o", options.output}});
  const Site site = load_site(options.site);
  const Controller controller = design_controller(site);  // throws InputError when the LQR fails
  const CraneModel& model = controller.model;
  const Matrix28& K = controller.gain;
  const bool given_gain = site.controller.gain.has_value();
  const double design_pitch = site.controller.design_pitch;
  std::optional<double> residual;
  if (!given_gain) residual = design_lqr(model, design_pitch, site.controller.weights).relative_residual;

  // The interpolated table the controller uses when gain scheduling is on (site settings).
  GainSchedule table = controller.schedule;
  std::string table_error;
  if (table.empty() &&
      !design_gain_schedule(model, site.controller.weights, site.limits.pitch_min, site.limits.pitch_max,
                            site.controller.schedule_points, site.controller.schedule_exclusion, table, table_error))
    table = {};

  const LoopSweep analysis = sweep_closed_loop(model, K, site.controller.weights, table, site.limits.pitch_min, site.limits.pitch_max);
  const std::vector<SweepPoint>& sweep = analysis.points;
  const std::optional<FineCheck>& table_fine = analysis.table_fine;
  const std::vector<double>& boundaries = analysis.fixed_boundaries;  // where the fixed K's stability changes
  const auto fixed_ranges = stable_ranges(sweep, SweepGain::fixed);
  const auto scheduled_ranges = stable_ranges(sweep, SweepGain::scheduled);
  const SweepPoint* weakest_fixed = weakest_damped(sweep, SweepGain::fixed);
  const SweepPoint* weakest_scheduled = weakest_damped(sweep, SweepGain::scheduled);
  const SlowestMode at_design = slowest_mode(model, design_pitch, K);
  const std::vector<std::complex<double>> at_design_eigenvalues = closed_loop_eigenvalues(model, design_pitch, K);

  // ---- design.json (SI units: rad, 1/s)
  nlohmann::json j;
  j["format"] = "boomgov-design/1";
  j["site"] = site.name;
  j["site_file"] = site.path;
  j["site_hash"] = site.content_hash;
  j["design_kinematics"] = site.design_kinematics == PlantModel::paper ? "paper" : "exact";
  j["design_pitch"] = design_pitch;
  j["gain_source"] = given_gain ? "site" : "lqr";
  j["K"] = nlohmann::json::array();
  for (int r = 0; r < 2; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 8; ++c) row.push_back(K(r, c));
    j["K"].push_back(row);
  }
  j["riccati_relative_residual"] = residual ? nlohmann::json(*residual) : nlohmann::json(nullptr);
  j["weights"] = {{"state", std::vector<double>(site.controller.weights.state.data(), site.controller.weights.state.data() + 8)},
                  {"input", std::vector<double>(site.controller.weights.input.data(), site.controller.weights.input.data() + 2)}};
  nlohmann::json design_eigenvalues = nlohmann::json::array();
  for (const std::complex<double> z : at_design_eigenvalues) design_eigenvalues.push_back({z.real(), z.imag()});
  j["design_point_eigenvalues"] = design_eigenvalues;
  j["marginal_tolerance"] = kMarginalRealPart;
  nlohmann::json points = nlohmann::json::array();
  for (const SweepPoint& p : sweep) {
    nlohmann::json e;
    e["theta3v"] = p.theta3;
    e["fixed"] = loop_json(p.fixed);
    e["scheduled"] = loop_json(p.scheduled);
    if (p.table) e["schedule_table"] = loop_json(*p.table);
    points.push_back(e);
  }
  j["sweep"] = points;
  auto ranges_json = [](const std::vector<std::pair<double, double>>& ranges) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& [lo, hi] : ranges) a.push_back({lo, hi});
    return a;
  };
  j["fixed_stable_ranges"] = ranges_json(fixed_ranges);
  j["fixed_stability_boundaries"] = boundaries;
  j["scheduled_stable_ranges"] = ranges_json(scheduled_ranges);
  j["fixed_weakest_damped"] = weakest_fixed ? loop_json(weakest_fixed->fixed) : nlohmann::json(nullptr);
  if (weakest_fixed) j["fixed_weakest_damped"]["theta3v"] = weakest_fixed->theta3;
  j["scheduled_weakest_damped"] = weakest_scheduled ? loop_json(weakest_scheduled->scheduled) : nlohmann::json(nullptr);
  if (weakest_scheduled) j["scheduled_weakest_damped"]["theta3v"] = weakest_scheduled->theta3;
  if (table.empty()) {
    j["schedule_table"] = {{"error", table_error}};
  } else {
    j["schedule_table"] = {{"theta3v", table.theta3},
                           {"points", site.controller.schedule_points},
                           {"exclusion", site.controller.schedule_exclusion},
                           {"fine_step", kFineStep},
                           {"fine_unstable_ranges", ranges_json(table_fine->unstable)},
                           {"fine_worst_theta3v", table_fine->worst_theta3},
                           {"fine_worst_max_real_part", table_fine->worst_max_real}};
  }

  // What the compiler certifies for the site's own inner loop (loop_certificate.hpp).
  const LoopCertificate certificate = certify_loop(controller, site.limits.pitch_min, pitch_ceiling(site),
                                                   control_period(site), site.compiler.stability_margin);
  std::vector<std::pair<double, double>> certified;
  for (const PitchInterval& i : certificate.certified) certified.emplace_back(i.lo, i.hi);
  j["compiler_gain"] = controller.schedule.empty() ? "fixed" : "scheduled";
  j["certified_pitch"] = ranges_json(certified);
  j["stability_margin"] = site.compiler.stability_margin;

  const std::string svg = plot_svg(site, sweep, design_pitch);
  const std::string json_text = j.dump(2) + "\n";

  // ---- terminal (degrees)
  std::ostringstream out;
  out << "boomgov design " << site.name << " (" << site.path << ")\n";
  out << "  design point theta3v = " << fmt("%.2f", design_pitch / kDeg) << " deg (" << fmt("%.6f", design_pitch)
      << " rad), " << j["design_kinematics"].get<std::string>() << " kinematics\n";
  if (given_gain) {
    out << "  K given by the site (controller.gain): no Riccati equation solved\n";
  } else {
    out << "  K = LQR at the design point, Riccati relative residual " << fmt("%.2e", *residual) << "\n";
  }
  out << "             theta1     theta2     theta3     theta4    dtheta1    dtheta2    dtheta3    dtheta4\n";
  for (int r = 0; r < 2; ++r) {
    out << (r == 0 ? "    u3 " : "    u4 ");
    for (int c = 0; c < 8; ++c) out << fmt("%11.4f", K(r, c));
    out << "\n";
  }
  out << "  closed-loop eigenvalues at the design point:";
  for (const std::complex<double> z : at_design_eigenvalues) {
    if (z.imag() < -1e-12) continue;
    out << " " << eigenvalue_text(z);
  }
  out << "\n  slowest mode there: max Re " << fmt("%.4f", at_design.max_real()) << " 1/s, zeta "
      << fmt("%.4f", at_design.damping()) << "\n\n";

  out << "  closed loop linearised at theta3v (slowest mode: max Re lambda [1/s], damping ratio zeta)\n";
  out << "  theta3v |  fixed K (design point)     |  K by LQR at theta3v\n";
  out << "    [deg] |   max Re     zeta  status    |   max Re     zeta  status\n";
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const SweepPoint& p = sweep[i];
    const double deg = p.theta3 / kDeg;
    const bool every_five = std::abs(deg / 5.0 - std::round(deg / 5.0)) < 1e-9;
    auto changes = [&](SweepGain gain) {
      return (i > 0 && mode(sweep[i - 1], gain).status != mode(p, gain).status) ||
             (i + 1 < sweep.size() && mode(sweep[i + 1], gain).status != mode(p, gain).status);
    };
    const bool boundary = changes(SweepGain::fixed) || changes(SweepGain::scheduled);
    if (!(every_five || boundary || i == 0 || i + 1 == sweep.size())) continue;
    auto cell = [](const SlowestMode& c) {
      std::string status = to_string(c.status);
      status.resize(9, ' ');
      if (c.status == LoopStatus::no_lqr) return std::string("        -        -  ") + status;
      return fmt("%9.4f", c.max_real()) + fmt("%9.4f", c.damping()) + "  " + status;
    };
    std::string row = "  " + fmt("%7.1f", deg) + " |" + cell(p.fixed) + " |" + cell(p.scheduled) + (boundary ? " <" : "");
    row.erase(row.find_last_not_of(' ') + 1);
    out << row << "\n";
  }
  out << "  (< marks a change of status; marginal: |max Re| <= " << fmt("%.0e", kMarginalRealPart) << " 1/s)\n\n";

  out << "  fixed K stable for theta3v in " << ranges_text(fixed_ranges) << " (1 deg grid)\n";
  for (const double b : boundaries)
    out << "    stability changes at theta3v = " << fmt("%.4f", b / kDeg) << " deg (bisection)\n";
  if (weakest_fixed)
    out << "    weakest damped stable point: " << degrees(weakest_fixed->theta3) << " deg, zeta "
        << fmt("%.4f", weakest_fixed->fixed.damping()) << ", lambda " << eigenvalue_text(weakest_fixed->fixed.slowest)
        << "\n";
  out << "  K by LQR at theta3v stable for theta3v in " << ranges_text(scheduled_ranges) << "\n";
  for (const SweepPoint& p : sweep)
    if (p.scheduled.status == LoopStatus::no_lqr)
      out << "    " << degrees(p.theta3) << " deg: no stabilising LQR (" << p.scheduled.message << ")\n";
  if (weakest_scheduled)
    out << "    weakest damped stable point: " << degrees(weakest_scheduled->theta3) << " deg, zeta "
        << fmt("%.4f", weakest_scheduled->scheduled.damping()) << ", lambda "
        << eigenvalue_text(weakest_scheduled->scheduled.slowest) << "\n";
  if (!table.empty()) {
    const auto table_ranges =
        stable_ranges(sweep, SweepGain::table);
    out << "  schedule table (" << table.theta3.size() << " points, none within "
        << fmt("%.1f", site.controller.schedule_exclusion / kDeg) << " deg of 90 deg, interpolated) stable for "
        << ranges_text(table_ranges) << " (1 deg grid)\n";
    out << "    at " << fmt("%.2f", kFineStep / kDeg) << " deg steps: ";
    if (table_fine->unstable.empty()) {
      out << "never unstable";
    } else {
      out << "unstable on";
      for (const auto& [lo, hi] : table_fine->unstable)
        out << " " << fmt("%.2f", lo / kDeg) << " .. " << fmt("%.2f", hi / kDeg) << " deg";
    }
    out << "; largest max Re " << fmt("%.2e", table_fine->worst_max_real) << " 1/s at "
        << fmt("%.2f", table_fine->worst_theta3 / kDeg) << " deg (marginal points left out)\n";
  } else {
    out << "  schedule table: " << table_error << "\n";
  }

  // What the compiler certifies for the site's own inner loop (the gain it will use, sampled at
  // the control period): the one test the governor relies on (docs/erg.md).
  out << "  the compiler's gain (" << (controller.schedule.empty() ? "fixed K" : "scheduled K") << ", sampled every "
      << fmt("%g", control_period(site)) << " s) is certified to decay at >= " << fmt("%g", site.compiler.stability_margin)
      << " 1/s for theta3v in " << ranges_text(certified) << " (up to " << degrees(pitch_ceiling(site)) << " deg, the ground)\n";
  if (certificate.sampling_fails)
    out << "    the sampled loop fails at " << fmt("%.2f", certificate.sampling_worst_theta3v / kDeg) << " deg (rate "
        << fmt("%.3g", certificate.sampling_worst_rate) << " 1/s): simulation.control_period is too long\n";
  // The pitches the site's scenarios start at and ask for.
  for (const Scenario& s : site.scenarios) {
    std::vector<std::pair<std::string, double>> pitches{{"start", s.initial_state(2)}};
    for (std::size_t r = 0; r < s.references.size(); ++r)
      pitches.emplace_back("reference " + std::to_string(r + 1), s.references[r].target(0));
    out << "  scenario " << s.name << ":\n";
    for (const auto& [what, theta3] : pitches) {
      const SlowestMode f = slowest_mode(model, theta3, K);
      out << "    " << what << " at " << fmt("%.1f", theta3 / kDeg) << " deg: fixed K " << to_string(f.status)
          << ", max Re " << fmt("%.4f", f.max_real()) << " 1/s, zeta " << fmt("%.4f", f.damping()) << "\n";
    }
  }

  write_directory(options.output, {{"design.json", json_text}, {"closed_loop.svg", svg}});
  out << "  wrote " << options.output << "/{design.json, closed_loop.svg}\n";
  std::cout << out.str();
}

}  // namespace

void add_design_command(CLI::App& app) {
  auto options = std::make_shared<DesignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design", "Design the site's LQR and sweep its closed loop over the pitch range (fixed K vs gain schedule)");
  cmd->add_option("site", options->site, "Site description (.yaml)")->required();
  cmd->add_option("-o,--output", options->output, "Output directory")->capture_default_str();
  cmd->callback([options] { design(*options); });
}

}  // namespace boomgov::cli
