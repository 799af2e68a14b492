#pragma once
// What `boomgov plan` writes beside the run's files: plan.json (docs/formats.md) and the lines
// it prints.

#include <string>

#include "boomgov/planner/plan_execution.hpp"

namespace boomgov::planner {

std::string plan_json(const std::string& site, const std::string& scenario, const ScenarioPlan& plan,
                      const ExecutedPlan& executed);
std::string plan_summary(const ScenarioPlan& plan, const ExecutedPlan* executed);

}  // namespace boomgov::planner
