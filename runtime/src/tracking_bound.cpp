#include "boomgov/runtime/tracking_bound.hpp"

#include <algorithm>
#include <cmath>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

TrackingBound::TrackingBound(double theta3_min, double theta3_max)
    : theta3_min_(theta3_min), bound_(static_cast<std::size_t>(std::max(0.0, std::ceil((theta3_max - theta3_min) / kStep))) + 1, 0.0) {}

void TrackingBound::compute(const Controller& controller) noexcept {
  for (std::size_t i = 0; i < bound_.size(); ++i) {
    const double v = theta3_min_ + static_cast<double>(i) * kStep;
    const double gain = controller.gain_at(v)(0, 2);
    const double held = equilibrium_input(controller.model, v)(0);
    auto secant = [&](double e) { return (equilibrium_input(controller.model, v + e)(0) - held) / e; };
    // The net stiffness of the loop linearised at v (central difference), which the certified
    // loop has positive. Within E the secant keeps kStiffnessShare of it; beyond 90 deg, where
    // gravity restores the boom and a heavy one swings past a held v, it also stays within
    // kStiffnessTolerance of it (docs/erg.md, "Tracking bound").
    const double linear = gain + 0.5 * (secant(1e-6) + secant(-1e-6));
    const bool restoring = v > 0.5 * 3.14159265358979323846;
    auto within = [&](double e) {
      const double k = gain + secant(e);
      return restoring ? std::abs(k - linear) <= kStiffnessTolerance * linear : k >= kStiffnessShare * linear;
    };
    double bound = 0.0;
    for (double e = kErrorStep; e <= kMaxError + 1e-12 && linear > 0.0; e += kErrorStep) {
      if (!within(e) || !within(-e)) break;
      bound = e;
    }
    bound_[i] = bound;
  }
}

double TrackingBound::at(double theta3v) const noexcept {
  const double f = (theta3v - theta3_min_) / kStep;
  if (!(f > 0.0)) return bound_.front();
  const std::size_t i = static_cast<std::size_t>(f);
  if (i + 1 >= bound_.size()) return bound_.back();
  return std::min(bound_[i], bound_[i + 1]);
}

}  // namespace boomgov
