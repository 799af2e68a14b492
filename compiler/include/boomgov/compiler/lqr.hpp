#pragma once
// LQR design of the inner loop (paper section 3.1) and the optional gain schedule over theta3v.

#include <optional>
#include <string>
#include <vector>

#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/gain_schedule.hpp"

namespace boomgov {

struct LqrWeights {
  Vector8 state = (Vector8() << 1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3).finished();  // diag Q
  Vector2 input = Vector2(1.0, 1.0);                                               // diag R
  // Integral action (LQI): the weights of xi = int (theta3 - v3, theta4 - v4) dt; the LQR is then
  // designed on the augmented state (x, xi) (docs/erg.md, "Integral action").
  std::optional<Vector2> integral;
};

struct LqrDesign {
  Matrix28 K = Matrix28::Zero();
  Matrix2 K_i = Matrix2::Zero();   // with LqrWeights::integral: u = -K (x - x_v) - K_i xi + u_eq
  double theta3 = 0.0;             // design point theta3v [rad]
  double relative_residual = 0.0;  // of the Riccati equation
  bool ok = false;
  std::string message;
};

// K of the linearisation at the equilibrium with pitch theta3 (yaw does not enter); with
// integral weights, [K K_i] of the augmented linearisation (augmented_linearization).
LqrDesign design_lqr(const CraneModel& model, double theta3, const LqrWeights& weights);

// The linearisation at rest augmented with the integrator xi' = (theta3 - v3, theta4 - v4):
// A_a = [A 0; C 0], B_a = [B; 0], C = the rows of theta3, theta4 (10 states: x, then xi3, xi4).
struct AugmentedLinearization {
  Eigen::Matrix<double, 10, 10> A = Eigen::Matrix<double, 10, 10>::Zero();
  Eigen::Matrix<double, 10, 2> B = Eigen::Matrix<double, 10, 2>::Zero();
};
AugmentedLinearization augmented_linearization(const CraneModel& model, double theta3);

// Grid of about `count` points over [theta3_min, theta3_max], symmetric about pi/2 and without
// points closer than `exclusion` to it: there the radial swing cannot be influenced by pitch (the coupling
// m l L cos theta3 vanishes) and no stabilising LQR exists. With integral weights every node
// also gets its K_i (schedule.integral_gains). Returns false with a message if a
// design fails.
bool design_gain_schedule(const CraneModel& model, const LqrWeights& weights, double theta3_min,
                          double theta3_max, int count, double exclusion, GainSchedule& schedule,
                          std::string& error);

}  // namespace boomgov
