#pragma once
// The pre-stabilising inner loop u = -K (x - x_v) + u_eq(v) (paper eq 20), with the gravity
// compensation evaluated at the applied reference v (the paper prints it at pi/3 only).

#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/gain_schedule.hpp"

namespace boomgov {

struct Controller {
  CraneModel model;       // the design model: gives u_eq
  Matrix28 gain = Matrix28::Zero();  // fixed K, used when the schedule is empty
  GainSchedule schedule;  // K(theta3v) when gain scheduling is on

  Matrix28 gain_at(double theta3) const {
    return schedule.empty() ? gain : interpolate_gain(schedule, theta3);
  }
  Vector2 torque(const Vector8& x, const Vector2& applied_reference) const {
    return -gain_at(applied_reference(0)) * (x - equilibrium_state(applied_reference)) +
           equilibrium_input(model, applied_reference(0));
  }
};

}  // namespace boomgov
