#include "boomgov/compiler/maxdet_lmi.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>

#include "boomgov/compiler/riccati.hpp"

namespace boomgov {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInitialMu = 1.0;
constexpr double kMuReduction = 10.0;
constexpr double kRelativeGapTolerance = 1e-8;
// Centering error costs about mu * decrement^2 / 2 in log det, against a gap of
// mu * (sum of LMI sizes), and the reported gap comes from a dual point that
// does not need exact centrality. Rounding in the nearly singular active LMI
// puts a floor under the decrement that rises as mu falls; below
// kAcceptableDecrement a step that no longer halves it ends the centering.
constexpr double kCenteredDecrement = 1e-5;
constexpr double kAcceptableDecrement = 0.1;
// Accepted certified gap, relative to 1 + |log det Q|, when rounding stops the
// path short of kRelativeGapTolerance (ill-conditioned problems).
constexpr double kAcceptedGap = 1e-4;
constexpr double kLyapunovMargin = 1e-13;  // wanted Lyapunov slack relative to |A + alpha I| |Q| (~500 eps)
constexpr double kMarginShareOfGap = 0.1;
constexpr double kMaxBlend = 1e-3;
constexpr double kQuadraticDecrement = 0.25;      // full Newton steps are feasible and converge quadratically
constexpr double kArmijoFraction = 0.01;
constexpr int kMaxNewtonPerCentering = 150;  // the first centering starts far from the path
constexpr int kMaxNewtonTotal = 600;
constexpr int kMaxBacktracks = 60;

// F(x) = constant + sum_i x_i coefficients[i], to be kept positive definite.
struct AffineLmi {
  MatrixXd constant;
  std::vector<MatrixXd> coefficients;

  MatrixXd at(const VectorXd& x) const {
    MatrixXd F = constant;
    for (std::size_t i = 0; i < coefficients.size(); ++i) F += x(static_cast<Eigen::Index>(i)) * coefficients[i];
    return F;
  }
  Eigen::Index size() const { return constant.rows(); }
};

// Orthonormal (Frobenius) basis of the symmetric n x n matrices, so that the
// coordinates of P are equally scaled.
std::vector<MatrixXd> symmetric_basis(Eigen::Index n) {
  std::vector<MatrixXd> basis;
  const double off_diagonal = std::sqrt(0.5);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i; j < n; ++j) {
      MatrixXd E = MatrixXd::Zero(n, n);
      if (i == j) {
        E(i, i) = 1.0;
      } else {
        E(i, j) = E(j, i) = off_diagonal;
      }
      basis.push_back(std::move(E));
    }
  }
  return basis;
}

VectorXd identity_coordinates(Eigen::Index n) {
  VectorXd x = VectorXd::Zero(n * (n + 1) / 2);
  Eigen::Index index = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    x(index) = 1.0;  // diagonal entries come first in each row of the basis
    index += n - i;
  }
  return x;
}

MatrixXd symmetrized(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

std::string format_number(double value) {
  std::ostringstream stream;
  stream.precision(3);
  stream << value;
  return stream.str();
}

// log det F, or nullopt when F is not (numerically) positive definite.
std::optional<double> log_det_if_positive(const MatrixXd& F) {
  Eigen::LLT<MatrixXd> factor(F);
  if (factor.info() != Eigen::Success) return std::nullopt;
  const VectorXd diagonal = factor.matrixLLT().diagonal();
  if (!(diagonal.minCoeff() > 0.0) || !diagonal.allFinite()) return std::nullopt;
  return 2.0 * diagonal.array().log().sum();
}

// Barrier value sum_k -weight_k log det F_k(x); nullopt outside the domain.
std::optional<double> barrier_value(const std::vector<AffineLmi>& lmis, const std::vector<double>& weights,
                                    const VectorXd& x) {
  double value = 0.0;
  for (std::size_t k = 0; k < lmis.size(); ++k) {
    const std::optional<double> log_det = log_det_if_positive(lmis[k].at(x));
    if (!log_det) return std::nullopt;
    value -= weights[k] * *log_det;
  }
  return value;
}

struct NewtonStep {
  VectorXd direction;
  double decrement = 0.0;
  double max_step = std::numeric_limits<double>::infinity();  // to the boundary of the domain
  // d x / d log(mu) on the central path through x: the least-squares solution
  // of J dx = r without the objective block (x is assumed central).
  VectorXd tangent;
  bool ok = false;
};

// With S_i = L^-1 F_i L^-T (F = L L^T), the gradient of -w log det F is
// -w tr(S_i) and the Hessian w <S_i, S_j>. Stacking sqrt(w) vec(S_i) as the
// columns of J and sqrt(w) vec(I) as r gives H = J^T J and -g = J^T r, so the
// Newton step is the least-squares solution of J dx = r: QR on J squares the
// accuracy of forming and factoring H, which matters near the boundary.
NewtonStep newton_step(const std::vector<AffineLmi>& lmis, const std::vector<double>& weights, const VectorXd& x) {
  NewtonStep step;
  const Eigen::Index variables = x.size();
  Eigen::Index rows = 0;
  for (const AffineLmi& lmi : lmis) rows += lmi.size() * lmi.size();
  MatrixXd J(rows, variables);
  VectorXd r(rows);
  Eigen::Index offset = 0;
  for (std::size_t k = 0; k < lmis.size(); ++k) {
    const AffineLmi& lmi = lmis[k];
    const Eigen::Index size = lmi.size();
    const Eigen::Index block = size * size;
    Eigen::LLT<MatrixXd> factor(lmi.at(x));
    if (factor.info() != Eigen::Success) return step;
    const double root_weight = std::sqrt(weights[k]);
    for (Eigen::Index i = 0; i < variables; ++i) {
      const MatrixXd half = factor.matrixL().solve(lmi.coefficients[static_cast<std::size_t>(i)]);
      const MatrixXd whitened = factor.matrixL().solve(half.transpose());
      J.block(offset, i, block, 1) = root_weight * whitened.reshaped();
    }
    r.segment(offset, block) = root_weight * MatrixXd::Identity(size, size).reshaped();
    offset += block;
  }
  // Column equilibration: the variables' influence differs by orders of
  // magnitude once some constraint is nearly active.
  VectorXd column_scale = J.colwise().norm().transpose();
  for (Eigen::Index i = 0; i < variables; ++i)
    if (!(column_scale(i) > 0.0)) column_scale(i) = 1.0;
  const MatrixXd scaled = J * column_scale.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<MatrixXd> qr(scaled);
  step.direction = qr.solve(r).cwiseQuotient(column_scale);
  VectorXd constraint_rhs = r;
  constraint_rhs.head(lmis.front().size() * lmis.front().size()).setZero();
  step.tangent = qr.solve(constraint_rhs).cwiseQuotient(column_scale);
  const VectorXd change = J * step.direction;
  step.decrement = change.norm();
  step.ok = step.direction.allFinite() && step.tangent.allFinite() && std::isfinite(step.decrement);
  // Block k of J dx is sqrt(w_k) L^-1 dF L^-T: F + s dF stays positive definite
  // for s < -1 / lambda_min(L^-1 dF L^-T).
  offset = 0;
  for (std::size_t k = 0; k < lmis.size() && step.ok; ++k) {
    const Eigen::Index size = lmis[k].size();
    const MatrixXd whitened_change =
        change.segment(offset, size * size).reshaped(size, size) / std::sqrt(weights[k]);
    offset += size * size;
    const double lowest = Eigen::SelfAdjointEigenSolver<MatrixXd>(symmetrized(whitened_change), Eigen::EigenvaluesOnly)
                              .eigenvalues()
                              .minCoeff();
    if (lowest < 0.0) step.max_step = std::min(step.max_step, -1.0 / lowest);
  }
  return step;
}

double max_symmetric_eigenvalue(const MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(symmetrized(M), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}
double min_symmetric_eigenvalue(const MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(symmetrized(M), Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
}

MaxDetCertificate evaluate_certificate(const MaxDetProblem& problem, const MatrixXd& Q) {
  const Eigen::Index n = Q.rows();
  MaxDetCertificate certificate;
  certificate.lyapunov_max_eigenvalue =
      max_symmetric_eigenvalue(problem.A * Q + Q * problem.A.transpose() + 2.0 * problem.alpha * Q);
  for (const MatrixXd& A : problem.also)
    certificate.lyapunov_max_eigenvalue =
        std::max(certificate.lyapunov_max_eigenvalue, max_symmetric_eigenvalue(A * Q + Q * A.transpose() + 2.0 * problem.alpha * Q));
  certificate.bound_margin = problem.direction
                                 ? problem.bound - problem.direction->dot(Q * *problem.direction)
                                 : std::numeric_limits<double>::infinity();
  certificate.q_max_margin = min_symmetric_eigenvalue(problem.q_max * MatrixXd::Identity(n, n) - Q);
  certificate.q_min_eigenvalue = min_symmetric_eigenvalue(Q);
  return certificate;
}

struct CentringOutcome {
  bool centred = false;
  double decrement = std::numeric_limits<double>::infinity();
  VectorXd tangent;  // at the final point
  int iterations = 0;
  std::string failure;
};

// Newton's method on sum_k -weights[k] log det F_k(x) from x (updated in place).
CentringOutcome centre_point(const std::vector<AffineLmi>& lmis, const std::vector<double>& weights, VectorXd& x,
                             int iteration_budget) {
  CentringOutcome outcome;
  double previous_decrement = std::numeric_limits<double>::infinity();
  for (int inner = 0; inner < kMaxNewtonPerCentering; ++inner) {
    const NewtonStep step = newton_step(lmis, weights, x);
    if (!step.ok) {
      outcome.failure = "Newton system failed (iterate left the domain or the system is singular)";
      return outcome;
    }
    outcome.decrement = step.decrement;
    outcome.tangent = step.tangent;
    // Rounding puts a floor under the decrement that rises as mu falls; once
    // below kAcceptableDecrement, a step that no longer halves it means the
    // floor is reached.
    const bool stalled = step.decrement < kAcceptableDecrement && step.decrement > 0.5 * previous_decrement;
    previous_decrement = step.decrement;
    if (step.decrement < kCenteredDecrement || stalled) {
      outcome.centred = true;
      return outcome;
    }
    if (outcome.iterations >= iteration_budget) {
      outcome.failure = "Newton iteration budget exhausted";
      return outcome;
    }
    ++outcome.iterations;
    const std::optional<double> value = barrier_value(lmis, weights, x);
    if (!value) {
      outcome.failure = "iterate left the domain";
      return outcome;
    }
    // Far from the centre, try both the self-concordant damped step
    // 1/(1 + lambda) (guaranteed decrease) and the longest step that stays
    // 1% inside the boundary, and keep the better one; backtrack (Armijo) if
    // neither decreases enough. Near the centre the full step is feasible and
    // converges quadratically, and the decrease (~lambda^2 / 2) drowns in the
    // rounding of the value, so only feasibility is checked there.
    const double full = std::min(1.0, 0.99 * step.max_step);
    const bool near_centre = step.decrement < kQuadraticDecrement;
    auto sufficient = [&](double length, double candidate_value) {
      return near_centre || candidate_value <= *value - kArmijoFraction * length * step.decrement * step.decrement;
    };
    double best_length = 0.0;
    double best_value = std::numeric_limits<double>::infinity();
    std::vector<double> trial_lengths{full};
    if (!near_centre) trial_lengths.push_back(std::min(full, 1.0 / (1.0 + step.decrement)));
    for (double length : trial_lengths) {
      const std::optional<double> candidate_value = barrier_value(lmis, weights, x + length * step.direction);
      if (candidate_value && sufficient(length, *candidate_value) && *candidate_value < best_value) {
        best_value = *candidate_value;
        best_length = length;
      }
    }
    for (int backtrack = 0; best_length == 0.0 && backtrack < kMaxBacktracks; ++backtrack) {
      const double length = trial_lengths.back() * std::pow(0.5, backtrack + 1);
      const std::optional<double> candidate_value = barrier_value(lmis, weights, x + length * step.direction);
      if (candidate_value && sufficient(length, *candidate_value)) best_length = length;
    }
    if (best_length == 0.0) {
      // Rounding near the centre: the current point is as central as it gets.
      outcome.centred = step.decrement < kAcceptableDecrement;
      if (!outcome.centred) outcome.failure = "line search failed";
      return outcome;
    }
    x += best_length * step.direction;
  }
  outcome.failure = "centering did not converge";
  return outcome;
}

// Upper bound on max log det from a dual feasible point (weak duality): for
// Z_k >= 0 with S = (A'^T Z1 + Z1 A') + Z2 + z3 e e^T > 0 (A' = A + alpha I),
// every feasible Q has log det Q <= -log det S - n + q_max tr Z2 + t z3.
// Z_k = tau F_k(Qc)^-1 is the dual point of a central Qc; tau = n / c minimises
// the bound. +inf when Qc gives no valid dual point.
double dual_upper_bound(const MaxDetProblem& problem, const MatrixXd& Qc) {
  const Eigen::Index n = Qc.rows();
  const MatrixXd identity = MatrixXd::Identity(n, n);
  const double infinity = std::numeric_limits<double>::infinity();
  Eigen::LLT<MatrixXd> ceiling(symmetrized(problem.q_max * identity - Qc));
  if (ceiling.info() != Eigen::Success) return infinity;
  const MatrixXd Z2 = ceiling.solve(identity);
  MatrixXd S = Z2;
  // One multiplier Z_k per Lyapunov LMI: S = sum_k (A_k'^T Z_k + Z_k A_k') + Z2 (+ e e^T z3).
  for (std::size_t k = 0; k <= problem.also.size(); ++k) {
    const MatrixXd shifted = (k == 0 ? problem.A : problem.also[k - 1]) + problem.alpha * identity;
    Eigen::LLT<MatrixXd> decrease(symmetrized(-(shifted * Qc + Qc * shifted.transpose())));
    if (decrease.info() != Eigen::Success) return infinity;
    const MatrixXd Z1 = decrease.solve(identity);
    S += shifted.transpose() * Z1 + Z1 * shifted;
  }
  double constant_term = problem.q_max * Z2.trace();
  if (problem.direction) {
    const VectorXd& e = *problem.direction;
    const double slack = problem.bound - e.dot(Qc * e);
    if (!(slack > 0.0)) return infinity;
    S += (e * e.transpose()) / slack;
    constant_term += problem.bound / slack;
  }
  const std::optional<double> log_det_s = log_det_if_positive(symmetrized(S));
  if (!log_det_s || !(constant_term > 0.0) || !std::isfinite(constant_term)) return infinity;
  const double dimension = static_cast<double>(n);
  const double tau = dimension / constant_term;
  // -log det(tau S) - n + tau c, with tau c = n.
  return -(*log_det_s + dimension * std::log(tau));
}

// Phase 1 for several loops (the max-det problem's `also`): a Q with
// S_k Q + Q S_k^T < 0 for every shifted loop S_k, where no one loop's Lyapunov
// solution decreases along the others. The barrier of {(Q, s): s I - (S_k Q +
// Q S_k^T) > 0 for all k, 0 < Q < I, s < s_max} is centred with the weight on
// log(s_max - s) raised tenfold at a time: the centre's s falls towards its
// least value, and the first centre with s < 0 is returned (scaled by the
// caller). nullopt when s stays >= 0 (no common Lyapunov matrix found).
std::optional<MatrixXd> common_lyapunov_start(const std::vector<MatrixXd>& shifted) {
  const Eigen::Index n = shifted.front().rows();
  const MatrixXd identity = MatrixXd::Identity(n, n);
  const std::vector<MatrixXd> basis = symmetric_basis(n);
  const std::size_t m = basis.size();
  // x = (coordinates of Q in the basis, s); the start Q = I / 2.
  VectorXd x = 0.5 * identity_coordinates(n);
  x.conservativeResize(static_cast<Eigen::Index>(m) + 1);
  double worst = 0.0;
  for (const MatrixXd& S : shifted) worst = std::max(worst, max_symmetric_eigenvalue(0.5 * (S + S.transpose())));
  const double s_start = worst + 1.0, s_max = s_start + 1.0;
  x(static_cast<Eigen::Index>(m)) = s_start;
  std::vector<AffineLmi> lmis;
  for (const MatrixXd& S : shifted) {
    AffineLmi lmi{MatrixXd::Zero(n, n), {}};
    for (const MatrixXd& E : basis) lmi.coefficients.push_back(symmetrized(-(S * E + E * S.transpose())));
    lmi.coefficients.push_back(identity);
    lmis.push_back(std::move(lmi));
  }
  AffineLmi positive{MatrixXd::Zero(n, n), basis};
  positive.coefficients.push_back(MatrixXd::Zero(n, n));
  AffineLmi below_identity{identity, {}};
  for (const MatrixXd& E : basis) below_identity.coefficients.push_back(-E);
  below_identity.coefficients.push_back(MatrixXd::Zero(n, n));
  AffineLmi ceiling{MatrixXd::Constant(1, 1, s_max), std::vector<MatrixXd>(m, MatrixXd::Zero(1, 1))};
  ceiling.coefficients.push_back(MatrixXd::Constant(1, 1, -1.0));
  lmis.push_back(std::move(positive));
  lmis.push_back(std::move(below_identity));
  lmis.push_back(std::move(ceiling));
  std::vector<double> weights(lmis.size(), 1.0);
  for (double weight = 1.0; weight <= 1e8; weight *= 10.0) {
    weights.back() = weight;
    if (!centre_point(lmis, weights, x, kMaxNewtonPerCentering).centred) return std::nullopt;
    if (x(static_cast<Eigen::Index>(m)) < 0.0) {
      VectorXd q = x.head(static_cast<Eigen::Index>(m));
      return MatrixXd(symmetrized(AffineLmi{MatrixXd::Zero(n, n), basis}.at(q)));
    }
  }
  return std::nullopt;
}

}  // namespace

MaxDetResult solve_max_det(const MaxDetProblem& problem) {
  MaxDetResult result;
  const Eigen::Index n = problem.A.rows();
  if (n == 0 || problem.A.cols() != n || !problem.A.allFinite()) {
    result.message = "A must be a finite, non-empty square matrix";
    return result;
  }
  if (!(problem.alpha >= 0.0) || !std::isfinite(problem.alpha) || !(problem.q_max > 0.0) ||
      !std::isfinite(problem.q_max)) {
    result.message = "need alpha >= 0 and q_max > 0, both finite";
    return result;
  }
  if (problem.direction &&
      (problem.direction->size() != n || !problem.direction->allFinite() || !(problem.bound > 0.0) ||
       !std::isfinite(problem.bound))) {
    result.message = "direction must be a finite n-vector and bound > 0 finite";
    return result;
  }
  for (const MatrixXd& A : problem.also)
    if (A.rows() != n || A.cols() != n || !A.allFinite()) {
      result.message = "every further A must be a finite n x n matrix";
      return result;
    }
  const MatrixXd identity = MatrixXd::Identity(n, n);
  const MatrixXd shifted = problem.A + problem.alpha * identity;
  const double spectral_abscissa =
      Eigen::EigenSolver<MatrixXd>(shifted, false).eigenvalues().real().maxCoeff();
  if (!(spectral_abscissa < 0.0)) {
    result.message = "infeasible: A + alpha I is not Hurwitz (decay rate alpha too large)";
    return result;
  }

  // Strictly feasible centre: (A + alpha I) Q0 + Q0 (A + alpha I)^T = -I, scaled to keep half of
  // the q_max and bound margins. With further loops that start must decrease along them too;
  // where it does not (loops of different payloads, docs/erg.md "Lyapunov sets per load case"),
  // the start is a common Lyapunov matrix found by a phase 1 (common_lyapunov_start).
  std::vector<MatrixXd> shifted_also;
  for (const MatrixXd& A : problem.also) shifted_also.push_back(A + problem.alpha * identity);
  const std::optional<MatrixXd> lyapunov = solve_lyapunov(shifted, identity);
  if (!lyapunov) {
    result.message = "infeasible: Lyapunov equation for the starting point is singular";
    return result;
  }
  MatrixXd Q0 = *lyapunov;
  double scale = 0.5 * problem.q_max / max_symmetric_eigenvalue(Q0);
  if (problem.direction) {
    const double along = problem.direction->dot(Q0 * *problem.direction);
    if (along > 0.0) scale = std::min(scale, 0.5 * problem.bound / along);
  }
  Q0 *= scale;
  // Its Lyapunov slack: scale I for A, checked for the further loops (the start must be interior).
  double start_slack = scale;
  for (const MatrixXd& S : shifted_also)
    start_slack = std::min(start_slack, -max_symmetric_eigenvalue(S * Q0 + Q0 * S.transpose()));
  if (!(start_slack > 0.0)) {
    std::vector<MatrixXd> every{shifted};
    every.insert(every.end(), shifted_also.begin(), shifted_also.end());
    const std::optional<MatrixXd> common = common_lyapunov_start(every);
    if (!common) {
      result.message = "infeasible start: no common Lyapunov matrix of the loops found (phase 1): the loops differ too much";
      return result;
    }
    Q0 = *common;
    scale = 0.5 * problem.q_max / max_symmetric_eigenvalue(Q0);
    if (problem.direction) {
      const double along = problem.direction->dot(Q0 * *problem.direction);
      if (along > 0.0) scale = std::min(scale, 0.5 * problem.bound / along);
    }
    Q0 *= scale;
    start_slack = std::numeric_limits<double>::infinity();
    for (const MatrixXd& S : every) start_slack = std::min(start_slack, -max_symmetric_eigenvalue(S * Q0 + Q0 * S.transpose()));
    if (!(start_slack > 0.0)) {
      result.message = "infeasible start: the phase-1 Lyapunov matrix lost its slack to rounding";
      return result;
    }
  }
  Eigen::LLT<MatrixXd> q0_factor(Q0);
  if (q0_factor.info() != Eigen::Success) {
    result.message = "starting Lyapunov solution is not positive definite (A badly conditioned)";
    return result;
  }
  // Work with Q = W P W^T, W W^T = Q0: the start is P = I and the Lyapunov LMI
  // there is scale * I, so every constraint starts well conditioned whatever
  // the scaling of A.
  const MatrixXd W = q0_factor.matrixL();
  const double log_det_w2 = 2.0 * W.diagonal().array().log().sum();

  const std::vector<MatrixXd> basis = symmetric_basis(n);
  std::vector<AffineLmi> lmis;
  AffineLmi objective{MatrixXd::Zero(n, n), basis};  // P > 0, carries -log det P
  AffineLmi decrease{MatrixXd::Zero(n, n), {}};      // -(A' Q + Q A'^T)
  std::vector<AffineLmi> decrease_also(problem.also.size(), AffineLmi{MatrixXd::Zero(n, n), {}});
  AffineLmi ceiling{problem.q_max * identity, {}};   // q_max I - Q
  AffineLmi along{MatrixXd::Constant(1, 1, problem.bound), {}};  // t - e^T Q e
  for (const MatrixXd& E : basis) {
    const MatrixXd image = W * E * W.transpose();
    decrease.coefficients.push_back(symmetrized(-(shifted * image + image * shifted.transpose())));
    for (std::size_t k = 0; k < shifted_also.size(); ++k)
      decrease_also[k].coefficients.push_back(symmetrized(-(shifted_also[k] * image + image * shifted_also[k].transpose())));
    ceiling.coefficients.push_back(-image);
    if (problem.direction)
      along.coefficients.push_back(MatrixXd::Constant(1, 1, -problem.direction->dot(image * *problem.direction)));
  }
  lmis.push_back(std::move(objective));
  lmis.push_back(std::move(decrease));
  lmis.push_back(std::move(ceiling));
  if (problem.direction) lmis.push_back(std::move(along));
  for (AffineLmi& lmi : decrease_also) lmis.push_back(std::move(lmi));
  const double constraint_size =
      static_cast<double>((2 + static_cast<Eigen::Index>(problem.also.size())) * n + (problem.direction ? 1 : 0));

  VectorXd x = identity_coordinates(n);
  std::vector<double> weights(lmis.size(), 1.0);
  double mu = kInitialMu;
  int iterations = 0;
  auto log_det_q = [&](const VectorXd& point) {
    return log_det_if_positive(lmis[0].at(point)).value_or(-std::numeric_limits<double>::infinity()) + log_det_w2;
  };

  auto to_q = [&](const VectorXd& point) { return MatrixXd(symmetrized(W * lmis[0].at(point) * W.transpose())); };

  // Rounding in the nearly singular active LMI eventually makes the dual bound
  // worse as mu falls, so keep the central point with the best bound.
  struct Centre {
    VectorXd x;
    double mu = 0.0;
    double decrement = 0.0;
    double upper_bound = std::numeric_limits<double>::infinity();  // on max log det
    double gap = std::numeric_limits<double>::infinity();
  };
  std::vector<Centre> centres;
  double best_gap = std::numeric_limits<double>::infinity();
  bool reached_target = false;
  std::string stop_reason;
  while (true) {
    // Centering: minimise (1/mu)(-log det P) + barrier, self-concordant since 1/mu >= 1.
    weights[0] = 1.0 / mu;
    const CentringOutcome outcome = centre_point(lmis, weights, x, kMaxNewtonTotal - iterations);
    iterations += outcome.iterations;
    if (!outcome.centred) {
      stop_reason = outcome.failure;
      break;
    }
    Centre current{x, mu, outcome.decrement, dual_upper_bound(problem, to_q(x)), 0.0};
    current.gap = current.upper_bound - log_det_q(x);
    centres.push_back(current);
    if (current.gap < best_gap) {
      best_gap = current.gap;
    } else if (current.gap > 4.0 * best_gap) {
      stop_reason = "rounding limits the duality gap";
      break;
    }
    const double tolerance = kRelativeGapTolerance * (std::abs(log_det_q(x)) + 1.0);
    if (mu * (constraint_size + 1.0) < tolerance || current.gap < tolerance) {
      reached_target = true;
      break;
    }
    const double next_mu = mu / kMuReduction;
    weights[0] = 1.0 / next_mu;
    // Predictor: far along the path the centre is nearly affine in mu (slacks
    // of active constraints shrink like mu), so extrapolate linearly in mu
    // instead of letting Newton, which linearises in 1/mu, overshoot.
    const VectorXd predictor = ((next_mu - mu) / mu) * outcome.tangent;
    const std::optional<double> value = barrier_value(lmis, weights, x);
    double length = 1.0;
    for (int backtrack = 0; value && backtrack < 8; ++backtrack, length *= 0.5) {
      const VectorXd candidate = x + length * predictor;
      const std::optional<double> candidate_value = barrier_value(lmis, weights, candidate);
      if (candidate_value && *candidate_value < *value) {
        x = candidate;
        break;
      }
    }
    mu = next_mu;
  }
  result.newton_iterations = iterations;

  // The optimum makes the Lyapunov LMI singular, so a central point's slack can
  // sit near rounding level. Blend towards the start Q0, whose slack is
  // -(A' Q0 + Q0 A'^T) = scale * I, aiming at kLyapunovMargin relative to
  // |A'| |Q| but spending at most kMarginShareOfGap of the gap: by concavity the
  // blend loses at most theta (log det Qc - log det Q0). In ill-conditioned
  // problems (huge Lyapunov multiplier) the margin stays smaller; the
  // certificate reports the slack actually achieved.
  auto finish = [&](const Centre& centre) {
    const MatrixXd central = to_q(centre.x);
    const double wanted_slack = kLyapunovMargin * shifted.norm() * central.norm();
    double central_slack = -max_symmetric_eigenvalue(shifted * central + central * shifted.transpose());
    for (const MatrixXd& A : shifted_also)
      central_slack = std::min(central_slack, -max_symmetric_eigenvalue(A * central + central * A.transpose()));
    double theta = 0.0;
    if (central_slack < wanted_slack && start_slack > wanted_slack) {
      const double affordable =
          kMarginShareOfGap * centre.gap / std::max(1e-300, log_det_q(centre.x) - log_det_w2);
      const double needed = 2.0 * (wanted_slack - central_slack) / (start_slack - central_slack);
      theta = std::min({kMaxBlend, affordable, needed});
    }
    MaxDetResult candidate;
    candidate.Q = symmetrized((1.0 - theta) * central + theta * Q0);
    candidate.log_det = log_det_if_positive(candidate.Q).value_or(-std::numeric_limits<double>::infinity());
    candidate.certificate = evaluate_certificate(problem, candidate.Q);
    candidate.certificate.duality_gap = std::max(0.0, centre.upper_bound - candidate.log_det);
    candidate.certificate.newton_decrement = centre.decrement;
    candidate.newton_iterations = iterations;
    return candidate;
  };
  auto violation = [](const MaxDetCertificate& c) -> std::string {
    if (!(c.lyapunov_max_eigenvalue <= 0.0)) return "Lyapunov LMI has a positive eigenvalue after rounding";
    if (!(c.bound_margin >= 0.0)) return "direction bound exceeded after rounding";
    if (!(c.q_max_margin >= 0.0)) return "Q exceeds q_max I after rounding";
    if (!(c.q_min_eigenvalue > 0.0)) return "Q is not positive definite";
    if (!std::isfinite(c.duality_gap)) return "no dual bound";
    return {};
  };

  // The centre with the smallest gap whose certificate survives rounding.
  std::vector<std::size_t> order(centres.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return centres[a].gap < centres[b].gap; });
  std::string first_violation;
  for (std::size_t index : order) {
    MaxDetResult candidate = finish(centres[index]);
    const std::string problem_found = violation(candidate.certificate);
    if (!problem_found.empty()) {
      if (first_violation.empty()) first_violation = problem_found;
      continue;
    }
    const double centre_mu = centres[index].mu;
    const double gap = candidate.certificate.duality_gap;
    const std::string how = " after " + std::to_string(iterations) + " Newton iterations" +
                            (reached_target ? "" : "; stopped at mu = " + format_number(mu) + ": " + stop_reason) +
                            (index + 1 == centres.size() ? "" : "; returned the centre at mu = " + format_number(centre_mu));
    candidate.ok = gap <= kAcceptedGap * (1.0 + std::abs(candidate.log_det));
    candidate.message = (candidate.ok ? "optimal within duality gap " : "duality gap too large: ") + format_number(gap) + how;
    return candidate;
  }
  result.message = centres.empty() ? "no central point found: " + stop_reason
                                   : "certificate violated at every central point: " + first_violation;
  return result;
}

}  // namespace boomgov
