#pragma once
// What a linear constraint beta^T x <= d bounds (paper eqs 8-13; the polygons' edges of the
// tangent embedding). The code dispatches on the enum; the artifact file keeps the names below
// (docs/formats.md, "constraints[]"), mapped where it is read and written.

#include <array>
#include <string>
#include <utility>

namespace boomgov {

enum class ConstraintKind {
  pitch_min, pitch_max, ground, ballast_ground, yaw_min, yaw_max, swing,
  stability_min, stability_max,  // where the certified pitch range ends inside the limits
  edge
};

inline constexpr std::array<std::pair<ConstraintKind, const char*>, 10> kConstraintKindNames = {{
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
inline const char* to_string(ConstraintKind kind) {
  for (const auto& [k, name] : kConstraintKindNames)
    if (k == kind) return name;
  return "?";  // not reached: every enumerator is in the table
}

// False, and `out` as it was, when `text` is no kind's name.
inline bool parse_constraint_kind(const std::string& text, ConstraintKind& out) {
  for (const auto& [k, name] : kConstraintKindNames)
    if (text == name) {
      out = k;
      return true;
    }
  return false;
}

// "pitch_min, pitch_max, ..., edge": the names, for an error message.
inline std::string constraint_kind_names() {
  std::string out;
  for (const auto& [k, name] : kConstraintKindNames) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

}  // namespace boomgov
