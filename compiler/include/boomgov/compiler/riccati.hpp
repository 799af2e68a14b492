#pragma once

// Design-time solvers for the continuous-time Lyapunov and algebraic Riccati
// equations. They run offline (gain synthesis, certificate generation), so they
// report failure through their result instead of throwing.

#include <optional>
#include <string>

#include <Eigen/Dense>

namespace boomgov {

// Solves A X + X A^T + C = 0 by Bartels-Stewart on the complex Schur form of A.
// Returns nullopt when the equation is singular or badly conditioned (some
// lambda_i(A) + conj(lambda_j(A)) is ~0, e.g. A has eigenvalues on or mirrored
// across the imaginary axis). C symmetric gives X symmetric (it is symmetrized).
std::optional<Eigen::MatrixXd> solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C);

struct RiccatiResult {
  Eigen::MatrixXd X;           // stabilizing solution (symmetric); empty if no candidate was found
  Eigen::MatrixXd K;           // K = R^-1 B^T X, so that A - B K is Hurwitz
  // ||A^T X + X A - X B R^-1 B^T X + Q||_F divided by the sum of the Frobenius
  // norms of its terms, ||Q|| + 2 ||A^T X|| + ||X B R^-1 B^T X||: a residual
  // relative to the size of what cancels, invariant to scaling Q and R together.
  double relative_residual = 0.0;
  int iterations = 0;          // sign-function iterations plus Newton-Kleinman steps
  bool ok = false;             // residual < 1e-9, A - B K Hurwitz, X symmetric PSD
  std::string message;         // why ok is false, or a short summary
};

// Solves A^T X + X A - X B R^-1 B^T X + Q = 0 for the stabilizing X; K = R^-1 B^T X.
// Method: scaled Newton iteration for the sign of the Hamiltonian
// [[A, -B R^-1 B^T], [-Q, -A^T]], X from its stable invariant subspace (least
// squares, QR), then up to three Newton-Kleinman refinement steps.
// Requirements: A n x n, B n x m, Q n x n symmetric PSD, R m x m symmetric PD.
// Not stabilizable / not detectable on the imaginary axis -> ok = false.
RiccatiResult solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& R);

}  // namespace boomgov
