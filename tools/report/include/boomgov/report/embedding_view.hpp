#pragma once
// The embedding pictures of a compiled artifact: what `boomgov compile --svg` writes, and the
// joint-space figure of a run (its trajectory and applied reference over the embedding).

#include <string>
#include <vector>

#include "boomgov/report/embedding_figure.hpp"
#include "boomgov/runtime/artifact.hpp"
#include "boomgov/simulation/simulator.hpp"

namespace boomgov::report {

// The artifact's obstacles, pieces and limits, with the start and references of each scenario
// (named when there are several).
EmbeddingFigureData embedding_view(const Artifact& artifact, const std::vector<Scenario>& scenarios);

// A polyline drawn over the joint space: a planned path, another method's trajectory.
struct JointSpacePath {
  std::string label;
  std::vector<Vector2> points;  // (theta3, theta4) [rad]
  std::string color = "#1f9e89";
  std::string dash;             // SVG dash array, "" solid
};

// theta4 [deg] across, theta3 [deg] up: the embedding with the run's (theta3, theta4) and v,
// and the extra paths (a result without samples draws only the paths).
std::string joint_space_svg(const Artifact& artifact, const Scenario& scenario, const SimulationResult& result,
                            const std::string& title, const std::vector<JointSpacePath>& paths = {});

}  // namespace boomgov::report
