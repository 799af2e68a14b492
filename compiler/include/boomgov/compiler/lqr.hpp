#pragma once
// LQR design of the inner loop (paper section 3.1) and the optional gain schedule over theta3v.

#include <string>
#include <vector>

#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/gain_schedule.hpp"

namespace boomgov {

struct LqrWeights {
  Vector8 state = (Vector8() << 1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3).finished();  // diag Q
  Vector2 input = Vector2(1.0, 1.0);                                               // diag R
};

struct LqrDesign {
  Matrix28 K = Matrix28::Zero();
  double theta3 = 0.0;             // design point theta3v [rad]
  double relative_residual = 0.0;  // of the Riccati equation
  bool ok = false;
  std::string message;
};

// K of the linearisation at the equilibrium with pitch theta3 (yaw does not enter).
LqrDesign design_lqr(const CraneModel& model, double theta3, const LqrWeights& weights);

// Grid of about `count` points over [theta3_min, theta3_max], symmetric about pi/2 and without
// points closer than `exclusion` to it: there the radial swing cannot be influenced by pitch (the coupling
// m l L cos theta3 vanishes) and no stabilising LQR exists. Returns false with a message if a
// design fails.
bool design_gain_schedule(const CraneModel& model, const LqrWeights& weights, double theta3_min,
                          double theta3_max, int count, double exclusion, GainSchedule& schedule,
                          std::string& error);

}  // namespace boomgov
