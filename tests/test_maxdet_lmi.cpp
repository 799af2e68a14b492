#include "boomgov/compiler/maxdet_lmi.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "boomgov/compiler/riccati.hpp"

namespace boomgov {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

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
double max_symmetric_eigenvalue(const MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}
double min_symmetric_eigenvalue(const MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}
double log_det(const MatrixXd& Q) {
  return 2.0 * Eigen::LLT<MatrixXd>(Q).matrixLLT().diagonal().array().log().sum();
}

// Exact feasibility (no tolerance), as the certificate demands.
bool feasible(const MaxDetProblem& problem, const MatrixXd& Q) {
  const Eigen::Index n = Q.rows();
  if (!(min_symmetric_eigenvalue(Q) > 0.0)) return false;
  if (max_symmetric_eigenvalue(problem.A * Q + Q * problem.A.transpose() + 2.0 * problem.alpha * Q) > 0.0)
    return false;
  if (min_symmetric_eigenvalue(problem.q_max * MatrixXd::Identity(n, n) - Q) < 0.0) return false;
  if (problem.direction && problem.direction->dot(Q * *problem.direction) > problem.bound) return false;
  return true;
}

void expect_valid_certificate(const MaxDetProblem& problem, const MaxDetResult& result) {
  const double scale = (problem.A.norm() + problem.alpha) * std::max(1.0, result.Q.norm());
  EXPECT_LE(result.certificate.lyapunov_max_eigenvalue, 1e-9 * scale);
  EXPECT_GE(result.certificate.bound_margin, -1e-12);
  EXPECT_GE(result.certificate.q_max_margin, -1e-12);
  EXPECT_GT(result.certificate.q_min_eigenvalue, 0.0);
  EXPECT_LT(result.certificate.duality_gap, 1e-6);
  EXPECT_NEAR(result.log_det, log_det(result.Q), 1e-9 * (1.0 + std::abs(result.log_det)));
}

// The paper's boom crane linearised at theta3 = pi/3 (states [th1, th2, th3,
// th4, dth1, dth2, dth3, dth4]) closed with the paper's printed LQR gain.
MatrixXd crane_closed_loop() {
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
  MatrixXd A = MatrixXd::Zero(8, 8);
  A.topRightCorner(4, 4).setIdentity();
  A.bottomLeftCorner(4, 4) = -mass_factor.solve(stiffness);
  MatrixXd B = MatrixXd::Zero(8, 2);
  B.bottomRows(4) = mass_factor.solve(input);
  MatrixXd K(2, 8);
  K << -106.1665, 0, 89.6362, 0, -11.28, 0, 68.877, 0,  //
      0, -91.3357, 0, 31.6228, 0, -7.8488, 0, 52.3688;
  return A - B * K;
}

const std::vector<Eigen::Index> kBlockOne{0, 2, 4, 6};  // th1, th3, dth1, dth3
const std::vector<Eigen::Index> kBlockTwo{1, 3, 5, 7};  // th2, th4, dth2, dth4

MaxDetProblem crane_block_problem(const std::vector<Eigen::Index>& block) {
  const MatrixXd closed_loop = crane_closed_loop();
  MaxDetProblem problem;
  problem.A = closed_loop(block, block);
  problem.alpha = 0.05;
  problem.direction = VectorXd::Unit(4, 1);  // th3 (resp. th4) is the block's second state
  problem.bound = 1.0;
  problem.q_max = 10.0;
  return problem;
}

TEST(SolveMaxDet, ScaledIdentityWithoutDirection) {
  MaxDetProblem problem;
  problem.A = -2.0 * MatrixXd::Identity(3, 3);
  problem.alpha = 0.5;
  problem.q_max = 3.0;
  const MaxDetResult result = solve_max_det(problem);
  ASSERT_TRUE(result.ok) << result.message;
  expect_valid_certificate(problem, result);
  EXPECT_LT((result.Q - 3.0 * MatrixXd::Identity(3, 3)).norm(), 1e-7);
  EXPECT_NEAR(result.log_det, 3.0 * std::log(3.0), 1e-7);
  EXPECT_LE(result.log_det, 3.0 * std::log(3.0));
  EXPECT_GE(result.log_det + result.certificate.duality_gap, 3.0 * std::log(3.0));
}

TEST(SolveMaxDet, ScalarWithDirection) {
  struct Case {
    double a, alpha, e, t, q_max;
  };
  for (const Case& c : {Case{1.0, 0.2, 2.0, 1.0, 5.0}, Case{3.0, 0.0, 0.5, 4.0, 2.0}, Case{0.5, 0.4, -1.0, 0.3, 0.3},
                        Case{100.0, 0.05, 1.0, 1.0, 10.0}}) {
    MaxDetProblem problem;
    problem.A = MatrixXd::Constant(1, 1, -c.a);
    problem.alpha = c.alpha;
    problem.direction = VectorXd::Constant(1, c.e);
    problem.bound = c.t;
    problem.q_max = c.q_max;
    const double expected = std::min(c.t / (c.e * c.e), c.q_max);
    const MaxDetResult result = solve_max_det(problem);
    ASSERT_TRUE(result.ok) << result.message;
    expect_valid_certificate(problem, result);
    EXPECT_NEAR(result.Q(0, 0), expected, 1e-7 * expected);
    EXPECT_LE(result.log_det, std::log(expected));
    EXPECT_GE(result.log_det + result.certificate.duality_gap, std::log(expected));
  }
}

TEST(SolveMaxDet, DiagonalWithFirstDirection) {
  // Sign flips Q -> S Q S (S = diag(+-1)) leave this problem invariant and
  // log det is strictly concave, so the optimum is diagonal; diagonal Q
  // always satisfies the Lyapunov LMI here, hence Q = diag(min(t, q_max), q_max...).
  MaxDetProblem problem;
  problem.A = Eigen::Vector4d(-1.0, -2.0, -3.0, -5.0).asDiagonal();
  problem.alpha = 0.5;
  problem.direction = VectorXd::Unit(4, 0);
  problem.bound = 0.5;
  problem.q_max = 2.0;
  const MaxDetResult result = solve_max_det(problem);
  ASSERT_TRUE(result.ok) << result.message;
  expect_valid_certificate(problem, result);
  const MatrixXd expected = Eigen::Vector4d(0.5, 2.0, 2.0, 2.0).asDiagonal();
  EXPECT_LT((result.Q - expected).norm(), 1e-7);
  EXPECT_NEAR(result.log_det, log_det(expected), 1e-7);
}

TEST(SolveMaxDet, NonNormalTwoByTwoAgainstBruteForce) {
  // The Lyapunov LMI is active here and its feasible cone is thin (A is far
  // from normal), so search it through a fat parametrisation instead: every
  // feasible Q is Q = s Lyap(M), Lyap(M) solving A' X + X A'^T = -M for M >= 0
  // with tr M = 1, i.e. M = [[1 + u, v], [v, 1 - u]] / 2 on the unit disk, and
  // log det grows with s, so the best s is the largest one the q_max and bound
  // constraints allow. Grid over the disk, then a shrinking pattern search.
  MaxDetProblem problem;
  problem.A.resize(2, 2);
  problem.A << -1.0, 8.0, 0.0, -2.0;
  problem.alpha = 0.2;
  problem.direction = Eigen::Vector2d(1.0, 1.0);
  problem.bound = 3.0;
  problem.q_max = 4.0;
  const MaxDetResult result = solve_max_det(problem);
  ASSERT_TRUE(result.ok) << result.message;
  expect_valid_certificate(problem, result);

  // vec(A' X + X A'^T) = (I kron A' + A' kron I) vec(X), solved directly.
  const MatrixXd shifted = problem.A + problem.alpha * MatrixXd::Identity(2, 2);
  MatrixXd kronecker(4, 4);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l)
          kronecker(2 * i + k, 2 * j + l) = (i == j ? shifted(k, l) : 0.0) + (k == l ? shifted(i, j) : 0.0);
  const Eigen::FullPivLU<MatrixXd> lyapunov(kronecker);
  const double minus_infinity = -std::numeric_limits<double>::infinity();
  auto value_at = [&](double u, double v) {
    if (u * u + v * v > 1.0) return minus_infinity;
    MatrixXd M(2, 2);
    M << 0.5 * (1.0 + u), 0.5 * v, 0.5 * v, 0.5 * (1.0 - u);
    const VectorXd solved = lyapunov.solve(-M.reshaped());
    MatrixXd X = solved.reshaped(2, 2);
    X = 0.5 * (X + X.transpose()).eval();
    const double scale = std::min(problem.q_max / max_symmetric_eigenvalue(X),
                                  problem.bound / problem.direction->dot(X * *problem.direction));
    const double determinant = X.determinant();
    return determinant > 0.0 ? std::log(scale * scale * determinant) : minus_infinity;
  };
  double best = minus_infinity;
  double best_u = 0.0, best_v = 0.0;
  constexpr int kGrid = 200;
  for (int i = -kGrid; i <= kGrid; ++i)
    for (int j = -kGrid; j <= kGrid; ++j) {
      const double u = static_cast<double>(i) / kGrid, v = static_cast<double>(j) / kGrid;
      const double value = value_at(u, v);
      if (value > best) std::tie(best, best_u, best_v) = std::make_tuple(value, u, v);
    }
  ASSERT_TRUE(std::isfinite(best));
  for (double step = 1.0 / kGrid; step > 1e-13; step *= 0.5) {
    for (bool improved = true; improved;) {
      improved = false;
      for (int direction = 0; direction < 16; ++direction) {
        const double angle = 2.0 * std::numbers::pi * direction / 16.0;
        // Points beyond the disk are pulled back onto it (rank-one M).
        double u = best_u + step * std::cos(angle), v = best_v + step * std::sin(angle);
        const double radius = std::hypot(u, v);
        if (radius > 1.0) u /= radius, v /= radius;
        const double value = value_at(u, v);
        if (value > best) {
          std::tie(best, best_u, best_v) = std::make_tuple(value, u, v);
          improved = true;
        }
      }
    }
  }
  std::cout << "[ info ] 2x2 brute force best log det " << std::setprecision(12) << best << " (M radius "
            << std::hypot(best_u, best_v) << "), solver " << result.log_det << ", gap "
            << result.certificate.duality_gap << ", Newton iterations " << result.newton_iterations
            << std::setprecision(6) << "\n";
  EXPECT_LE(best, result.log_det + result.certificate.duality_gap + 1e-10);
  EXPECT_GT(best, result.log_det - 1e-7);
  // The Lyapunov LMI is active at the optimum.
  EXPECT_GT(result.certificate.lyapunov_max_eigenvalue, -1e-6);
}

TEST(SolveMaxDet, RandomHurwitzCertificatesAndLocalOptimality) {
  std::mt19937 engine(4242);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  constexpr int kCases = 100;
  int passed = 0;
  int worst_iterations = 0;
  int feasible_perturbations = 0;
  double worst_gap = 0.0;
  double worst_lyapunov = -std::numeric_limits<double>::infinity();
  double worst_margin = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < kCases; ++trial) {
    const Eigen::Index n = 2 + trial % 5;  // 2..6
    MaxDetProblem problem;
    MatrixXd A = random_matrix(engine, n, n) * (0.5 + 3.0 * uniform(engine));
    const double decay = 0.1 + 2.0 * uniform(engine);
    A -= (max_real_eigenvalue(A) + decay) * MatrixXd::Identity(n, n);
    problem.A = A;
    problem.alpha = 0.8 * decay * uniform(engine);
    if (trial % 2 == 0) problem.direction = random_matrix(engine, n, 1).col(0);
    problem.bound = 0.1 + 2.0 * uniform(engine);
    problem.q_max = 0.5 + 10.0 * uniform(engine);

    const MaxDetResult result = solve_max_det(problem);
    ASSERT_TRUE(result.ok) << "trial " << trial << ": " << result.message;
    expect_valid_certificate(problem, result);
    const double gap = result.certificate.duality_gap;
    worst_gap = std::max(worst_gap, gap);
    worst_iterations = std::max(worst_iterations, result.newton_iterations);
    worst_lyapunov = std::max(worst_lyapunov, result.certificate.lyapunov_max_eigenvalue /
                                                  ((problem.A.norm() + problem.alpha) * result.Q.norm()));
    worst_margin = std::min({worst_margin, result.certificate.bound_margin, result.certificate.q_max_margin});

    // Random symmetric perturbations: any feasible one must not beat the gap.
    for (int sample = 0; sample < 20; ++sample) {
      MatrixXd D = random_matrix(engine, n, n);
      D = (D + D.transpose()).eval();
      D /= D.norm();
      for (double step : {1e-6, 1e-4, 1e-2, 1e-1}) {
        const MatrixXd candidate = result.Q + step * result.Q.norm() * D;
        if (!feasible(problem, candidate)) continue;
        ++feasible_perturbations;
        EXPECT_LE(log_det(candidate), result.log_det + gap + 1e-12) << "trial " << trial;
      }
    }
    // Convex combinations with other feasible points (always feasible).
    const MatrixXd shifted = problem.A + problem.alpha * MatrixXd::Identity(n, n);
    for (int sample = 0; sample < 5; ++sample) {
      const MatrixXd C = random_matrix(engine, n, n);
      MatrixXd other = *solve_lyapunov(shifted, C * C.transpose() + 1e-3 * MatrixXd::Identity(n, n));
      double shrink = 0.999 * problem.q_max / max_symmetric_eigenvalue(other);
      if (problem.direction)
        shrink = std::min(shrink, 0.999 * problem.bound / problem.direction->dot(other * *problem.direction));
      other *= shrink;
      ASSERT_TRUE(feasible(problem, other));
      for (double weight : {1e-4, 1e-2, 0.3}) {
        const MatrixXd candidate = (1.0 - weight) * result.Q + weight * other;
        if (!feasible(problem, candidate)) continue;  // only rounding can exclude it
        ++feasible_perturbations;
        EXPECT_LE(log_det(candidate), result.log_det + gap + 1e-12) << "trial " << trial;
      }
    }
    passed += result.ok ? 1 : 0;
  }
  std::cout << "[ info ] " << passed << "/" << kCases << " random max-det cases ok; worst gap " << worst_gap
            << ", worst Newton iterations " << worst_iterations << ", worst relative Lyapunov max eig "
            << worst_lyapunov << ", worst margin " << worst_margin << ", feasible perturbations checked "
            << feasible_perturbations << "\n";
  EXPECT_GT(feasible_perturbations, 500);
}

TEST(SolveMaxDet, DecayRateTooLargeIsInfeasible) {
  MaxDetProblem problem;
  problem.A.resize(2, 2);
  problem.A << -1.0, 3.0, 0.0, -4.0;
  problem.alpha = 1.0;  // A + I has eigenvalue 0
  EXPECT_FALSE(solve_max_det(problem).ok);
  problem.alpha = 2.0;
  const MaxDetResult result = solve_max_det(problem);
  EXPECT_FALSE(result.ok);
  EXPECT_NE(result.message.find("infeasible"), std::string::npos) << result.message;
}

// Several loops whose common Lyapunov matrix is not the first loop's Lyapunov solution (the load
// cases' true payloads, docs/erg.md): A and A^T with A = [-1 a; 0 -1] share Q = I exactly while
// A + A^T < 0 (a < 2), but A's own solution of A Q + Q A^T = -I does not decrease along A^T for
// a = 1.8. The phase 1 finds a start; the result certifies both. With a = 2.5 it is refused:
// there diagonal Q need a < 2, and a search over every Q = [p r; r 1] (log p in [-3, 3], |r| up
// to sqrt(p)) finds none either.
TEST(SolveMaxDet, LoopsWithoutACommonFirstSolutionStartFromThePhaseOne) {
  for (const double a : {1.8, 2.5}) {
    MaxDetProblem problem;
    problem.A.resize(2, 2);
    problem.A << -1.0, a, 0.0, -1.0;
    problem.also = {MatrixXd(problem.A.transpose())};
    problem.alpha = 0.05;
    problem.q_max = 2.0;
    const MatrixXd start = (Eigen::Matrix2d() << 1.0 + a * a / 4.0, a / 4.0, a / 4.0, 0.5).finished();  // A's own solution (x 2)
    const MatrixXd along = problem.also[0] * start + start * problem.also[0].transpose();
    ASSERT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(along).eigenvalues().maxCoeff(), 0.0) << "the first start is not interior";
    const MaxDetResult result = solve_max_det(problem);
    if (a > 2.0) {
      EXPECT_FALSE(result.ok);
      EXPECT_NE(result.message.find("no common Lyapunov matrix"), std::string::npos) << result.message;
      continue;
    }
    ASSERT_TRUE(result.ok) << result.message;
    expect_valid_certificate(problem, result);
    const MatrixXd shifted = problem.also[0] + problem.alpha * MatrixXd::Identity(2, 2);
    EXPECT_LT(Eigen::SelfAdjointEigenSolver<MatrixXd>(shifted * result.Q + result.Q * shifted.transpose()).eigenvalues().maxCoeff(), 0.0);
  }
}

TEST(SolveMaxDet, RejectsBadInput) {
  MaxDetProblem problem;
  problem.A = -MatrixXd::Identity(2, 2);
  problem.direction = VectorXd::Ones(3);
  EXPECT_FALSE(solve_max_det(problem).ok);
  problem.direction.reset();
  problem.q_max = 0.0;
  EXPECT_FALSE(solve_max_det(problem).ok);
}

TEST(SolveMaxDet, CraneBlocks) {
  const MatrixXd closed_loop = crane_closed_loop();
  // The paper's K keeps the two planes decoupled.
  double coupling = 0.0;
  for (Eigen::Index i : kBlockOne)
    for (Eigen::Index j : kBlockTwo)
      coupling = std::max({coupling, std::abs(closed_loop(i, j)), std::abs(closed_loop(j, i))});
  EXPECT_LT(coupling, 1e-12 * closed_loop.norm());

  int block_number = 1;
  for (const auto* block : {&kBlockOne, &kBlockTwo}) {
    const MaxDetProblem problem = crane_block_problem(*block);
    ASSERT_LT(max_real_eigenvalue(problem.A) + problem.alpha, 0.0);
    const MaxDetResult result = solve_max_det(problem);
    ASSERT_TRUE(result.ok) << "block " << block_number << ": " << result.message;
    expect_valid_certificate(problem, result);
    EXPECT_LT(result.newton_iterations, 150);
    std::cout << "[ info ] crane block " << block_number << ": " << result.message << "\n  log det " << result.log_det
              << ", Newton iterations " << result.newton_iterations << ", gap " << result.certificate.duality_gap
              << ", decrement " << result.certificate.newton_decrement << "\n  Lyapunov max eig "
              << result.certificate.lyapunov_max_eigenvalue << ", bound margin " << result.certificate.bound_margin
              << ", q_max margin " << result.certificate.q_max_margin << ", q_min "
              << result.certificate.q_min_eigenvalue << "\n  Q =\n"
              << result.Q << "\n";
    ++block_number;
  }
}

TEST(SolveMaxDet, CraneBlockSolveTime) {
  const MaxDetProblem problem = crane_block_problem(kBlockOne);
  constexpr int kRepetitions = 50;
  const auto start = std::chrono::steady_clock::now();
  int iterations = 0;
  for (int repetition = 0; repetition < kRepetitions; ++repetition) {
    iterations += solve_max_det(problem).newton_iterations;
  }
  const auto elapsed = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start);
  std::cout << "[ info ] one 4x4 crane block solve: " << elapsed.count() / kRepetitions << " us ("
            << iterations / kRepetitions << " Newton iterations)\n";
}

}  // namespace
}  // namespace boomgov
