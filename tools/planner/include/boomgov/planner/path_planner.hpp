#pragma once
// Geometric planning of the applied reference through the free joint space (joint_space_map.hpp)
// with OMPL: one leg per scenario reference, from the start pose or the previous reference.
//
// Reproducible: each scenario is planned in a forked child process that seeds OMPL's random
// number generators before any exists (OMPL seeds once per process) and stops every planner on
// an iteration count, so `--seed N` gives the same path in `plan`, `compare` and the tests.

#include <string>
#include <vector>

#include "boomgov/planner/joint_space_map.hpp"
#include "boomgov/runtime/planned_path_governors.hpp"
#include "boomgov/simulation/scenario.hpp"

namespace boomgov::planner {

enum class PlannerKind { rrtstar, prmstar, bitstar, rrtconnect };

// "rrtstar", ...; parse_planner returns false on an unknown name.
const char* to_string(PlannerKind kind);
bool parse_planner(const std::string& name, PlannerKind& kind);
// OMPL's name for it (the benchmark log's planner rows): "geometric_RRTstar", ...
std::string ompl_planner_name(PlannerKind kind);
const std::vector<PlannerKind>& all_planners();

struct PlanRequest {
  PlannerKind planner = PlannerKind::rrtconnect;
  unsigned seed = 1;
  // Termination: iterations of the planner's loop (PRM*: roadmap milestones); time_limit > 0
  // adds a wall-clock bound (then runs are no longer reproducible).
  int iterations = 4000;
  double time_limit = 0.0;   // [s]
  JointSpaceOptions map;     // clearance, true images
  bool simplify = true;      // shortcut and drop redundant vertices (deterministic steps only)
};

struct LegPlan {
  Vector2 start = Vector2::Zero(), goal = Vector2::Zero();
  bool solved = false;              // an exact solution that passed the exact segment check
  std::string status;               // OMPL's planner status
  std::vector<Vector2> waypoints;   // start .. goal
  double raw_length = 0.0;          // before simplification [rad]
  double length = 0.0;              // [rad]
  double clearance = 0.0;           // the clearance actually required on this leg [rad]
  double seconds = 0.0;             // planning (and simplification) wall time
  long graph_states = 0;            // vertices of the planner's tree or roadmap
};

struct ScenarioPlan {
  PlanRequest request;
  std::vector<LegPlan> legs;
  bool solved = false;  // every leg
  double seconds = 0.0;
  std::string error;    // why not, when not solved
};

// Plans every leg of `scenario` (in a child process).
ScenarioPlan plan_scenario(const Artifact& artifact, const Scenario& scenario, const PlanRequest& request);

// The legs as the path governors take them (timing left at its default).
std::vector<PlannedLeg> planned_legs(const ScenarioPlan& plan);

}  // namespace boomgov::planner
