#include "boomgov/simulation/disturbance.hpp"

#include <cmath>
#include <numbers>

namespace boomgov {

WindField::WindField(const WindSettings& settings) noexcept
    : gust_(std::abs(settings.gust)), active_(settings.constant != 0.0 || settings.gust != 0.0) {
  along_ = Vector3(std::cos(settings.direction), std::sin(settings.direction), 0.0);
  across_ = Vector3(-along_(1), along_(0), 0.0);
  mean_ = settings.constant * along_;
  SplitMix64 random(settings.seed);
  double total = 0.0;
  for (int k = 0; k < kModes; ++k) {
    const auto i = static_cast<std::size_t>(k);
    weight_[i] = random.uniform(0.5, 1.0);
    total += weight_[i];
    omega_along_[i] = 2.0 * std::numbers::pi * random.uniform(settings.band_lo, settings.band_hi);
    phase_along_[i] = 2.0 * std::numbers::pi * random.uniform();
    omega_across_[i] = 2.0 * std::numbers::pi * random.uniform(settings.band_lo, settings.band_hi);
    phase_across_[i] = 2.0 * std::numbers::pi * random.uniform();
  }
  // Each component is bounded by gust/sqrt(2), so the gust vector is bounded by gust.
  for (double& w : weight_) w /= total * std::numbers::sqrt2;
}

Vector3 WindField::force(double t) const noexcept {
  if (!active_) return Vector3::Zero();
  double a = 0.0, c = 0.0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kModes); ++i) {
    a += weight_[i] * std::sin(omega_along_[i] * t + phase_along_[i]);
    c += weight_[i] * std::sin(omega_across_[i] * t + phase_across_[i]);
  }
  return mean_ + gust_ * (a * along_ + c * across_);
}

void MeasurementNoise::corrupt(Vector8& x) noexcept {
  if (!active()) return;
  for (int i = 0; i < 4; ++i) x(i) += settings_.angle * random_.uniform(-1.0, 1.0);
  for (int i = 4; i < 8; ++i) x(i) += settings_.rate * random_.uniform(-1.0, 1.0);
}

}  // namespace boomgov
