// boomgov compile: a site description in, the certified constraint artifact and its SVG out.
#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/report/embedding_view.hpp"
#include "boomgov/simulation/compiled_site.hpp"
#include "commands.hpp"
#include "output_directory.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov::cli {
namespace {

struct CompileOptions {
  std::string site;
  std::string output;
  std::string svg;
  std::string sign;  // secret key file
  bool quiet = false;
};

void print_report(const Artifact& a, const CompileReport& report) {
  std::printf("%s: %zu obstacles -> %zu convex polygons, %zu half-planes + %zu linear constraints\n", a.site_name.c_str(),
              a.obstacles.size(), a.polygons.size(), a.edges.size(), a.constraints.size());
  std::printf("  swing margin %.4f m horizontal, %.4f m rise; image columns %.3f deg\n", a.swing_margin_horizontal,
              a.swing_margin_vertical, report.column_width * kDegPerRad);
  std::printf("  obstacle              pieces  polygon/image area  max excess [deg]\n");
  for (const ObstacleRecord& o : a.obstacles) {
    std::size_t pieces = 0;
    for (const PolygonConstraint& p : a.polygons)
      for (const std::string& n : p.obstacles) pieces += p.family == ImageFamily::load && n == o.box.name;
    if (o.dropped) {
      std::printf("  %-20s  no load image (out of the load's reach)\n", o.box.name.c_str());
      continue;
    }
    std::printf("  %-20s  %6zu  %18.3f  %16.3f\n", o.box.name.c_str(), pieces,
                o.image_area > 0 ? o.polygon_area / o.image_area : 0.0, o.max_excess * kDegPerRad);
  }
  // The bodies' images (docs/compiler.md s.1b), one row per obstacle a body reaches.
  for (const BodyImageRecord& b : a.body_images_list) {
    std::size_t pieces = 0;
    for (const PolygonConstraint& p : a.polygons)
      for (const std::string& n : p.obstacles) pieces += p.family == b.family && n == b.obstacle;
    const std::string label = b.obstacle + " (" + to_string(b.family) + ")";
    std::printf("  %-20s  %6zu  %18.3f  %16.3f\n", label.c_str(), pieces, b.image_area > 0 ? b.polygon_area / b.image_area : 0.0,
                b.max_excess * kDegPerRad);
  }
  double lo = 1e9, hi = -1e9;
  for (const auto* list : {&a.constraints, &a.edges})
    for (const LinearConstraint& c : *list) {
      lo = std::min(lo, c.certified_pitch[1]);
      hi = std::max(hi, c.certified_pitch[0]);
    }
  std::printf("  Lyapunov: %d max-det solves (%s), decay rate %.3f 1/s, worst LMI eigenvalue %.2e, worst gap %.1e\n",
              report.max_det_solves, report.decoupled ? "decoupled blocks, block scaling" : "full 8x8", a.decay_rate,
              report.worst_lyapunov_eigenvalue, report.worst_duality_gap);
  if (a.lyapunov_tables.empty()) {
    std::printf("  every P certifies applied pitch within [%.0f, %.0f] deg (design point %.0f deg)\n", hi * kDegPerRad, lo * kDegPerRad,
                a.design_pitch * kDegPerRad);
  }
  for (std::size_t k = 0; k < a.lyapunov_tables.size(); ++k) {
    const LyapunovTable& table = a.lyapunov_tables[k];
    // The nodes' certified intervals, merged: what the margin's P certify (docs/erg.md).
    std::vector<std::array<double, 2>> merged;
    for (const LyapunovNode& n : table.nodes) {
      if (!merged.empty() && n.certified[0] <= merged.back()[1]) merged.back()[1] = std::max(merged.back()[1], n.certified[1]);
      else merged.push_back(n.certified);
    }
    if (k == 0)
      std::printf("  Lyapunov sets per load case (%s, %zu shapes; each designed and certified on the case's loops, true payloads as listed):\n",
                  to_string(a.lyapunov_scheme), table.keys.size());
    std::string payloads;
    for (const double m : a.load_case_loop_payloads(k)) payloads += (payloads.empty() ? "" : ", ") + number_text(m, "%.4g");
    std::printf("    %s kg: %zu node%s, certified for applied pitch in", payloads.c_str(), table.nodes.size(), table.nodes.size() == 1 ? "" : "s");
    for (std::size_t i = 0; i < merged.size(); ++i) std::printf("%s [%.2f, %.2f]", i ? "," : "", merged[i][0] * kDegPerRad, merged[i][1] * kDegPerRad);
    if (a.lyapunov_scheme == LyapunovScheme::design_pitch) std::printf(" deg, serving every pitch (the paper's scheme)\n");
    else std::printf(" deg; %zu uncertified range(s)\n", table.uncertified.size());
  }
  for (const LoadCase& c : a.load_cases) {
    std::printf("  inner loop (%s K) certified to decay at >= %g 1/s for applied pitch in", c.gain_schedule.empty() ? "fixed" : "scheduled",
                a.stability_margin);
    for (std::size_t i = 0; i < c.certified_pitch.size(); ++i)
      std::printf("%s [%.2f, %.2f]", i ? "," : "", c.certified_pitch[i][0] * kDegPerRad, c.certified_pitch[i][1] * kDegPerRad);
    std::printf(" deg");
    if (a.load_cases.size() > 1 || a.payload_accuracy > 0.0)
      std::printf(" (payload measured %.4g .. %.4g kg to +-%g %%)", c.payload[0], c.payload[1], a.payload_accuracy * 100.0);
    std::printf("\n");
  }
  if (a.uncertainty.declared() || a.payload_accuracy > 0.0) {
    const ConstraintTightening& t = a.tightening;
    std::string torque;
    if (t.torque_u3 > 0.0 || t.torque_u4 > 0.0)
      torque = ", torque -" + number_text(t.torque_u3, "%.2f") + " / -" + number_text(t.torque_u4, "%.2f") + " N m (u3 / u4)";
    const char* what = !a.uncertainty.declared() ? "the payload's accuracy"
                       : a.payload_accuracy > 0.0    ? "the declared uncertainty and the payload's accuracy"
                                                     : "the declared uncertainty";
    std::printf("  tightened for %s: swing -%.2f deg, pitch -%.2f deg each end, yaw -%.2f deg each end, load radius +%.3f m, body clearance +%.3f m%s%s\n",
                what, t.swing * kDegPerRad, t.pitch * kDegPerRad,
                t.yaw * kDegPerRad, t.load_radius, t.body_clearance, torque.c_str(),
                t.stability_margin > 0.0 ? (", stability margin raised to " + number_text(t.stability_margin, "%.3g") + " 1/s").c_str() : "");
  }
  std::printf("  time %.0f ms (embedding %.0f, Lyapunov %.0f, certify %.0f%s)\n", report.seconds_total * 1e3,
              report.seconds_embedding * 1e3, report.seconds_lyapunov * 1e3, report.seconds_certify * 1e3,
              a.lyapunov_tables.empty() ? "" : (", Lyapunov sets " + number_text(report.seconds_pitch_table * 1e3, "%.0f")).c_str());
}

void compile(const CompileOptions& options) {
  SecretKey key{};
  std::string error;
  if (!options.sign.empty() && !read_secret_key(options.sign, key, error)) throw InputError(error);  // before the work
  const Site site = load_site(options.site);
  std::vector<OutputPath> outputs{{"-o", options.output}};
  if (!options.svg.empty()) outputs.push_back({"--svg", options.svg});
  check_outputs({options.site, site.scan ? site.scan->resolved_path : ""}, outputs);
  CompileReport report;
  const bool show_progress = !options.quiet && site.obstacles.size() >= 20;
  const CompiledSite compiled = compile_site(site, report, [&](const std::string& stage, std::size_t done, std::size_t total) {
    if (show_progress) std::fprintf(stderr, "\r  %s %zu/%zu", stage.c_str(), done, total);
  });
  if (show_progress) std::fprintf(stderr, "\n");
  for (const std::string& w : report.warnings) std::cerr << "boomgov: warning: " << w << "\n";
  std::vector<std::pair<std::string, std::string>> files{{options.output, serialize_compiled_site(compiled, options.sign.empty() ? nullptr : &key)}};
  if (!options.svg.empty()) files.push_back({options.svg, report::render_embedding_svg(report::embedding_view(compiled.artifact, compiled.scenarios))});
  write_files(files);
  if (!options.quiet) print_report(compiled.artifact, report);
  std::cout << "  wrote " << options.output << (options.sign.empty() ? "" : " (signed, ed25519)")
            << (options.svg.empty() ? "" : " and " + options.svg) << "\n";
}

}  // namespace

void add_compile_command(CLI::App& app) {
  auto options = std::make_shared<CompileOptions>();
  CLI::App* cmd = app.add_subcommand("compile", "Compile a site description into a certified constraint artifact");
  cmd->add_option("site", options->site, "Site description (YAML)")->required();
  cmd->add_option("-o,--output", options->output, "Artifact file to write (JSON)")->required();
  cmd->add_option("--svg", options->svg, "Also write the tangent embedding picture (SVG)");
  cmd->add_option("--sign", options->sign, "Secret key file (boomgov keygen): sign the artifact with ed25519");
  cmd->add_flag("-q,--quiet", options->quiet, "Print only warnings and errors");
  cmd->callback([options] { compile(*options); });
}

}  // namespace boomgov::cli
