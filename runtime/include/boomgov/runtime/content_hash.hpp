#pragma once
// 64-bit FNV-1a of a file's bytes, as 16 hex digits: detects a stale artifact (one compiled from
// a different site file). Not a cryptographic hash.

#include <cstdint>
#include <string>
#include <string_view>

namespace boomgov {

inline std::string content_hash(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ULL;  // the FNV-1a 64 offset basis (schema 3; 2 had dropped a digit)
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = digits[h & 0xF];
  return out;
}

}  // namespace boomgov
