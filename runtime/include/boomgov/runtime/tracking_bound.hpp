#pragma once
// How far the boom may lag behind the applied pitch before the inner loop can no longer hold the
// load (docs/erg.md, "Tracking bound"; session 8's red team). With v held the pitch torque is
// u3 = u_eq3(v) - K_33(v) e + ..., e = theta3 - v3, while the boom at v + e needs u_eq3(v + e):
// the net torque -K_33 e - (u_eq3(v + e) - u_eq3(v)) restores e only while the secant stiffness
// K_33 + (u_eq3(v + e) - u_eq3(v)) / e stays positive. A heavy load (or a weak pitch weight)
// makes it change sign 20-30 deg from v: the nonlinear loop has a second rest there, where the
// certificate of the loop linearised at x_v says nothing, and the governor, whose level sets
// allowed the lag, held v while the swing grew past its limit. The bound E(v) is the largest
// error up to which the secant stiffness keeps at least half of the loop's linear stiffness
// K_33 + du_eq3/dtheta3 (gravity's part of it is negative below 90 deg) on both sides; beyond 90
// deg it also stays within 20 % of it: there gravity restores the boom, a heavy one on a weak
// gain is a lightly damped pendulum around a held v, and with half the stiffness it overshot v by
// as much as v had led, where the level sets no longer describe it (session 12's red team,
// B1-B6). The governor adds E(v)^2 - V_pitch(x - x_v) to its margin (V_pitch >= e^2), so v never
// leads the boom by more than E.

#include <vector>

#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/controller.hpp"

namespace boomgov {

class TrackingBound {
 public:
  static constexpr double kStep = 0.017453292519943295;       // 1 deg: the grid over the pitch limits
  static constexpr double kErrorStep = 0.004363323129985824;  // 0.25 deg: the error searched
  static constexpr double kMaxError = 0.5235987755982988;     // 30 deg: the bound's cap
  static constexpr double kStiffnessShare = 0.5;              // the share of the linear stiffness the secant keeps
  static constexpr double kStiffnessTolerance = 0.2;          // beyond 90 deg: how far it may move from it

  // Sized for [theta3_min, theta3_max] (allocates); compute() fills it.
  TrackingBound(double theta3_min, double theta3_max);
  // E on the grid for this controller (its gain and u_eq with its payload): allocates nothing.
  void compute(const Controller& controller) noexcept;
  // E(theta3v): the smaller of the two grid values around it (the ends beyond the grid).
  double at(double theta3v) const noexcept;
  // The margin's term E(v)^2 - V_pitch(x - x_v, xi), V_pitch the form of `set`'s stand-alone
  // constraint `pitch_constraint` (theta3 <= pitch_max).
  double margin(const ConstraintSet& set, std::size_t pitch_constraint, const Vector8& x, const Vector2& xi,
                const Vector2& v) const noexcept {
    const double bound = at(v(0));
    return bound * bound - set.lyapunov_form(pitch_constraint, x, xi, v);
  }

 private:
  double theta3_min_ = 0.0;
  std::vector<double> bound_;
};

}  // namespace boomgov
