#pragma once
// plan's and compare's --timing-search: the default search for the fastest safe timing of a plan,
// or the quick one (planner::quick_execution_search, docs/comparison.md "Execution").

#include <CLI/CLI.hpp>
#include <string>

#include "boomgov/planner/plan_execution.hpp"

namespace boomgov::cli {

inline void add_timing_search_option(CLI::App& cmd, std::string& choice) {
  cmd.add_option("--timing-search", choice, "Timing search: full (8 speeds, 6 bisections, 5 trapezoids) or quick (5, 3, one)")
      ->check(CLI::IsMember({"full", "quick"}))->capture_default_str();
}

inline planner::ExecutionSearch timing_search(const std::string& choice) {
  return choice == "quick" ? planner::quick_execution_search() : planner::ExecutionSearch{};
}

}  // namespace boomgov::cli
