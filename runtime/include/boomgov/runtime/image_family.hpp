#pragma once
// Whose joint-space image a polygon of the tangent embedding keeps v out of: the rope and load's,
// or one of the crane's bodies' (docs/compiler.md s.1b). The code dispatches on the enum; the
// artifact file keeps the names below (docs/formats.md, "polygons[]", "body_images[]").

#include <string>

#include "boomgov/runtime/enum_names.hpp"

namespace boomgov {

enum class ImageFamily { load, boom, hook_block, ballast_arm };

inline constexpr EnumNames<ImageFamily, 4> kImageFamilyNames = {{
    {ImageFamily::load, "load"},
    {ImageFamily::boom, "boom"},
    {ImageFamily::hook_block, "hook_block"},
    {ImageFamily::ballast_arm, "ballast_arm"},
}};

// The name the artifact file gives the family.
inline const char* to_string(ImageFamily family) { return enum_name(kImageFamilyNames, family); }
// False, and `out` as it was, when `text` is no family's name.
inline bool parse_image_family(const std::string& text, ImageFamily& out) { return parse_enum_name(kImageFamilyNames, text, out); }

}  // namespace boomgov
