#pragma once
// Semantic validation of a loaded artifact (docs/formats.md, "What is validated on load"): the
// numbers lie in the site loader's ranges (parameter_ranges.hpp), the standard constraints agree
// with `limits`, every P is symmetric positive definite and normalised, every polygon is convex,
// counter-clockwise and carries exactly its edges' half-planes, the obstacle records agree with
// the boxes and the swing margin. Private to the runtime: parse_artifact calls it.

#include <optional>
#include <string>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/artifact_fields.hpp"

namespace boomgov {

// The first field that no compiler run could have written, or nothing. `governor_period` is the
// file's erg.governor_period, which must agree with the timing.
std::optional<FieldError> validate_artifact(const Artifact& artifact, double governor_period);

}  // namespace boomgov
