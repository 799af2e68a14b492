#pragma once
// The artifact's `lyapunov.pitch_table` (docs/formats.md): the Lyapunov shapes over the applied
// pitch (lyapunov_table.hpp). Private to the runtime's artifact reader and writer.

#include <nlohmann/json.hpp>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/lyapunov_table.hpp"

namespace boomgov {

nlohmann::json pitch_table_json(const LyapunovTable& table);
// Throws FieldError (artifact_fields.hpp) naming the field; `block_size` 4, or 5 with integral action.
LyapunovTable pitch_table(const nlohmann::json& j, const std::string& path, int block_size);
// What no compiler run could have written (throws FieldError): keys that are not unit and
// canonical, more than the runtime evaluates, or that miss a constraint's block; nodes out of
// order, serving intervals that do not adjoin or reach outside their certified interval where
// the loop is certified (and no uncertified range says so); a Q that is not symmetric positive
// definite or exceeds its direction's bound or q_max I; a node whose shapes do not certify a decrease of
// the nominal loop at its pitch and at both ends of its interval (recomputed here).
void check_pitch_table(const Artifact& artifact);

}  // namespace boomgov
