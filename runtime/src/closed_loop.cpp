#include "boomgov/runtime/closed_loop.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

namespace boomgov {

Matrix8 closed_loop(const Matrix8& A, const Matrix82& B, const Matrix28& K) { return A - B * K; }

Matrix10 augmented_closed_loop(const Matrix8& A, const Matrix82& B, const Matrix28& K, const Matrix2& K_i) {
  Matrix10 out = Matrix10::Zero();
  out.topLeftCorner<8, 8>() = A - B * K;
  out.topRightCorner<8, 2>() = -B * K_i;
  out(8, 2) = out(9, 3) = 1.0;
  return out;
}

Matrix8 closed_loop(const Controller& controller, double theta3v) {
  const Linearization lin = linearize_at_equilibrium(controller.model, Vector2(theta3v, 0.0));
  return closed_loop(lin.A, lin.B, controller.gain_at(theta3v));
}

Matrix10 augmented_closed_loop(const Controller& controller, double theta3v) {
  const Linearization lin = linearize_at_equilibrium(controller.model, Vector2(theta3v, 0.0));
  return augmented_closed_loop(lin.A, lin.B, controller.gain_at(theta3v), controller.integral_gain_at(theta3v));
}

namespace {

template <class Matrix>
double largest_real(const Matrix& loop) {
  if (loop.size() == 0) return -std::numeric_limits<double>::infinity();  // no mode, none unstable
  const Eigen::EigenSolver<Matrix> solver(loop, false);
  if (solver.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return solver.eigenvalues().real().maxCoeff();
}

}  // namespace

double largest_real_part(const Matrix8& loop) { return largest_real(loop); }

bool loop_decouples(const Eigen::MatrixXd& loop) {
  const double scale = loop.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
    for (Eigen::Index j = 0; j < loop.cols(); ++j)
      if ((i + j) % 2 != 0 && !(std::abs(loop(i, j)) <= 1e-12 * scale)) return false;
  return true;
}
double largest_real_part(const Matrix10& loop) { return largest_real(loop); }
double largest_real_part(const Eigen::MatrixXd& loop) { return largest_real(loop); }

}  // namespace boomgov
