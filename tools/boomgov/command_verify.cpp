// boomgov verify: replay a trajectory.csv against the original boxes or an octree's voxels.
#include <filesystem>
#include <iostream>
#include <memory>

#include "boomgov/verify/verify_files.hpp"
#include "commands.hpp"
#include "output_directory.hpp"

namespace boomgov::cli {
namespace {

struct VerifyOptions {
  std::string trajectory;
  std::string site;
  std::string octomap;
  std::string output;
  bool output_given = false;
};

void run_verify(const VerifyOptions& o) {
  const bool to_file = o.output.size() > 5 && o.output.substr(o.output.size() - 5) == ".json";
  const std::string report_path = to_file || o.output.empty() ? o.output : (std::filesystem::path(o.output) / "verify.json").string();
  if (o.output_given) check_outputs({o.trajectory, o.site, o.octomap}, {{"-o", report_path}});
  const verify::Report report = verify::verify_files(o.trajectory, o.site, o.octomap);
  if (o.output_given) write_files({{report_path, verify::report_json(report)}});
  std::cout << verify::summary_line(report) << "\n";
  if (!report.clear()) throw ExitStatus{kExitIntrusion};
  if (!report.certified()) throw ExitStatus{kExitNotCertified};
}

}  // namespace

void add_verify_command(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand("verify", "Replay a trajectory.csv and measure the load, rope, boom, ballast arm and hook block against the original geometry (exit 3 on intrusion)");
  cmd->add_option("trajectory", o->trajectory, "trajectory.csv written by 'boomgov run'")->required();
  cmd->add_option("--site", o->site, "Site file: its crane, load radius and ground; its boxes unless --octomap is given")->required();
  cmd->add_option("--octomap", o->octomap, "Measure against this octree's occupied voxels instead of the site's boxes (.bt/.ot)");
  cmd->add_option("-o,--output", o->output, "JSON report: a FILE.json, or a directory to write verify.json in");
  cmd->callback([o, cmd] {
    o->output_given = cmd->get_option("-o")->count() > 0;
    run_verify(*o);
  });
}

}  // namespace boomgov::cli
