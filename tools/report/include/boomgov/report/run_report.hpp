#pragma once
// The files a run writes (docs/formats.md): trajectory.csv, summary.json, the SVG figures and
// report.html, plus the short table printed on the terminal.

#include <string>
#include <vector>

#include "boomgov/simulation/simulator.hpp"

namespace boomgov::report {

struct RunDescription {
  std::string site, scenario, governor, plant;
  SafetyLimits limits;
  double duration = 0.0;
  std::string stalled_constraint;  // name of the constraint that set the margin when the governor stalled
  std::vector<std::string> warnings;  // what was not checked before the run (e.g. --allow-missing-site)
  double governor_period = 0.0;    // the period its steps must fit in [s]; 0 when there is no governor
  std::string stalled_repelling{};  // name of the constraint or obstacle whose repulsion held v at the stall
  std::string stalled_gap{};        // "gap crossing (LO .. HI deg)" where v stalled waiting to cross a gap, else empty
  std::string stalled_refused{};    // name of the constraint whose check refused v's last held step before the stall ("none")
  bool predictive_margin = false;   // erg.margin: predictive (what a negative margin means differs)
  // The payload the runtime was told [kg] and its accuracy (fraction): the weighing at rest is
  // checked against it (payload 0: not checked).
  double payload = 0.0, payload_accuracy = 0.0;
};

// How far the weighing at rest may read from the plant's payload and still say nothing of the
// told one (docs/erg.md, "The payload weighed at rest": 0.1 % measured on the exact plant).
inline constexpr double kWeighAllowance = 0.01;
// Whether every payload the run weighed at rest lies in what the told payload stands for,
// [m / (1 + a), m / (1 - a)] widened by kWeighAllowance; true when nothing was weighed or checked.
bool payload_consistent(const RunDescription& run, const SimulationResult& result);

std::string trajectory_csv(const SimulationResult& result);
std::string summary_json(const RunDescription& run, const SimulationResult& result);
// theta3/theta4 with references and limits, theta1/theta2 with the swing limits, u3/u4.
std::string time_series_svg(const RunDescription& run, const SimulationResult& result);
// The load's path seen from above and from the side, with the obstacle boxes.
std::string operational_space_svg(const RunDescription& run, const SimulationResult& result);
std::string terminal_table(const RunDescription& run, const SimulationResult& result);
// report.html: the summary table and the figures (given by file name, shown as images).
std::string report_html(const RunDescription& run, const SimulationResult& result, const std::vector<std::string>& figures);

}  // namespace boomgov::report
