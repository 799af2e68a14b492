#pragma once
// A maneuver: an initial state, a list of requested references with switching rules, a duration.

#include <string>
#include <vector>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

enum class ReferenceTrigger {
  at_time,        // requested from `time` on
  after_settled,  // requested once the previous reference is reached and the swing has settled
};

struct ReferenceCommand {
  Vector2 target = Vector2::Zero();  // (theta3, theta4) [rad]
  ReferenceTrigger trigger = ReferenceTrigger::at_time;
  double time = 0.0;                 // [s], for at_time
};

struct Scenario {
  std::string name;
  Vector8 initial_state = Vector8::Zero();
  std::vector<ReferenceCommand> references;
  double duration = 0.0;  // [s]
  // The payload lifted [kg]: the plant carries it and the runtime is told it, measured exactly;
  // 0: the artifact's nominal crane.payload_mass.
  double payload = 0.0;
};

}  // namespace boomgov
