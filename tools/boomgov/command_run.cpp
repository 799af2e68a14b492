// boomgov run: simulate a scenario on the nonlinear crane, governed by the ERG or not.
#include <iostream>
#include <memory>
#include <optional>

#include "artifact_source.hpp"
#include "boomgov/compiler/site.hpp"
#include "boomgov/compiler/input_error.hpp"
#include "boomgov/report/embedding_view.hpp"
#include "boomgov/report/run_report.hpp"
#include "boomgov/planner/plan_report.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/planned_path_governors.hpp"
#include "commands.hpp"
#include "output_directory.hpp"

namespace boomgov::cli {
namespace {

struct RunOptions {
  std::string input;
  InputOptions source;
  std::string scenario = "paper";
  std::string governor = "erg";
  std::string plant = "exact";
  std::string output = "out/run";
  bool gain_schedule = false;
  std::optional<double> payload;           // [kg]
  std::optional<double> payload_accuracy;  // [%]
  std::string assist_planner = "rrtstar";
  unsigned assist_seed = 1;
};

void run(const RunOptions& options) {
  check_outputs({options.input, options.source.site}, {}, {{"-o", options.output}});
  const LoadedInput loaded = load_input(options.input, options.source);
  const Artifact& artifact = loaded.site.artifact;
  for (const std::string& w : loaded.report.warnings) std::cerr << "boomgov: warning: " << w << "\n";
  const Scenario* scenario = &find_scenario(loaded.site, options.scenario, options.input);
  // The payload lifted (--payload, else the scenario's, else the nominal one): the plant carries
  // it and the runtime is told it, with the accuracy the operator states (docs/erg.md, "Payload").
  const double payload = options.payload.value_or(scenario->payload > 0.0 ? scenario->payload : artifact.crane.payload_mass);
  const double accuracy = options.payload_accuracy.value_or(0.0) / 100.0;
  if (const PayloadStatus status = artifact.check_payload(payload, accuracy); status != PayloadStatus::ok)
    throw InputError(options.input + ": " +
                     (status == PayloadStatus::accuracy_worse ? std::string("--payload-accuracy")
                      : options.payload                       ? std::string("--payload")
                                                              : "scenarios (" + scenario->name + ").payload") +
                     ": " + artifact.payload_problem(payload, accuracy));
  Controller controller = artifact.controller(payload);
  // The gain is the compiler's choice: a schedule made here would run a loop whose certified
  // pitch range and sampled stability nobody checked (issue 11's red team: a fixed-K artifact at
  // 26 ms run with --gain-schedule diverged). So the flag only asserts that there is a schedule.
  if (options.gain_schedule && controller.schedule.empty())
    throw InputError(options.input + ": --gain-schedule: the artifact has a fixed K; compile the site with a schedule "
                     "(controller.gain_schedule, the default wherever the fixed K does not certify the pitch range)");
  const PlantModel plant_kinematics = options.plant == "paper" ? PlantModel::paper : PlantModel::exact;
  CraneModel plant{artifact.crane, plant_kinematics};
  plant.parameters.payload_mass = payload;
  std::optional<ExplicitReferenceGovernor> erg;
  std::optional<AssistedGovernor> assisted;
  std::vector<report::JointSpacePath> paths;
  if (options.governor == "erg" && erg.emplace(artifact).set_payload(payload, accuracy) != PayloadStatus::ok)
    throw std::logic_error("payload refused after its check");
  if (options.governor == "assisted") {
    // The path is planned once, before the run (offline), with the assist defaults.
    planner::AssistOptions assist = planner::default_assist(artifact);
    planner::parse_planner(options.assist_planner, assist.plan.planner);
    assist.plan.seed = options.assist_seed;
    const planner::ScenarioPlan plan = planner::plan_scenario(artifact, *scenario, assist.plan);
    std::cout << "assist path (" << planner::ompl_planner_name(assist.plan.planner) << ", seed " << assist.plan.seed << "):\n"
              << planner::plan_summary(plan, nullptr);
    if (!plan.solved) throw std::runtime_error(options.input + ": no assist path found: " + plan.error);
    if (assisted.emplace(artifact, planner::planned_legs(plan), assist.lookahead).set_payload(payload, accuracy) != PayloadStatus::ok)
      throw std::logic_error("payload refused after its check");
    for (std::size_t i = 0; i < plan.legs.size(); ++i)
      paths.push_back({"assist path, leg " + std::to_string(i + 1), plan.legs[i].waypoints, "#1f9e89", "2 3"});
  }
  ReferenceGovernor* governor = erg ? static_cast<ReferenceGovernor*>(&*erg) : assisted ? &*assisted : nullptr;
  const SimulationResult result = simulate(plant, controller, *scenario, artifact.limits, loaded.site.simulation, governor);

  // Nothing was run, so nothing is written (no report of a run that did not happen).
  if (result.infeasible_start)
    throw InputError(options.input + ": scenarios (" + scenario->name + ").initial_state: " + result.failure + ": nothing was run");
  report::RunDescription description{artifact.site_name, scenario->name, options.governor, options.plant, artifact.limits,
                                     scenario->duration, "", loaded.warnings};
  if (options.gain_schedule) description.governor += " (gain scheduled)";
  if (governor != nullptr) description.governor_period = artifact.timing.governor_period();
  description.predictive_margin = artifact.erg.margin == SafetyMarginKind::predictive;
  if (erg || assisted) description.payload = payload, description.payload_accuracy = accuracy;
  if (erg) description.stalled_constraint = erg->describe(result.stalled_constraint);
  if (erg) description.stalled_repelling = erg->describe(result.stalled_repelling);
  if (erg) description.stalled_refused = erg->describe(result.stalled_refused);
  if (assisted) description.stalled_constraint = assisted->describe(result.stalled_constraint);
  if (assisted) description.stalled_repelling = assisted->describe(result.stalled_repelling);
  if (assisted) description.stalled_refused = assisted->describe(result.stalled_refused);
  if (result.stalled_at >= 0.0 && erg) description.stalled_gap = erg->describe_gap(result.stalled_applied, result.stalled_requested);
  if (result.stalled_at >= 0.0 && assisted) description.stalled_gap = assisted->describe_gap(result.stalled_applied, result.stalled_requested);
  const std::vector<std::string> figures{"joint_space.svg", "time_series.svg", "operational_space.svg"};
  write_directory(options.output, {{"trajectory.csv", report::trajectory_csv(result)},
                               {"summary.json", report::summary_json(description, result)},
                               {"joint_space.svg", report::joint_space_svg(artifact, *scenario, result,
                                                   description.site + " / " + description.scenario + " - joint space, governor " + description.governor, paths)},
                               {"time_series.svg", report::time_series_svg(description, result)},
                               {"operational_space.svg", report::operational_space_svg(description, result)},
                               {"report.html", report::report_html(description, result, figures)}});
  std::cout << report::terminal_table(description, result);
  std::cout << "  wrote " << options.output << "/{trajectory.csv, summary.json, *.svg, report.html}\n";
  // Exit codes (exit_codes.hpp): the plant failed, or a limit was broken.
  if (result.plant_failed) {
    std::cerr << "boomgov: error: " << options.input << ": scenarios (" << scenario->name << "): " << result.failure << "\n";
    throw ExitStatus{kExitPlantFailed};
  }
  if (!result.violations.empty()) {
    std::cerr << "boomgov: " << options.input << ": scenarios (" << scenario->name << "): " << result.violations.size()
              << " limit violation interval(s), first " << to_string(result.violations.front().kind) << " at t = "
              << result.violations.front().start << " s\n";
    throw ExitStatus{kExitLimitBroken};
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Simulate a scenario on the nonlinear crane and write the report");
  cmd->add_option("input", options->input, "Site description (.yaml, compiled in memory) or compiled artifact (.json)")->required();
  add_input_options(*cmd, options->source);
  cmd->add_option("--scenario", options->scenario, "Scenario name")->capture_default_str();
  cmd->add_option("--governor", options->governor, "Reference governor")->check(CLI::IsMember({"none", "erg", "assisted"}))->capture_default_str();
  cmd->add_option("--plant", options->plant, "Plant kinematics: exact pendulum or the paper's small-swing model")
      ->check(CLI::IsMember({"exact", "paper"}))->capture_default_str();
  cmd->add_option("--assist-planner", options->assist_planner, "Planner of the assisted governor's path")
      ->check(CLI::IsMember({"rrtstar", "prmstar", "bitstar", "rrtconnect"}))->capture_default_str();
  cmd->add_option("--assist-seed", options->assist_seed, "Its seed")->check(whole_number(UINT32_MAX))->capture_default_str();
  cmd->add_option("--payload", options->payload, "The payload lifted [kg] (the plant carries it, the runtime is told it; "
                  "default the scenario's, else crane.payload_mass): must lie in the artifact's crane.payload_range")
      ->check(positive_number());
  cmd->add_option("--payload-accuracy", options->payload_accuracy,
                  "The load cell's accuracy the runtime is told [%] (default 0): at most the artifact's crane.payload_accuracy")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_flag("--gain-schedule", options->gain_schedule, "Require the artifact's gain schedule (K by LQR over theta3, chosen at compile time)");
  cmd->add_option("-o,--output", options->output, "Output directory")->capture_default_str();
  cmd->footer("Exit codes: 0 the run broke no limit; 2 bad input, or a start the governor refuses (nothing run);\n"
              "3 a limit was broken on the plant (files written); 4 the plant left the model's domain (files written).");
  cmd->callback([options] { run(*options); });
}

}  // namespace boomgov::cli
