#include "boomgov/runtime/load_case.hpp"

#include <cmath>

namespace boomgov {

const char* to_string(PayloadStatus status) {
  switch (status) {
    case PayloadStatus::ok: return "ok";
    case PayloadStatus::outside_range: return "outside_range";
    case PayloadStatus::accuracy_worse: return "accuracy_worse";
    case PayloadStatus::invalid: return "invalid";
  }
  return "unknown";
}

int find_load_case(const std::vector<LoadCase>& cases, double payload) noexcept {
  for (std::size_t i = 0; i < cases.size(); ++i)
    if (payload >= cases[i].payload[0] && payload <= cases[i].payload[1]) return static_cast<int>(i);
  return -1;
}

PayloadStatus check_payload(const std::vector<LoadCase>& cases, double compiled_accuracy, double mass, double accuracy) noexcept {
  if (!std::isfinite(mass) || !(mass > 0.0) || !std::isfinite(accuracy) || !(accuracy >= 0.0)) return PayloadStatus::invalid;
  // Relative slack for an accuracy printed and read back (5 % -> 0.05).
  if (accuracy > compiled_accuracy * (1.0 + 1e-9) + 1e-12) return PayloadStatus::accuracy_worse;
  return find_load_case(cases, mass) < 0 ? PayloadStatus::outside_range : PayloadStatus::ok;
}

}  // namespace boomgov
