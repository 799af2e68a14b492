// boomgov run: simulate a scenario of a site on the nonlinear crane, governed or not.
#include <iostream>
#include <memory>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/report/run_report.hpp"
#include "commands.hpp"
#include "output_directory.hpp"

namespace boomgov::cli {
namespace {

struct RunOptions {
  std::string input;
  std::string scenario = "paper";
  std::string governor = "none";
  std::string plant = "exact";
  std::string output = "out/run";
  bool gain_schedule = false;
};

void run(const RunOptions& options) {
  Site site = load_site(options.input);
  if (options.gain_schedule) site.controller.gain_schedule = true;
  const Scenario* scenario = site.find_scenario(options.scenario);
  if (scenario == nullptr) {
    std::string names;
    for (const Scenario& s : site.scenarios) names += (names.empty() ? "" : ", ") + s.name;
    throw InputError(site.path + ": scenarios: no scenario named '" + options.scenario + "' (have: " + names + ")");
  }
  const PlantModel plant_kinematics = options.plant == "paper" ? PlantModel::paper : PlantModel::exact;
  if (options.governor != "none") throw InputError("--governor: '" + options.governor + "' needs a compiled artifact (not built yet)");
  const Controller controller = design_controller(site);
  const SafetyLimits limits = safety_limits(site);
  const SimulationResult result =
      simulate(crane_model(site, plant_kinematics), controller, *scenario, limits, site.simulation, nullptr);

  const report::RunDescription description{site.name, scenario->name, options.governor, options.plant, limits,
                                           scenario->duration};
  write_files(options.output, {{"trajectory.csv", report::trajectory_csv(result)},
                               {"summary.json", report::summary_json(description, result)},
                               {"time_series.svg", report::time_series_svg(description, result)},
                               {"operational_space.svg", report::operational_space_svg(description, result)}});
  std::cout << report::terminal_table(description, result) << "  wrote " << options.output
            << "/{trajectory.csv, summary.json, time_series.svg, operational_space.svg}\n";
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Simulate a site's scenario on the nonlinear crane and write the report");
  cmd->add_option("site", options->input, "Site description (YAML)")->required();
  cmd->add_option("--scenario", options->scenario, "Scenario name")->capture_default_str();
  cmd->add_option("--governor", options->governor, "Reference governor")->check(CLI::IsMember({"none", "erg"}))->capture_default_str();
  cmd->add_option("--plant", options->plant, "Plant kinematics: exact pendulum or the paper's small-swing model")
      ->check(CLI::IsMember({"exact", "paper"}))->capture_default_str();
  cmd->add_flag("--gain-schedule", options->gain_schedule, "Recompute K by LQR at the applied reference (table over theta3)");
  cmd->add_option("-o,--output", options->output, "Output directory")->capture_default_str();
  cmd->callback([options] { run(*options); });
}

}  // namespace boomgov::cli
