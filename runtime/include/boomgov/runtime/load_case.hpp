#pragma once
// What the inner loop needs that depends on the payload (docs/erg.md, "Payload"): the compiler
// splits the site's declared payload range (crane.payload_range) into cells, one LoadCase each,
// designs the gain on the model with that payload and certifies the loop for every true payload
// the cell's measurements can stand for (the cell widened by crane.payload_accuracy). The runtime
// picks the case of the payload measured at the start of a lift.

#include <array>
#include <vector>

#include "boomgov/runtime/gain_schedule.hpp"

namespace boomgov {

struct LoadCase {
  std::array<double, 2> payload = {0.0, 0.0};  // the measured payloads it serves [kg], closed
  Matrix28 gain = Matrix28::Zero();            // fixed K, used when the schedule is empty
  GainSchedule gain_schedule;                  // K(theta3v), designed with this payload
  // Applied pitches [rad] where the loop with this gain is certified stable for every true
  // payload in [payload lo (1 - a), payload hi (1 + a)], a the artifact's payload_accuracy:
  // closed, increasing, disjoint. The governor never applies a v outside them.
  std::vector<std::array<double, 2>> certified_pitch;
};

// Why a measured payload cannot be used (ExplicitReferenceGovernor::set_payload, Artifact).
enum class PayloadStatus {
  ok,
  outside_range,    // the mass lies outside every load case (crane.payload_range)
  accuracy_worse,   // the measurement is less accurate than the artifact was certified for
  invalid,          // not finite, or not positive
};
const char* to_string(PayloadStatus status);

// The case serving a measured payload [kg]: the first whose range contains it; -1 if none.
int find_load_case(const std::vector<LoadCase>& cases, double payload) noexcept;
// Whether (mass [kg], accuracy [fraction]) can be used with these cases, certified for
// `compiled_accuracy`.
PayloadStatus check_payload(const std::vector<LoadCase>& cases, double compiled_accuracy, double mass, double accuracy) noexcept;

}  // namespace boomgov
