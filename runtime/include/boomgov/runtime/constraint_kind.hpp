#pragma once
// What a linear constraint beta^T x <= d bounds (paper eqs 8-13; the polygons' edges of the
// tangent embedding). The code dispatches on the enum; the artifact file keeps the names below
// (docs/formats.md, "constraints[]"), mapped where it is read and written.

#include <string>

#include "boomgov/runtime/enum_names.hpp"

namespace boomgov {

enum class ConstraintKind {
  pitch_min, pitch_max, ground, ballast_ground, yaw_min, yaw_max, swing,
  stability_min, stability_max,  // where the certified pitch range ends inside the limits
  edge
};

inline constexpr EnumNames<ConstraintKind, 10> kConstraintKindNames = {{
    {ConstraintKind::pitch_min, "pitch_min"},
    {ConstraintKind::pitch_max, "pitch_max"},
    {ConstraintKind::ground, "ground"},
    {ConstraintKind::ballast_ground, "ballast_ground"},
    {ConstraintKind::yaw_min, "yaw_min"},
    {ConstraintKind::yaw_max, "yaw_max"},
    {ConstraintKind::swing, "swing"},
    {ConstraintKind::stability_min, "stability_min"},
    {ConstraintKind::stability_max, "stability_max"},
    {ConstraintKind::edge, "edge"},
}};

// The name the artifact file gives the kind.
inline const char* to_string(ConstraintKind kind) { return enum_name(kConstraintKindNames, kind); }
// False, and `out` as it was, when `text` is no kind's name.
inline bool parse_constraint_kind(const std::string& text, ConstraintKind& out) {
  return parse_enum_name(kConstraintKindNames, text, out);
}
// "pitch_min, pitch_max, ..., edge": the names, for an error message.
inline std::string constraint_kind_names() { return enum_name_list(kConstraintKindNames); }

}  // namespace boomgov
