#include "boomgov/compiler/tightening.hpp"

#include <Eigen/Cholesky>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

// How far a bounded input w(t) b of the closed loop linearised at x_v, z' = A_cl z + b w(t),
// |w(t)| <= 1 (b carries the source's bound), can move the four angles (swing theta1, theta2,
// pitch, yaw) and the two torques the loop commands (u = -[K K_i] z):
//  - for any time course (`any`): |z_i(t)| <= ||h_i||_1, the L1 norm of the impulse response
//    (the peak-to-peak gain; it covers a step, a constant and every gust);
//  - for a step (`step`): max_t |s_i(t)|, s the step response (it covers the constant input
//    appearing at once and the offset it leaves at rest).
struct Response {
  Vector4 angles = Vector4::Zero();  // [rad]
  Vector2 torque = Vector2::Zero();  // [N m]
  Response& operator+=(const Response& o) {
    angles += o.angles;
    torque += o.torque;
    return *this;
  }
  void take_max(const Response& o) {
    angles = angles.cwiseMax(o.angles);
    torque = torque.cwiseMax(o.torque);
  }
};
struct Gains {
  Response any, step;
};

// Integrated with the exact discrete propagator e^{A_cl h} at h = 10 ms (the loop's fastest
// modes are slower; trapezoid rule) until every response has decayed to 1e-5 of its peak (the
// L1 norm's tail left out is then below 1e-5 of it; a step response's peak comes before).
constexpr double kResponseStep = 0.01, kResponseLongest = 2000.0;  // [s]
// One column per input: up to 7 (the wind on two axes, the noise through the gain on two, with
// integral action the noise on the two integrators, the payload). A fixed maximum of 5 columns
// here overflowed into the stack with all of them declared (session 17): the loop's gravity read 0
// and the tightening came out as the noise alone.
using Inputs = Eigen::Matrix<double, 10, Eigen::Dynamic>;

std::vector<Gains> peak_gains(const ReferenceLoop& loop, const Inputs& inputs) {
  const Matrix10 propagator = (loop.closed * kResponseStep).exp();
  std::vector<Gains> out(static_cast<std::size_t>(inputs.cols()));
  Inputs impulse = inputs, step = Inputs::Zero(10, inputs.cols());
  auto add = [&](double weight) {
    for (Eigen::Index k = 0; k < inputs.cols(); ++k) {
      Gains& g = out[static_cast<std::size_t>(k)];
      g.any.angles += weight * kResponseStep * impulse.col(k).head<4>().cwiseAbs();
      g.any.torque += weight * kResponseStep * (loop.gain * impulse.col(k)).cwiseAbs();
      g.step.take_max({step.col(k).head<4>().cwiseAbs(), (loop.gain * step.col(k)).cwiseAbs()});
    }
  };
  const double peak = impulse.colwise().norm().maxCoeff();
  add(0.5);
  for (double t = 0.0; t < kResponseLongest && impulse.colwise().norm().maxCoeff() > 1e-5 * peak; t += kResponseStep) {
    const Inputs next = propagator * impulse;
    step += 0.5 * kResponseStep * (impulse + next);
    impulse = next;
    add(1.0);
  }
  return out;
}

// The payload error's step response is the linear loop's at x_v, while the true crane comes to
// rest off x_v by the offset itself (6 deg of pitch at 110 deg for 5 % of 5.25 kg) and its loop
// is sampled: the nonlinear crane's peaks came within 6 % of the linear ones over the certified
// pitch range (tests/test_tightening.cpp, APayloadErrorMovesTheNonlinearCrane...); 10 % is added.
constexpr double kNonlinearAllowance = 0.1;

// The finer pitch grid between a kept 1 deg sample and a neighbour the stability margin leaves out.
constexpr double kRefineStep = 0.05 * kDeg;

// What the declared uncertainty can do to that loop at applied pitch v3 (yaw 0), every source at
// its bound, through the loop linearised at x_v with the true payload (reference_loop; with
// integral action the augmented loop, which leaves no offset at rest):
//  - a horizontal force F = wind mean + gust on the load, in any direction and with any time
//    course: [0; M^-1 J^T F] per horizontal axis;
//  - angle and rate noise, of any time course: u = -K (x + n - x_v) + u_eq, the loop sees the
//    input -K n, each |(K n)_j| <= sum_k |K_jk| n_k, through the input's column of B; with
//    integral action the integrator also sums the measured pitch and yaw, xi' = theta + n - v:
//    the angle noise enters the xi rows too, one column each at its bound;
//  - the payload's measurement error, constant through a lift: the feed-forward u_eq holds the
//    measured weight, the plant carries the true one, so the loop sees a vertical force
//    (true - measured) g on the load, a step when the load is taken up.
Response disturbed(const Controller& controller, double truth, const DeclaredUncertainty& u, double pitch) {
  const ReferenceLoop loop = reference_loop(LoopPlant{controller, truth}, pitch);
  const Vector4 q(0.0, 0.0, pitch, 0.0);
  const Eigen::LLT<Matrix4> M(mass_matrix(loop.plant, q));
  const Matrix34 J = load_jacobian(loop.plant, q);
  Vector8 noise;
  noise << Vector4::Constant(u.noise_angle), Vector4::Constant(u.noise_rate);
  const Vector2 noise_input = loop.gain.leftCols<8>().cwiseAbs() * noise;
  const double force = u.wind_mean + u.wind_gust;
  const double payload_force = (1.0 + kNonlinearAllowance) * std::abs(truth - controller.model.parameters.payload_mass) * loop.plant.parameters.gravity;
  // Each source at its bound, one column each; only those the site declares.
  enum Kind { wind, noise_through_gain, payload };
  std::vector<Kind> kinds;
  Inputs inputs(10, 0);
  auto add = [&](Kind kind, const Eigen::Matrix<double, 10, 1>& column) {
    inputs.conservativeResize(Eigen::NoChange, inputs.cols() + 1);
    inputs.rightCols<1>() = column;
    kinds.push_back(kind);
  };
  auto load_force = [&](int axis, double bound) {
    Eigen::Matrix<double, 10, 1> column = Eigen::Matrix<double, 10, 1>::Zero();
    column.segment<4>(4) = M.solve(J.transpose() * (bound * Vector3::Unit(axis)));
    return column;
  };
  if (force > 0.0)
    for (int axis = 0; axis < 2; ++axis) add(wind, load_force(axis, force));
  for (int i = 0; i < 2; ++i)
    if (noise_input(i) > 0.0) add(noise_through_gain, loop.input.col(i) * noise_input(i));
  if (controller.integral.enabled && u.noise_angle > 0.0)
    for (int i = 0; i < 2; ++i) add(noise_through_gain, u.noise_angle * Eigen::Matrix<double, 10, 1>::Unit(8 + i));
  if (payload_force > 0.0) add(payload, load_force(2, payload_force));
  Response r, wind_response;
  if (inputs.cols() == 0) return r;
  const std::vector<Gains> g = peak_gains(loop, inputs);
  for (std::size_t k = 0; k < g.size(); ++k) (kinds[k] == wind ? wind_response : r) += kinds[k] == payload ? g[k].step : g[k].any;
  // The swing's L1 gain covers a gust at the loop's swing frequency, which pumps the load beyond
  // the pendulum's step bound 2 atan(F / (m g)) wherever the loop damps the swing little (4.7 deg
  // for 1 N at 75 deg on the paper's crane against 3.3). That bound stays a floor: it is the
  // nonlinear pendulum's, while the L1 gain is the linearised loop's.
  if (force > 0.0) wind_response.angles.head<2>() = wind_response.angles.head<2>().cwiseMax(2.0 * std::atan(force / (truth * loop.plant.parameters.gravity)));
  r += wind_response;
  // The commanded torque also carries -K n itself, beyond the loop's response to it.
  r.torque += noise_input;
  return r;
}

// The measured payloads the runtime may be told, a geometric grid over the declared range (ends
// included, neighbours at most 25 % apart; the nominal payload alone without a range), and per
// measurement the true payloads at the ends of its error, measured = true (1 + e), |e| <= a.
std::vector<double> measured_payloads(const Site& site) {
  if (!site.payload.declared) return {site.crane.payload_mass};
  const double lo = site.payload.lo, hi = site.payload.hi;
  const int cells = hi > lo ? static_cast<int>(std::ceil(std::log(hi / lo) / std::log(1.25))) : 0;
  std::vector<double> out;
  for (int i = 0; i <= cells; ++i) out.push_back(cells == 0 ? lo : lo * std::pow(hi / lo, static_cast<double>(i) / cells));
  return out;
}

}  // namespace

DisturbanceOffsets disturbance_offsets(const Site& site, const Controller& controller, double truth, double theta3v) {
  const Response r = disturbed(controller, truth, site.uncertainty, theta3v);
  return {r.angles, r.torque};
}

ConstraintTightening tightening_for(const Site& site) {
  ConstraintTightening t;
  const DeclaredUncertainty& u = site.uncertainty;
  const double accuracy = site.payload.declared ? site.payload.accuracy : 0.0;
  if (!u.declared() && accuracy == 0.0) return t;
  const CraneParameters& c = site.crane;
  const double noise = u.noise_angle;

  // The loops the runtime may close: per measured payload its controller, on the plants with the
  // lightest and the heaviest true payload the measurement stands for.
  const bool schedule = schedules_gain(site);
  std::vector<LoopPlant> loops;
  for (const double measured : measured_payloads(site)) {
    const Controller k = design_controller(site, measured, schedule);
    if (accuracy == 0.0) loops.push_back({k, measured});
    else
      for (const double e : {accuracy, -accuracy}) loops.push_back({k, measured / (1.0 + e)});
  }

  // Pitch, yaw and torque: the peak offsets of the loop's response (disturbed), the largest over
  // the loops, at every pitch where the loop is certified (the governor applies no other,
  // docs/erg.md). The pitch limits see it near the ends of the range (within 20 deg), a yaw range,
  // the obstacles and the torque limits anywhere in it.
  // Near 90 deg the loop is barely damped (the certified gap) and the gain grows without bound
  // as the decay rate falls: there the stability margin is raised until the largest tip offset
  // is at most twice the median one, and the largest swing answer at most half of limits.swing
  // (three quarters where the median pitch's answer is more than half or half keeps no pitch; a
  // median beyond is refused): the motion keeps at least half of the limit, or a quarter.
  // This leaves the lightly damped pitches out of the certified range (the governor crosses them
  // as it crosses the gap).
  struct Sample {
    double pitch, decay, tip, swing;
    Response response;
  };
  auto sample_at = [&](double pitch) {
    Sample s{pitch, std::numeric_limits<double>::infinity(), 0.0, 0.0, {}};
    for (const LoopPlant& l : loops) s.decay = std::min(s.decay, continuous_decay_rate(l, pitch));
    if (s.decay < site.compiler.stability_margin) return s;
    for (const LoopPlant& l : loops) s.response.take_max(disturbed(l.controller, l.true_payload, u, pitch));
    // The tip moves L dp along the boom's pitch circle and L sin(theta3) dy around the mast.
    s.tip = c.boom_length * std::hypot(s.response.angles(2), std::sin(pitch) * s.response.angles(3));
    s.swing = s.response.angles.head<2>().maxCoeff();
    return s;
  };
  const double ceiling = pitch_ceiling(site);
  std::vector<Sample> samples;
  for (double pitch = site.limits.pitch_min; pitch <= ceiling + 1e-12; pitch += kDeg)
    if (Sample s = sample_at(pitch); s.decay >= site.compiler.stability_margin) samples.push_back(s);
  double pitch_end = 0.0, yaw_any = 0.0, tip_any = 0.0, swing_any = 0.0;
  Vector2 torque_any = Vector2::Zero();
  auto take = [&](const Sample& s) {
    if (s.pitch - site.limits.pitch_min <= 20.0 * kDeg || site.limits.pitch_max - s.pitch <= 20.0 * kDeg)
      pitch_end = std::max(pitch_end, s.response.angles(2));
    yaw_any = std::max(yaw_any, s.response.angles(3));
    tip_any = std::max(tip_any, s.tip);
    swing_any = std::max(swing_any, s.swing);
    torque_any = torque_any.cwiseMax(s.response.torque);
  };
  if (!samples.empty()) {
    auto median = [&](double Sample::*field) {
      std::vector<double> values;
      for (const Sample& s : samples) values.push_back(s.*field);
      std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
      return values[values.size() / 2];
    };
    const double tip_budget = 2.0 * median(&Sample::tip), swing_median = median(&Sample::swing);
    const double half = 0.5 * site.limits.swing - noise, most = (1.0 - kTightRoom) * site.limits.swing - noise;
    if (swing_median > most)
      throw InputError(site.path + ": uncertainty: the declared uncertainty swings the load " + number_text((swing_median + noise) / kDeg, "%.3g") +
                       " deg at the median pitch, more than " + number_text(100.0 * (1.0 - kTightRoom), "%g") + " % of limits.swing (" +
                       number_text(site.limits.swing / kDeg, "%.3g") + " deg): declare less uncertainty, or measure it");
    // Drop the least damped pitches while any kept one exceeds a budget. The swing answer need
    // not fall as the damping rises (with integral action the least damped mode is the
    // integrator's), so where half of the limit keeps no pitch three quarters are tried.
    std::vector<Sample> by_decay = samples;
    std::sort(by_decay.begin(), by_decay.end(), [](const Sample& a, const Sample& b) { return a.decay < b.decay; });
    auto first_kept = [&](double swing_budget) {
      for (std::size_t i = by_decay.size(); i-- > 0;)
        if (by_decay[i].tip > tip_budget || by_decay[i].swing > swing_budget) return i + 1;
      return std::size_t{0};
    };
    std::size_t first = swing_median <= half ? first_kept(half) : by_decay.size();
    if (first == by_decay.size()) first = first_kept(most);
    if (first == by_decay.size())
      throw InputError(site.path + ": uncertainty: the declared uncertainty leaves no pitch where the inner loop damps it enough "
                       "(the best damped pitch still moves the boom's tip more than twice the median, or swings the load beyond the budget)");
    if (first > 0) t.stability_margin = 0.5 * (by_decay[first - 1].decay + by_decay[first].decay);
    const double margin = std::max(site.compiler.stability_margin, t.stability_margin);
    // Every grid pitch the margin keeps, and between a kept one and a grid neighbour it does not
    // keep (or the range's ceiling) every 0.05 deg it certifies: the answer grows steeply towards
    // the least damped pitches, and the 1 deg grid alone missed 6 % of the swing there. These
    // may exceed the budget a little; the margin is not raised again for them (where the answer
    // lies near the budget at every pitch, as for 1 N on the paper's crane, that would climb to
    // the best damped pitch), they only count in the tightening.
    for (const Sample& g : samples) {
      if (g.decay < margin) continue;
      take(g);
      for (const double side : {-1.0, 1.0}) {
        const double reach = side > 0.0 ? std::min(kDeg, ceiling - g.pitch) : std::min(kDeg, g.pitch - site.limits.pitch_min);
        const bool neighbour_kept = std::any_of(samples.begin(), samples.end(), [&](const Sample& o) {
          return std::abs(o.pitch - (g.pitch + side * kDeg)) < 1e-9 && o.decay >= margin;
        });
        if (reach <= 0.0 || (reach == kDeg && neighbour_kept)) continue;
        for (double d = kRefineStep; d < reach + 1e-12; d += kRefineStep)
          if (const Sample r = sample_at(g.pitch + side * d); r.decay >= margin) take(r);
      }
    }
  }
  // Noise on the angles adds its bound once: the governor may believe the swing that much smaller.
  t.swing = swing_any + noise;
  if (t.swing >= site.limits.swing)
    throw InputError(site.path + ": uncertainty: the swing margin for the declared uncertainty (" + number_text(t.swing / kDeg, "%.3g") +
                     " deg) leaves nothing of limits.swing (" + number_text(site.limits.swing / kDeg, "%.3g") + " deg)");
  t.pitch = pitch_end + noise;
  t.yaw = site.limits.yaw_min ? yaw_any + noise : 0.0;
  if (2.0 * t.pitch >= site.limits.pitch_max - site.limits.pitch_min)
    throw InputError(site.path + ": uncertainty: the pitch margin for the declared uncertainty (" + number_text(t.pitch / kDeg, "%.3g") +
                     " deg off each end) leaves no pitch range");
  if (site.limits.yaw_min && 2.0 * t.yaw >= *site.limits.yaw_max - *site.limits.yaw_min)
    throw InputError(site.path + ": uncertainty: the yaw margin for the declared uncertainty (" + number_text(t.yaw / kDeg, "%.3g") +
                     " deg off each end) leaves no yaw range");
  const std::optional<double> torque_limits[2] = {site.limits.torque_u3, site.limits.torque_u4};
  for (int i = 0; i < 2; ++i) {
    if (!torque_limits[i]) continue;
    (i == 0 ? t.torque_u3 : t.torque_u4) = torque_any(i);
    if (torque_any(i) >= *torque_limits[i])
      throw InputError(site.path + ": uncertainty: the torque margin for the declared uncertainty (" + number_text(torque_any(i), "%.3g") +
                       " N m) leaves nothing of limits.torque." + (i == 0 ? "u3" : "u4") + " (" + number_text(*torque_limits[i], "%g") + " N m)");
  }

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
  // The boom itself, the hook block at its tip and the ballast arm (shorter, behind the pivot)
  // move with it: by at most the tip's offset and its noise, L |(dp, sin(theta3) dy)| + L sqrt(2) n.
  t.body_clearance = tip_any + std::sqrt(2.0) * c.boom_length * noise;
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
  s.bodies.boom_clearance += t.body_clearance;
  s.bodies.hook_clearance += t.body_clearance;
  s.bodies.ballast_clearance += t.body_clearance;
  if (s.limits.torque_u3) *s.limits.torque_u3 -= t.torque_u3;
  if (s.limits.torque_u4) *s.limits.torque_u4 -= t.torque_u4;
  s.compiler.stability_margin = std::max(s.compiler.stability_margin, t.stability_margin);
  // The LQR design point must stay inside the range it is designed for.
  s.controller.design_pitch = std::clamp(s.controller.design_pitch, s.limits.pitch_min, s.limits.pitch_max);
  return s;
}

std::vector<std::string> tightening_warnings(const Site& site, const ConstraintTightening& t) {
  std::vector<std::string> out;
  // What is left of a declared width after taking `taken` off it, in the width's unit.
  auto check = [&](const char* field, double declared, double taken, double scale, const char* unit, const char* what) {
    if (declared <= 0.0 || taken <= 0.0 || declared - taken >= kTightRoom * declared) return;
    out.push_back(site.path + ": uncertainty: the tightening leaves " + number_text((declared - taken) * scale, "%.3g") + " " + unit +
                  " of " + field + " (" + number_text(declared * scale, "%.3g") + " " + unit + ", less than " +
                  number_text(100.0 * kTightRoom, "%g") + " %): " + what + "; declare less uncertainty, or measure it");
  };
  check("limits.swing", site.limits.swing, t.swing, 1.0 / kDeg, "deg", "the governor keeps the load so near rest that most lifts stall");
  check("limits.pitch's range", site.limits.pitch_max - site.limits.pitch_min, 2.0 * t.pitch, 1.0 / kDeg, "deg",
        "few targets stay inside the tightened pitch range");
  if (site.limits.yaw_min)
    check("limits.yaw's range", *site.limits.yaw_max - *site.limits.yaw_min, 2.0 * t.yaw, 1.0 / kDeg, "deg",
          "few targets stay inside the tightened yaw range");
  if (site.limits.torque_u3) check("limits.torque.u3", *site.limits.torque_u3, t.torque_u3, 1.0, "N m", "the boom may not move at all");
  if (site.limits.torque_u4) check("limits.torque.u4", *site.limits.torque_u4, t.torque_u4, 1.0, "N m", "the slew may not move at all");
  return out;
}

}  // namespace boomgov
