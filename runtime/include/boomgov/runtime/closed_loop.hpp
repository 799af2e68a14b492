#pragma once
// The inner loop u = -K (x - x_v) + u_eq(v), with integral action - K_i xi (controller.hpp),
// closed around the crane linearised at rest at the applied pitch (docs/model.md): the matrices
// whose spectrum the compiler certifies (the loop certificate, the Lyapunov design) and the
// runtime checks again when it loads an artifact. One definition, so that both test one loop.

#include "boomgov/runtime/controller.hpp"

namespace boomgov {

// A - B K, over the error e = x - x_v.
Matrix8 closed_loop(const Matrix8& A, const Matrix82& B, const Matrix28& K);
// With integral action, over (e, xi): [A - B K, -B K_i; C, 0], C picking theta3 and theta4
// (xi' = (theta3, theta4) - v).
Matrix10 augmented_closed_loop(const Matrix8& A, const Matrix82& B, const Matrix28& K, const Matrix2& K_i);
// The same for a controller at applied pitch theta3v: its design model linearised at rest
// there, its gains (K, K_i) there.
Matrix8 closed_loop(const Controller& controller, double theta3v);
Matrix10 augmented_closed_loop(const Controller& controller, double theta3v);

// The largest real part of the loop's eigenvalues [1/s]: the loop is stable where it is negative.
// NaN where the eigen solver does not converge, -inf for an empty matrix. The square matrix of
// any size is the offline Riccati solver's (compiler riccati.cpp).
double largest_real_part(const Matrix8& loop);
double largest_real_part(const Matrix10& loop);
double largest_real_part(const Eigen::MatrixXd& loop);
// Whether the loop's two blocks (the states 2 i + b: (theta1, theta3, rates [, xi3]) and
// (theta2, theta4, rates [, xi4])) decouple: every entry coupling them at most 1e-12 of the
// loop's largest. The Lyapunov designer's test, and the artifact loader's.
bool loop_decouples(const Eigen::MatrixXd& loop);

}  // namespace boomgov
