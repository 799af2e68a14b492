#include "boomgov/runtime/reference_governor.hpp"

namespace boomgov {

const char* to_string(GovernorStatus status) {
  switch (status) {
    case GovernorStatus::ok: return "ok";
    case GovernorStatus::holding: return "holding";
    case GovernorStatus::stalled: return "stalled";
    case GovernorStatus::infeasible_start: return "infeasible_start";
    case GovernorStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

}  // namespace boomgov
