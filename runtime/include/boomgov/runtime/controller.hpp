#pragma once
// The pre-stabilising inner loop u = -K (x - x_v) + u_eq(v) (paper eq 20), with the gravity
// compensation evaluated at the applied reference v (the paper prints it at pi/3 only), and
// optionally integral action (LQI, docs/erg.md "Integral action"):
//   u = -K (x - x_v) - K_i xi + u_eq(v),   xi(k+1) = clamp(xi(k) + T (theta - v)),
// theta = (theta3, theta4). The integrator state xi belongs to the loop that runs the controller
// (docs/api.md): the Controller is plain data and const; integrate() advances the loop's xi.

#include <algorithm>

#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/gain_schedule.hpp"

namespace boomgov {

// The augmented state (x, xi3, xi4) of a loop with integral action.
using Vector10 = Eigen::Matrix<double, 10, 1>;
using Matrix10 = Eigen::Matrix<double, 10, 10>;

// Integral action on the pitch and yaw tracking errors (controller.integral in the site file).
struct IntegralAction {
  bool enabled = false;
  Matrix2 gain = Matrix2::Zero();  // fixed K_i (with the fixed K); the schedule's when K is scheduled
  double limit = 0.0;              // anti-windup clamp: |xi_i| <= limit [rad s]
  double period = 0.0;             // control period T the integrator advances by [s]
};

struct Controller {
  CraneModel model;       // the design model: gives u_eq
  Matrix28 gain = Matrix28::Zero();  // fixed K, used when the schedule is empty
  GainSchedule schedule;  // K(theta3v) when gain scheduling is on
  IntegralAction integral;

  Matrix28 gain_at(double theta3) const {
    return schedule.empty() ? gain : interpolate_gain(schedule, theta3);
  }
  Matrix2 integral_gain_at(double theta3) const {
    return schedule.empty() || schedule.integral_gains.empty() ? integral.gain : interpolate_integral_gain(schedule, theta3);
  }
  Vector2 torque(const Vector8& x, const Vector2& applied_reference) const {
    return -gain_at(applied_reference(0)) * (x - equilibrium_state(applied_reference)) +
           equilibrium_input(model, applied_reference(0));
  }
  // With the loop's integrator state xi (ignored, and the same as torque(x, v), when integral
  // action is off).
  Vector2 torque(const Vector8& x, const Vector2& applied_reference, const Vector2& xi) const {
    if (!integral.enabled) return torque(x, applied_reference);
    return torque(x, applied_reference) - integral_gain_at(applied_reference(0)) * xi;
  }
  // xi after one control period from the sample x (forward Euler, as a digital controller
  // integrates; the loop certificate and the governor's prediction use the same update), each
  // component clamped to +-limit (anti-windup). Unchanged when integral action is off.
  Vector2 integrate(const Vector2& xi, const Vector8& x, const Vector2& applied_reference) const noexcept {
    if (!integral.enabled) return xi;
    Vector2 next = xi + integral.period * (Vector2(x(2), x(3)) - applied_reference);
    for (int i = 0; i < 2; ++i) next(i) = std::clamp(next(i), -integral.limit, integral.limit);
    return next;
  }
};

}  // namespace boomgov
