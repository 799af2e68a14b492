#pragma once

// Max-det LMI solver for the ERG's Lyapunov matrices (design time, one block of
// a decoupled linear closed loop). Failure is reported in the result.

#include <optional>
#include <string>

#include <Eigen/Dense>

namespace boomgov {

// maximise log det Q over symmetric Q (n x n) subject to
//   A Q + Q A^T + 2 alpha Q <= 0   (V = x^T Q^-1 x decreases at rate 2 alpha)
//   e^T Q e <= bound               (only when direction e is given)
//   Q <= q_max I
// A must be n x n with A + alpha I Hurwitz (otherwise the problem is reported
// infeasible); alpha >= 0, bound > 0, q_max > 0.
struct MaxDetProblem {
  Eigen::MatrixXd A;
  double alpha = 0.0;
  std::optional<Eigen::VectorXd> direction;
  double bound = 1.0;
  double q_max = 1.0;
};

// Evaluated on the returned Q in the problem's own coordinates.
struct MaxDetCertificate {
  double lyapunov_max_eigenvalue = 0.0;  // max eig of A Q + Q A^T + 2 alpha Q (must be <= 0)
  double bound_margin = 0.0;             // t - e^T Q e (>= 0), +inf if no direction
  double q_max_margin = 0.0;             // min eig of q_max I - Q (>= 0)
  double q_min_eigenvalue = 0.0;         // min eig of Q (> 0)
  double duality_gap = 0.0;              // mu * (sum of LMI sizes) at the final central point: bound on log det suboptimality
  double newton_decrement = 0.0;         // at the final point, of the centering function (1/mu) (-log det Q) + barrier
};

struct MaxDetResult {
  Eigen::MatrixXd Q;
  double log_det = 0.0;
  MaxDetCertificate certificate;
  int newton_iterations = 0;  // over all barrier steps
  bool ok = false;            // converged and every certificate entry holds exactly (no tolerance)
  std::string message;
};

// Primal barrier method with Newton centering (analytic gradient and Hessian,
// solved as a least-squares problem for accuracy), in coordinates whitened by
// the Lyapunov solution of (A + alpha I) Q0 + Q0 (A + alpha I)^T = -I.
MaxDetResult solve_max_det(const MaxDetProblem& problem);

}  // namespace boomgov
