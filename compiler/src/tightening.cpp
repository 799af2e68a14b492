#include "boomgov/compiler/tightening.hpp"

#include <Eigen/Cholesky>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <vector>

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

// The L1 norms of the pitch and yaw impulse responses of the closed loop linearised at x_v from
// a state-derivative input b: for e' = A_cl e + b w(t), |e_i(t)| <= ||h_i||_1 sup|w| (the
// peak-to-peak gain of a linear system, which covers a step's overshoot and every gust).
// Integrated with the exact discrete propagator e^{A_cl h} at h = 10 ms (the loop's fastest
// modes are slower) until the response has decayed to 1e-6 of its peak.
struct Offset {
  double pitch = 0.0, yaw = 0.0;
};
Offset peak_gain(const Matrix8& closed, const Vector8& input) {
  constexpr double kStep = 0.01, kLongest = 2000.0;  // [s]
  const Matrix8 propagator = (closed * kStep).exp();
  Vector8 e = input;
  double peak = e.norm(), pitch = 0.5 * std::abs(e(2)), yaw = 0.5 * std::abs(e(3));  // trapezoid
  for (double t = 0.0; t < kLongest && e.norm() > 1e-6 * peak; t += kStep) {
    e = propagator * e;
    peak = std::max(peak, e.norm());
    pitch += std::abs(e(2));
    yaw += std::abs(e(3));
  }
  if (!std::isfinite(pitch) || !std::isfinite(yaw)) return {};
  return {pitch * kStep, yaw * kStep};
}

// How far a horizontal force of at most `force` on the load, in any direction and with any time
// course, can push the boom's pitch and yaw off the reference the loop holds at `pitch`: the
// force enters as [0; M^-1 J^T F]; over the two horizontal axes, |e_i| <= force (g_ix + g_iy).
Offset wind_offset(const Controller& controller, double pitch, double force) {
  const Linearization lin = linearize_at_equilibrium(controller.model, Vector2(pitch, 0.0));
  const Matrix8 closed = lin.A - lin.B * controller.gain_at(pitch);
  const Vector4 q(0.0, 0.0, pitch, 0.0);
  const Matrix4 M = mass_matrix(controller.model, q);
  const Matrix34 J = load_jacobian(controller.model, q);
  Offset out;
  for (int axis = 0; axis < 2; ++axis) {
    Vector8 input = Vector8::Zero();
    input.tail<4>() = M.llt().solve(J.transpose() * (force * Vector3::Unit(axis)));
    const Offset g = peak_gain(closed, input);
    out.pitch += g.pitch;
    out.yaw += g.yaw;
  }
  return out;
}

}  // namespace

ConstraintTightening tightening_for(const Site& site) {
  ConstraintTightening t;
  const DeclaredUncertainty& u = site.uncertainty;
  if (!u.declared()) return t;
  const CraneParameters& c = site.crane;
  const double force = u.wind_mean + u.wind_gust, noise = u.noise_angle;

  // Swing. A force F on the load of a pendulum at rest deflects it by atan(F / (m g)); applied
  // as a step to an undamped pendulum it swings to twice that, and the inner loop only damps the
  // swing, so 2 atan(F / (m g)) bounds the swing the model does not predict. Noise on the angles
  // adds its bound once: the governor may believe the swing is that much smaller.
  // The lightest true payload the site declares swings furthest: measured lo, true lo / (1 + a).
  const double lightest = site.payload.declared ? site.payload.lo / (1.0 + site.payload.accuracy) : c.payload_mass;
  t.swing = 2.0 * std::atan(force / (lightest * c.gravity)) + noise;
  if (t.swing >= site.limits.swing)
    throw InputError(site.path + ": uncertainty: the swing margin for the declared wind and noise (" + number_text(t.swing / kDeg, "%.3g") +
                     " deg) leaves nothing of limits.swing (" + number_text(site.limits.swing / kDeg, "%.3g") + " deg)");

  // Pitch and yaw: the peak offset the force can cause (wind_offset), at every pitch where the
  // loop is certified (the governor applies no other, docs/erg.md). The pitch limits see it near
  // the ends of the range (within 20 deg), a yaw range and the obstacles anywhere in it.
  // Near 90 deg the loop is barely damped (the certified gap) and the gain grows without bound
  // as the decay rate falls: there the stability margin is raised until the largest tip offset
  // is at most twice the median one, which leaves the lightly damped pitches out of the
  // certified range (the governor crosses them as it crosses the gap).
  struct Sample {
    double pitch, decay, pitch_gain, yaw_gain, tip;
  };
  std::vector<Sample> samples;
  if (force > 0.0) {
    const Controller controller = design_controller(site);
    for (double pitch = site.limits.pitch_min; pitch <= pitch_ceiling(site) + 1e-12; pitch += kDeg) {
      const double decay = continuous_decay_rate(controller, pitch);
      if (decay < site.compiler.stability_margin) continue;
      const Offset o = wind_offset(controller, pitch, force);
      // The tip moves L dp along the boom's pitch circle and L sin(theta3) dy around the mast.
      samples.push_back({pitch, decay, o.pitch, o.yaw, c.boom_length * std::hypot(o.pitch, std::sin(pitch) * o.yaw)});
    }
  }
  double pitch_end = 0.0, yaw_any = 0.0, tip_any = 0.0;
  if (!samples.empty()) {
    std::vector<double> tips;
    for (const Sample& s : samples) tips.push_back(s.tip);
    std::nth_element(tips.begin(), tips.begin() + static_cast<std::ptrdiff_t>(tips.size() / 2), tips.end());
    const double budget = 2.0 * tips[tips.size() / 2];
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.decay < b.decay; });
    // Drop the least damped pitches while any kept one exceeds the budget.
    std::size_t first = 0;
    for (std::size_t i = samples.size(); i-- > 0;)
      if (samples[i].tip > budget) {
        first = i + 1;
        break;
      }
    if (first == samples.size())
      throw InputError(site.path + ": uncertainty: the declared wind leaves no pitch where the inner loop damps it enough "
                       "(the best damped pitch still moves the boom's tip more than twice the median)");
    if (first > 0) t.stability_margin = 0.5 * (samples[first - 1].decay + samples[first].decay);
    for (std::size_t i = first; i < samples.size(); ++i) {
      const Sample& s = samples[i];
      if (s.pitch - site.limits.pitch_min <= 20.0 * kDeg || site.limits.pitch_max - s.pitch <= 20.0 * kDeg)
        pitch_end = std::max(pitch_end, s.pitch_gain);
      yaw_any = std::max(yaw_any, s.yaw_gain);
      tip_any = std::max(tip_any, s.tip);
    }
  }
  t.pitch = pitch_end + noise;
  t.yaw = site.limits.yaw_min ? yaw_any + noise : 0.0;
  if (2.0 * t.pitch >= site.limits.pitch_max - site.limits.pitch_min)
    throw InputError(site.path + ": uncertainty: the pitch margin for the declared wind and noise (" + number_text(t.pitch / kDeg, "%.3g") +
                     " deg off each end) leaves no pitch range");
  if (site.limits.yaw_min && 2.0 * t.yaw >= *site.limits.yaw_max - *site.limits.yaw_min)
    throw InputError(site.path + ": uncertainty: the yaw margin for the declared wind and noise (" + number_text(t.yaw / kDeg, "%.3g") +
                     " deg off each end) leaves no yaw range");

  // The load's radius grows by how far the load can be from where the constraints place it:
  //  - the compiler inflates the boxes by the reach under the tightened swing limit, the true
  //    swing can be the margin larger: l sqrt(2) (tm - tm') horizontally plus the difference of
  //    the vertical rises;
  //  - a boom pushed off v by (dp, dy) moves the tip, and the load under it, by at most
  //    L |(dp, sin(theta3) dy)| (the largest over the pitch range);
  //  - angle noise: the loop holds the measured angles at v, so the true ones may be off by the
  //    bound, the tip by L sqrt(2) noise and the load by l sqrt(2) noise more;
  //  - a rope within l (1 +- tol) puts the load at most tol l along the rope from where it would be.
  const double l = c.rope_length, tm = site.limits.swing;
  const SwingMargin full = swing_margin(l, tm, site.design_kinematics), reduced = swing_margin(l, tm - t.swing, site.design_kinematics);
  t.load_radius = (full.horizontal - reduced.horizontal) + (full.vertical_rise - reduced.vertical_rise) +
                  tip_any + std::sqrt(2.0) * (c.boom_length + l) * noise +
                  u.rope_tolerance * l;
  return t;
}

Site tightened(const Site& site, const ConstraintTightening& t) {
  Site s = site;
  s.limits.swing -= t.swing;
  s.limits.pitch_min += t.pitch;
  s.limits.pitch_max -= t.pitch;
  if (s.limits.yaw_min) {
    *s.limits.yaw_min += t.yaw;
    *s.limits.yaw_max -= t.yaw;
  }
  s.load_radius += t.load_radius;
  s.compiler.stability_margin = std::max(s.compiler.stability_margin, t.stability_margin);
  // The LQR design point must stay inside the range it is designed for.
  s.controller.design_pitch = std::clamp(s.controller.design_pitch, s.limits.pitch_min, s.limits.pitch_max);
  return s;
}

}  // namespace boomgov
