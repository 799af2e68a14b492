#pragma once
// Lyapunov matrices P_i of the ERG's linear constraints (the paper's eq 23, made well-posed):
// with Q = P^-1, maximise log det Q subject to A_cl Q + Q A_cl^T + 2 alpha Q <= 0,
// beta^T Q beta <= |beta|^2 and Q <= q_max I; then P is normalised so beta^T P^-1 beta = 1.
//
// The crane's closed loop linearised at rest decouples into the blocks (theta1, theta3) and
// (theta2, theta4) (docs/model.md). Over block-diagonal Q the problem separates: each block's
// optimal shape for a unit direction is solved once (solve_max_det) and every constraint's Q is
// a block scaling of the shapes (docs/erg.md, "Lyapunov matrices"), so compile time does not
// grow with one LMI solve per polygon edge. A closed loop that does not decouple (a given gain
// with cross terms) is solved in full, one 8x8 max-det problem per constraint.

#include <map>
#include <string>
#include <vector>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

struct LyapunovCertificate {
  double lyapunov_max_eigenvalue = 0.0;  // of A_cl Q + Q A_cl^T + 2 alpha Q at the design point (<= 0)
  double q_min_eigenvalue = 0.0;         // of Q (> 0)
  double duality_gap = 0.0;              // largest gap of the max-det solves it was built from
  double normalisation = 0.0;            // beta^T P^-1 beta (= 1)
};

// N = 8: the loop's state x; N = 10: with integral action, the augmented (x, xi3, xi4), whose
// loop decouples into the blocks (theta1, theta3, dtheta1, dtheta3, xi3) and (theta2, theta4,
// dtheta2, dtheta4, xi4) (docs/erg.md, "Integral action"). Block b holds the states 2 i + b.
template <int N>
struct LyapunovMatrixN {
  Eigen::Matrix<double, N, N> P = Eigen::Matrix<double, N, N>::Identity();
  LyapunovCertificate certificate;
};
using LyapunovMatrix = LyapunovMatrixN<8>;

template <int N>
class LyapunovDesignerN {
 public:
  static constexpr int kBlock = N / 2;
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  using BlockMatrix = Eigen::Matrix<double, kBlock, kBlock>;
  using BlockVector = Eigen::Matrix<double, kBlock, 1>;
  // A_cl = A - B K at the design point; alpha > 0 the required decay rate. `also`: further
  // loops the same P must certify at that rate (the pitch table's interval ends).
  LyapunovDesignerN(const Matrix& closed_loop, double alpha, double q_max, const std::vector<Matrix>& also = {});
  // False with a message if the max-det problem of a block has no solution.
  bool design(const Vector& beta, LyapunovMatrixN<N>& out, std::string& error);
  // The block's max-det shape for a unit direction (zero: none), e^T Q e <= 1 (the pitch table's
  // nodes, compiler/src/lyapunov_table.cpp); false with a message if it has no solution.
  bool block_shape(int block, const BlockVector& direction, BlockMatrix& Q, std::string& error);
  bool decoupled() const { return decoupled_; }
  int max_det_solves() const { return solves_; }

 private:
  struct Shape {
    BlockMatrix Q;
    double gap;
  };
  bool shape(int block, const BlockVector& direction, const Shape*& out, std::string& error);

  Matrix closed_loop_;
  std::vector<Matrix> also_;
  double alpha_, q_max_;
  bool decoupled_;
  int solves_ = 0;
  std::map<std::vector<double>, Shape> shapes_;  // by (block, rounded unit direction)
};
using LyapunovDesigner = LyapunovDesignerN<8>;
extern template class LyapunovDesignerN<8>;
extern template class LyapunovDesignerN<10>;

// Largest max(real(eig(A_cl))) must be negative; the default decay rate is a quarter of the
// slowest mode's decay: alpha = -0.25 * max real part.
double default_decay_rate(const Matrix8& closed_loop);
double default_decay_rate(const Eigen::Matrix<double, 10, 10>& closed_loop);

// Whether V = e^T P e still decreases for the closed loop A_cl: max eig(A^T P + P A) < 0.
bool certifies(const Matrix8& P, const Matrix8& closed_loop);
bool certifies(const Eigen::Matrix<double, 10, 10>& P, const Eigen::Matrix<double, 10, 10>& closed_loop);

}  // namespace boomgov
