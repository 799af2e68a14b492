#pragma once

// Max-det LMI solver for the ERG's Lyapunov matrices (design time, one block of
// a decoupled linear closed loop). Failure is reported in the result.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace boomgov {

// maximise log det Q over symmetric Q (n x n) subject to
//   A Q + Q A^T + 2 alpha Q <= 0   (V = x^T Q^-1 x decreases at rate 2 alpha)
//   e^T Q e <= bound               (only when direction e is given)
//   Q <= q_max I
// A must be n x n with A + alpha I Hurwitz (otherwise the problem is reported
// infeasible); alpha >= 0, bound > 0, q_max > 0.
//   and A_k Q + Q A_k^T + 2 alpha Q <= 0 for every A_k in `also` (one common Q for several
//   loops: the pitch table's interval ends, docs/erg.md "Lyapunov sets over the pitch range")
struct MaxDetProblem {
  Eigen::MatrixXd A;
  std::vector<Eigen::MatrixXd> also;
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
  // Bound on log det suboptimality: (upper bound on max log det from the dual
  // point Z_k = tau F_k^-1 of the final central point) - log det Q. On the exact
  // central path this is mu * (sum of LMI sizes); unlike that formula it stays
  // valid when rounding leaves the point slightly off the path.
  double duality_gap = 0.0;
  double newton_decrement = 0.0;  // at the final central point, of (1/mu) (-log det Q) + barrier
};

struct MaxDetResult {
  Eigen::MatrixXd Q;
  double log_det = 0.0;
  MaxDetCertificate certificate;
  int newton_iterations = 0;  // over all barrier steps
  // The feasibility entries of the certificate hold exactly as evaluated (no
  // tolerance) and duality_gap <= 1e-4 (1 + |log_det|). The path is followed
  // until mu * (sum of LMI sizes + 1) < 1e-8 (1 + |log det|); well-conditioned
  // problems (the crane blocks) end there, badly conditioned ones stop earlier
  // where rounding stops improving the gap, and the message says so.
  bool ok = false;
  std::string message;
};

// Primal barrier method with Newton centering (analytic gradient and Hessian,
// solved as a least-squares problem for accuracy) and a predictor step along
// the central path, in coordinates whitened by the Lyapunov solution of
// (A + alpha I) Q0 + Q0 (A + alpha I)^T = -I. The returned Q is pulled slightly
// towards that interior point when it buys a Lyapunov slack well above
// rounding for at most a tenth of the gap. Cost for n = 4: ~35 Newton steps.
MaxDetResult solve_max_det(const MaxDetProblem& problem);

}  // namespace boomgov
