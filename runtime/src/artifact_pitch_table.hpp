#pragma once
// The artifact's Lyapunov shapes per load case, `lyapunov.scheme`, `lyapunov.keys` and
// `lyapunov.load_cases` (docs/formats.md; lyapunov_table.hpp). Private to the runtime's artifact
// reader and writer.

#include <nlohmann/json.hpp>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/lyapunov_table.hpp"

namespace boomgov {

// Adds the fields to the artifact's `lyapunov` object (nothing without tables).
void write_lyapunov_tables(const Artifact& artifact, nlohmann::json& lyapunov);
// Reads them into artifact.lyapunov_scheme and lyapunov_tables (after the integral action and
// the load cases). Throws FieldError (artifact_fields.hpp) naming the field.
void read_lyapunov_tables(const nlohmann::json& lyapunov, Artifact& artifact);
// What no compiler run could have written (throws FieldError): tables stripped from an artifact
// whose load cases need them, not one per case, keys that are not unit and canonical, more than
// the runtime evaluates, or that miss a constraint's block; a design_pitch table that is not one
// node at the design pitch; nodes out of order, serving intervals that do not adjoin or that
// reach outside their certified interval where the case's loop is certified (and no uncertified
// range says so); a Q that is not symmetric positive definite or exceeds its direction's bound or
// q_max I; a node whose shapes do not certify a decrease of its case's loops (its gain, each true
// payload of Artifact::load_case_loop_payloads) at its pitch and both ends of its interval
// (recomputed here).
void check_lyapunov_tables(const Artifact& artifact);

}  // namespace boomgov
