#pragma once
// What the real crane adds to the model (docs/robustness.md): a wind force on the payload,
// constant plus bounded gusts, and noise on the measured state. Both are seeded and
// deterministic, and neither allocates: they run inside the plant step.

#include <array>
#include <cstdint>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

struct WindSettings {
  double constant = 0.0;   // mean horizontal force on the payload [N]
  double gust = 0.0;       // bound on the gust part: |F(t) - mean| <= gust [N]
  double direction = 0.0;  // azimuth the mean wind blows towards, crane frame [rad]
  std::uint64_t seed = 1;  // gust frequencies and phases
  // The gust's frequencies are drawn uniformly in [band_lo, band_hi] [Hz]; the default spans the
  // pendulum's 0.5 Hz. A narrow band at the loop's swing frequency is the worst gust for the swing.
  double band_lo = 0.05, band_hi = 1.0;
};

struct NoiseSettings {
  double angle = 0.0;      // measured angles: true + uniform in [-angle, angle] [rad]
  double rate = 0.0;       // measured rates: true + uniform in [-rate, rate] [rad/s]
  std::uint64_t seed = 2;
};

// Everything the simulated plant does that the artifact's model does not; the defaults are none,
// which leaves a simulation bit for bit what it was without them.
struct PlantConditions {
  WindSettings wind;
  NoiseSettings noise;
};

// SplitMix64: a tiny, portable, seedable generator, so that runs repeat across standard libraries.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

// Wind force F(t) in the crane frame (horizontal): mean + gusts, where the gust is a sum of
// sinusoids with seeded frequencies (in the settings' band, by default 0.05..1 Hz, the pendulum's
// 0.5 Hz inside) and phases along
// and across the mean direction, scaled so that |F(t) - mean| <= gust for every t.
class WindField {
 public:
  static constexpr int kModes = 4;
  explicit WindField(const WindSettings& settings) noexcept;
  Vector3 force(double t) const noexcept;
  bool active() const noexcept { return active_; }

 private:
  Vector3 mean_ = Vector3::Zero(), along_ = Vector3::Zero(), across_ = Vector3::Zero();
  std::array<double, kModes> weight_{}, omega_along_{}, phase_along_{}, omega_across_{}, phase_across_{};
  double gust_ = 0.0;
  bool active_ = false;
};

// Adds seeded bounded uniform noise to a measured state.
class MeasurementNoise {
 public:
  explicit MeasurementNoise(const NoiseSettings& settings) noexcept : settings_(settings), random_(settings.seed) {}
  bool active() const noexcept { return settings_.angle > 0.0 || settings_.rate > 0.0; }
  // x measured = x true + noise.
  void corrupt(Vector8& x) noexcept;

 private:
  NoiseSettings settings_;
  SplitMix64 random_;
};

}  // namespace boomgov
