#pragma once
// An enum the artifact file spells as names: its table of (value, name) and the lookups both
// ways, written once for every such enum (constraint_kind.hpp, image_family.hpp).

#include <array>
#include <cstddef>
#include <string>
#include <utility>

namespace boomgov {

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, const char*>, N>;

// The name of `value`; "?" for a value the table lacks (not reached: each table lists them all).
template <class E, std::size_t N>
const char* enum_name(const EnumNames<E, N>& names, E value) {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return "?";
}

// False, and `out` as it was, when `text` is no name of the table.
template <class E, std::size_t N>
bool parse_enum_name(const EnumNames<E, N>& names, const std::string& text, E& out) {
  for (const auto& [v, name] : names)
    if (text == name) {
      out = v;
      return true;
    }
  return false;
}

// "a, b, c": the names, for an error message.
template <class E, std::size_t N>
std::string enum_name_list(const EnumNames<E, N>& names) {
  std::string out;
  for (const auto& [v, name] : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

}  // namespace boomgov
