#pragma once
// The planner-assisted governor in the campaign (`boomgov campaign --governor assisted`,
// docs/robustness.md "The planner-assisted campaign"): each maneuver's path planned as `boomgov run
// --governor assisted` plans it (planner::default_assist: RRT*, 3000 iterations, clearance
// erg.delta), seeded from the maneuver's seed so that threads and shards give the same path.
//
// The campaign's random starts keep a positive margin, not delta: a start closer than delta to a
// constraint would make the planner lower the clearance of the whole leg to the start's, and the
// path would then hug the constraints where the field stalls. So the path leaves such a start by
// a straight escape to the nearest point that is delta clear (never nearer to a constraint than
// the start on the way) and is planned from there at the full clearance. Where RRT* finds no
// path in its 3000 iterations it tries once more with 30000 (same seed) before giving up.

#include <cstdint>
#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/planned_path_governors.hpp"

namespace boomgov::campaign {

struct AssistPath {
  bool planned = false;
  std::vector<PlannedLeg> legs;  // one: start (.. escape point) .. goal
  // Why there is no path (planned false): the campaign governs the maneuver with the plain ERG
  // and records this.
  std::string reason;
  double escape = 0.0;   // length of the escape segment [rad]; 0 for a start delta clear
  double length = 0.0;   // of the whole path [rad]
  double seconds = 0.0;  // planning wall time (the escape search and the planner's process) [s]
  double lookahead = 0.0;  // of the assisted governor [rad] (planner::default_assist)
  // The first plan (3000 iterations) found no path and a second one (30000) was run.
  bool retried = false;
};

// The OMPL seed of a maneuver's plan: from its seed, never 0 (OMPL ignores a seed of 0).
unsigned assist_seed(std::uint64_t maneuver_seed);

// The nearest point to `start` (rings of delta / 16 up to 4 delta, 90 directions each; of a
// ring's points the one nearest to `goal`) whose clearance is at least `clearance` and that the
// straight segment from `start` reaches without coming nearer to a constraint than `start` is.
// False if there is none within 4 delta.
bool escape_point(const Artifact& artifact, const Vector2& start, const Vector2& goal, double clearance, Vector2& out);

AssistPath assist_path(const Artifact& artifact, const Vector2& start, const Vector2& goal, std::uint64_t maneuver_seed);

}  // namespace boomgov::campaign
