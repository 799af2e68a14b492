#include "boomgov/compiler/riccati.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace boomgov {
namespace {

using Eigen::MatrixXd;

MatrixXd random_matrix(std::mt19937& engine, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) M(i, j) = normal(engine);
  return M;
}

double max_real_eigenvalue(const MatrixXd& M) {
  return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues().real().maxCoeff();
}

double min_symmetric_eigenvalue(const MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
}

// The paper's boom crane linearised at theta3 = pi/3; states
// [th1, th2, th3, th4, dth1, dth2, dth3, dth4], inputs act on th3 and th4.
struct CraneLinearisation {
  MatrixXd A;
  MatrixXd B;
};

CraneLinearisation crane_linearisation() {
  const double m = 3.5, l = 1.0, L = 2.0, Jy = 0.8, Jx = 0.8, Jz = 0.8, Ib = 0.125;
  const double boom_mass = 2.5, M1 = 6.0, L1 = 0.5, g = 9.81;
  const double theta3 = std::numbers::pi / 3.0;
  const double s = std::sin(theta3), c = std::cos(theta3);
  const double Jb = Jx * s * s + Jz * c * c + Ib;

  MatrixXd mass = MatrixXd::Zero(4, 4);
  mass(0, 0) = m * l * l;
  mass(0, 2) = mass(2, 0) = m * l * L * c;
  mass(1, 1) = m * l * l;
  mass(1, 3) = mass(3, 1) = m * l * L * s;
  mass(2, 2) = m * L * L + Jy;
  mass(3, 3) = m * L * L * s * s + Jb;

  MatrixXd stiffness = MatrixXd::Zero(4, 4);
  stiffness(0, 0) = m * g * l;
  stiffness(1, 1) = m * g * l;
  stiffness(2, 2) = -g * (boom_mass * L / 2.0 + m * L - M1 * L1 / 2.0) * c;

  MatrixXd input = MatrixXd::Zero(4, 2);
  input(2, 0) = 1.0;
  input(3, 1) = 1.0;

  const Eigen::LDLT<MatrixXd> mass_factor(mass);
  CraneLinearisation crane;
  crane.A = MatrixXd::Zero(8, 8);
  crane.A.topRightCorner(4, 4).setIdentity();
  crane.A.bottomLeftCorner(4, 4) = -mass_factor.solve(stiffness);
  crane.B = MatrixXd::Zero(8, 2);
  crane.B.bottomRows(4) = mass_factor.solve(input);
  return crane;
}

TEST(SolveLyapunov, MatchesDefinitionOnRandomStableMatrices) {
  std::mt19937 engine(7);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Index n = 1 + trial % 8;
    MatrixXd A = random_matrix(engine, n, n);
    A -= (max_real_eigenvalue(A) + 0.5) * MatrixXd::Identity(n, n);
    const MatrixXd C = random_matrix(engine, n, n);
    const MatrixXd Cs = C * C.transpose();
    const auto X = solve_lyapunov(A, Cs);
    ASSERT_TRUE(X.has_value());
    const double residual = (A * *X + *X * A.transpose() + Cs).norm() / (2.0 * (A * *X).norm() + Cs.norm());
    worst = std::max(worst, residual);
    EXPECT_LT(residual, 1e-12);
  }
  std::cout << "[ info ] worst Lyapunov relative residual: " << worst << "\n";
}

TEST(SolveLyapunov, ReportsSingularEquation) {
  MatrixXd A(2, 2);
  A << 1.0, 0.0, 0.0, -1.0;  // lambda_1 + lambda_2 = 0
  EXPECT_FALSE(solve_lyapunov(A, MatrixXd::Identity(2, 2)).has_value());
}

TEST(SolveCare, RandomStabilizableSystems) {
  std::mt19937 engine(20240601);
  double worst_residual = 0.0;
  int worst_iterations = 0;
  int passed = 0;
  constexpr int kCases = 200;
  for (int trial = 0; trial < kCases; ++trial) {
    const Eigen::Index n = 2 + trial % 7;  // 2..8
    const Eigen::Index m = 1 + trial % 3;
    const MatrixXd A = random_matrix(engine, n, n);
    const MatrixXd B = random_matrix(engine, n, m);
    const MatrixXd C = random_matrix(engine, std::max<Eigen::Index>(1, n / 2), n);
    const MatrixXd Q = C.transpose() * C;
    const MatrixXd D = random_matrix(engine, m, m);
    const MatrixXd R = D * D.transpose() + 0.1 * MatrixXd::Identity(m, m);

    const RiccatiResult result = solve_care(A, B, Q, R);
    ASSERT_TRUE(result.ok) << "trial " << trial << ": " << result.message;
    EXPECT_LT(result.relative_residual, 1e-9);
    EXPECT_LT(max_real_eigenvalue(A - B * result.K), 0.0);
    EXPECT_EQ((result.X - result.X.transpose()).norm(), 0.0);
    EXPECT_GE(min_symmetric_eigenvalue(result.X), -1e-9 * std::max(1.0, result.X.norm()));
    // K must be R^-1 B^T X.
    EXPECT_LT((R * result.K - B.transpose() * result.X).norm(), 1e-9 * std::max(1.0, (B.transpose() * result.X).norm()));
    worst_residual = std::max(worst_residual, result.relative_residual);
    worst_iterations = std::max(worst_iterations, result.iterations);
    passed += result.ok ? 1 : 0;
  }
  std::cout << "[ info ] " << passed << "/" << kCases << " random CARE cases ok, worst relative residual "
            << worst_residual << ", worst iterations " << worst_iterations << "\n";
}

TEST(SolveCare, ScalarAnalytic) {
  // x^2 - 2 a x - q = 0 with a = b = q = r = 1: x = 1 + sqrt(2).
  const MatrixXd one = MatrixXd::Constant(1, 1, 1.0);
  const RiccatiResult result = solve_care(one, one, one, one);
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_NEAR(result.X(0, 0), 1.0 + std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(result.K(0, 0), 1.0 + std::sqrt(2.0), 1e-13);
}

TEST(SolveCare, DoubleIntegratorClosedForm) {
  // x'' = u, Q = diag(q1, q2), R = r: with k1 = sqrt(q1 / r), the solution is
  // X = [[sqrt(q1) sqrt(q2 + 2 r k1), r k1], [r k1, r sqrt(q2 / r + 2 k1)]].
  const double q1 = 4.0, q2 = 3.0, r = 0.5;
  MatrixXd A(2, 2);
  A << 0.0, 1.0, 0.0, 0.0;
  MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const MatrixXd Q = Eigen::Vector2d(q1, q2).asDiagonal();
  const MatrixXd R = MatrixXd::Constant(1, 1, r);
  const double k1 = std::sqrt(q1 / r);
  const double k2 = std::sqrt(q2 / r + 2.0 * k1);
  MatrixXd expected(2, 2);
  expected << std::sqrt(q1) * std::sqrt(q2 + 2.0 * r * k1), r * k1, r * k1, r * k2;

  const RiccatiResult result = solve_care(A, B, Q, R);
  ASSERT_TRUE(result.ok) << result.message;
  EXPECT_LT((result.X - expected).norm(), 1e-12 * expected.norm());
  EXPECT_NEAR(result.K(0, 0), k1, 1e-12);
  EXPECT_NEAR(result.K(0, 1), k2, 1e-12);
}

TEST(SolveCare, UnstabilizableSystemIsReported) {
  // The unstable mode 1 is not reachable from the input.
  MatrixXd A(2, 2);
  A << 1.0, 0.0, 0.0, -2.0;
  MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const RiccatiResult result = solve_care(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
  EXPECT_FALSE(result.ok);
  EXPECT_FALSE(result.message.empty());
  std::cout << "[ info ] unstabilizable: " << result.message << "\n";
}

TEST(SolveCare, UncontrollableImaginaryAxisModeIsReported) {
  // An uncontrollable integrator puts Hamiltonian eigenvalues at 0.
  MatrixXd A(2, 2);
  A << 0.0, 0.0, 0.0, -1.0;
  MatrixXd B(2, 1);
  B << 0.0, 1.0;
  const RiccatiResult result = solve_care(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1));
  EXPECT_FALSE(result.ok);
  std::cout << "[ info ] imaginary-axis mode: " << result.message << "\n";
  // Undamped oscillator, uncontrollable: eigenvalues +-i.
  MatrixXd A2 = MatrixXd::Zero(3, 3);
  A2(0, 1) = 1.0;
  A2(1, 0) = -1.0;
  A2(2, 2) = -1.0;
  MatrixXd B2 = MatrixXd::Zero(3, 1);
  B2(2, 0) = 1.0;
  const RiccatiResult oscillator = solve_care(A2, B2, MatrixXd::Identity(3, 3), MatrixXd::Identity(1, 1));
  EXPECT_FALSE(oscillator.ok);
  std::cout << "[ info ] uncontrollable oscillator: " << oscillator.message << "\n";
}

TEST(SolveCare, RejectsBadInput) {
  const MatrixXd one = MatrixXd::Constant(1, 1, 1.0);
  EXPECT_FALSE(solve_care(one, MatrixXd::Ones(2, 1), one, one).ok);
  EXPECT_FALSE(solve_care(one, one, one, -one).ok);
  EXPECT_FALSE(solve_care(one, one, one, MatrixXd::Constant(1, 1, std::nan(""))).ok);
}

TEST(SolveCare, BoomCranePaperGain) {
  const CraneLinearisation crane = crane_linearisation();
  Eigen::VectorXd q_diagonal(8);
  q_diagonal << 1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3;
  const MatrixXd Q = q_diagonal.asDiagonal();
  const MatrixXd R = MatrixXd::Identity(2, 2);
  MatrixXd paper_gain(2, 8);
  paper_gain << -106.1665, 0, 89.6362, 0, -11.28, 0, 68.877, 0,  //
      0, -91.3357, 0, 31.6228, 0, -7.8488, 0, 52.3688;

  const RiccatiResult result = solve_care(crane.A, crane.B, Q, R);
  ASSERT_TRUE(result.ok) << result.message;
  std::cout << "[ info ] crane CARE: " << result.message << ", relative residual " << result.relative_residual
            << "\n[ info ] K =\n"
            << std::setprecision(9) << result.K << std::setprecision(6) << "\n";
  double worst_relative = 0.0;
  for (Eigen::Index i = 0; i < paper_gain.rows(); ++i) {
    for (Eigen::Index j = 0; j < paper_gain.cols(); ++j) {
      if (paper_gain(i, j) == 0.0) {
        EXPECT_LT(std::abs(result.K(i, j)), 1e-9) << "K(" << i << "," << j << ")";
      } else {
        const double relative = std::abs(result.K(i, j) - paper_gain(i, j)) / std::abs(paper_gain(i, j));
        worst_relative = std::max(worst_relative, relative);
        EXPECT_LT(relative, 1e-4) << "K(" << i << "," << j << ") = " << result.K(i, j) << " vs paper "
                                  << paper_gain(i, j);
      }
    }
  }
  std::cout << "[ info ] worst relative deviation from the paper's K: " << worst_relative << "\n";
}

}  // namespace
}  // namespace boomgov
