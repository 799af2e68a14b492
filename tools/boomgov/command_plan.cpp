// boomgov plan: an OMPL path through the compiled free joint space, executed on the crane by the
// same LQR at the fastest timing that keeps every limit.
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>

#include "artifact_source.hpp"
#include "boomgov/compiler/input_error.hpp"
#include "boomgov/planner/plan_report.hpp"
#include "boomgov/report/embedding_view.hpp"
#include "boomgov/report/run_report.hpp"
#include "commands.hpp"
#include "output_directory.hpp"
#include "timing_search.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov::cli {
namespace {


struct PlanOptions {
  std::string input;
  InputOptions source;
  std::string scenario = "paper";
  std::string planner;
  unsigned seed = 1;
  int iterations = 4000;
  double time_limit = 0.0;
  double clearance_deg = 0.0;
  bool true_images = false;
  std::string plant = "exact";
  std::string timing_search = "full";
  std::string output = "out/plan";
};

void plan(const PlanOptions& options) {
  check_outputs({options.input, options.source.site}, {}, {{"-o", options.output}});
  const LoadedInput loaded = load_input(options.input, options.source);
  const Artifact& artifact = loaded.site.artifact;
  for (const std::string& w : loaded.report.warnings) std::cerr << "boomgov: warning: " << w << "\n";
  const Scenario& scenario = find_scenario(loaded.site, options.scenario, options.input);
  planner::PlanRequest request;
  if (!planner::parse_planner(options.planner, request.planner))
    throw InputError("--planner: unknown planner '" + options.planner + "'");
  request.seed = options.seed;
  request.iterations = options.iterations;
  request.time_limit = options.time_limit;
  if (options.time_limit > 0.0) request.iterations = std::numeric_limits<int>::max();  // --time alone bounds it
  request.map.clearance = options.clearance_deg / kDegPerRad;
  request.map.true_images = options.true_images;

  const planner::ScenarioPlan plan = planner::plan_scenario(artifact, scenario, request);
  std::cout << artifact.site_name << " / " << scenario.name << ": " << planner::ompl_planner_name(request.planner) << ", seed "
            << request.seed << ", "
            << (options.time_limit > 0.0 ? std::to_string(options.time_limit) + " s time limit (not reproducible)"
                                         : std::to_string(request.iterations) + " iterations")
            << "\n";
  if (!plan.solved) {
    std::cout << planner::plan_summary(plan, nullptr);
    throw std::runtime_error(options.input + ": no plan found: " + plan.error + " (try more --iterations or another --planner)");
  }
  const PlantModel plant_kinematics = options.plant == "paper" ? PlantModel::paper : PlantModel::exact;
  const planner::ExecutedPlan executed = planner::execute_fastest(loaded.site, artifact.controller(), CraneModel{artifact.crane, plant_kinematics},
                                                                  scenario, plan, timing_search(options.timing_search));
  std::cout << planner::plan_summary(plan, &executed);
  if (!executed.safe)
    throw std::runtime_error(options.input + ": the plan was found but no timing down to the slowest tried kept the limits");

  const SimulationResult& result = executed.result;
  report::RunDescription description{artifact.site_name, scenario.name,
                                     std::string("plan ") + planner::to_string(request.planner) + " #" + std::to_string(request.seed),
                                     options.plant, artifact.limits, scenario.duration, "", loaded.warnings};
  std::vector<report::JointSpacePath> paths;
  for (std::size_t i = 0; i < plan.legs.size(); ++i)
    paths.push_back({"planned path, leg " + std::to_string(i + 1), plan.legs[i].waypoints, "#1f9e89", "2 3"});
  const std::vector<std::string> figures{"joint_space.svg", "time_series.svg", "operational_space.svg"};
  write_directory(options.output,
              {{"trajectory.csv", report::trajectory_csv(result)},
               {"summary.json", report::summary_json(description, result)},
               {"plan.json", planner::plan_json(artifact.site_name, scenario.name, plan, executed)},
               {"joint_space.svg", report::joint_space_svg(artifact, scenario, result,
                                                           description.site + " / " + description.scenario + " - joint space, " + description.governor, paths)},
               {"time_series.svg", report::time_series_svg(description, result)},
               {"operational_space.svg", report::operational_space_svg(description, result)},
               {"report.html", report::report_html(description, result, figures)}});
  std::cout << report::terminal_table(description, result);
  std::cout << "  wrote " << options.output << "/{trajectory.csv, summary.json, plan.json, *.svg, report.html}\n";
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan the scenario with OMPL and execute the plan at its fastest safe timing");
  cmd->add_option("input", options->input, "Site description (.yaml, compiled in memory) or compiled artifact (.json)")->required();
  add_input_options(*cmd, options->source);
  cmd->add_option("--scenario", options->scenario, "Scenario name")->capture_default_str();
  cmd->add_option("--planner", options->planner, "OMPL planner")
      ->required()->check(CLI::IsMember({"rrtstar", "prmstar", "bitstar", "rrtconnect"}));
  cmd->add_option("--seed", options->seed, "Random seed (OMPL, fixed per plan)")->check(whole_number(UINT32_MAX))->capture_default_str();
  auto* iterations = cmd->add_option("--iterations", options->iterations, "Planner iterations (PRM*: roadmap milestones)")
                         ->check(CLI::Range(1, 10000000))->capture_default_str();
  cmd->add_option("--time", options->time_limit, "Also stop after this many seconds (not reproducible)")
      ->check(positive_number())->excludes(iterations);
  cmd->add_option("--clearance", options->clearance_deg, "Keep this far from every constraint [deg]")
      ->check(CLI::Range(0.0, 45.0))->capture_default_str();
  cmd->add_flag("--true-images", options->true_images, "Also keep out of the exact joint-space images of the obstacles");
  cmd->add_option("--plant", options->plant, "Plant kinematics")->check(CLI::IsMember({"exact", "paper"}))->capture_default_str();
  add_timing_search_option(*cmd, options->timing_search);
  cmd->add_option("-o,--output", options->output, "Output directory")->capture_default_str();
  cmd->callback([options] { plan(*options); });
}

}  // namespace boomgov::cli
