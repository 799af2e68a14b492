#include "boomgov/compiler/lqr.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "boomgov/compiler/riccati.hpp"

namespace boomgov {

AugmentedLinearization augmented_linearization(const CraneModel& model, double theta3) {
  const Linearization lin = linearize_at_equilibrium(model, Vector2(theta3, 0.0));
  AugmentedLinearization out;
  out.A.topLeftCorner<8, 8>() = lin.A;
  out.A(8, 2) = 1.0;  // xi3' = theta3 - v3
  out.A(9, 3) = 1.0;  // xi4' = theta4 - v4
  out.B.topRows<8>() = lin.B;
  return out;
}

LqrDesign design_lqr(const CraneModel& model, double theta3, const LqrWeights& weights) {
  // With integral action the Riccati equation is that of the augmented (x, xi) linearisation,
  // its gain [K K_i] (docs/erg.md eq I3); without, of x alone.
  Eigen::MatrixXd A, B, Q;
  if (weights.integral) {
    const AugmentedLinearization lin = augmented_linearization(model, theta3);
    Eigen::Matrix<double, 10, 1> q;
    q << weights.state, *weights.integral;
    A = lin.A, B = lin.B, Q = q.asDiagonal();
  } else {
    const Linearization lin = linearize_at_equilibrium(model, Vector2(theta3, 0.0));
    A = lin.A, B = lin.B, Q = weights.state.asDiagonal();
  }
  const Eigen::MatrixXd R = weights.input.asDiagonal();
  const RiccatiResult care = solve_care(A, B, Q, R);
  LqrDesign design;
  design.theta3 = theta3;
  design.relative_residual = care.relative_residual;
  design.ok = care.ok;
  design.message = care.message;
  if (care.ok) {
    design.K = care.K.leftCols(8);
    if (weights.integral) design.K_i = care.K.rightCols(2);
  }
  return design;
}

bool design_gain_schedule(const CraneModel& model, const LqrWeights& weights, double theta3_min,
                          double theta3_max, int count, double exclusion, GainSchedule& schedule,
                          std::string& error) {
  schedule = {};
  if (count < 2 || !(theta3_max > theta3_min)) {
    error = "gain schedule needs at least 2 points over an increasing pitch range";
    return false;
  }
  // Nodes placed symmetrically about pi/2 (at pi/2 -+ (exclusion + i h)), so that the
  // interpolated swing gain, which changes sign across the horizontal boom, does so at pi/2
  // itself: asymmetric nodes leave a sliver just past 90 deg where the loop is unstable.
  const double half_pi = std::numbers::pi / 2.0;
  const double spacing = (theta3_max - theta3_min) / (count - 1);
  std::vector<double> grid;
  for (double t = half_pi - std::max(exclusion, 0.5 * spacing); t > theta3_min; t -= spacing) grid.push_back(t);
  grid.push_back(theta3_min);
  std::reverse(grid.begin(), grid.end());
  for (double t = half_pi + std::max(exclusion, 0.5 * spacing); t < theta3_max; t += spacing) grid.push_back(t);
  grid.push_back(theta3_max);
  for (const double theta3 : grid) {
    if (std::abs(theta3 - half_pi) < exclusion) continue;
    const LqrDesign design = design_lqr(model, theta3, weights);
    if (!design.ok) {
      error = "LQR design failed at theta3 = " + std::to_string(theta3) + " rad: " + design.message;
      return false;
    }
    schedule.theta3.push_back(theta3);
    schedule.gains.push_back(design.K);
    if (weights.integral) schedule.integral_gains.push_back(design.K_i);
  }
  return true;
}

}  // namespace boomgov
