#include "boomgov/compiler/lyapunov_design.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <mutex>

#include "boomgov/compiler/maxdet_lmi.hpp"
#include "boomgov/runtime/closed_loop.hpp"
#include "boomgov/runtime/lyapunov_table.hpp"

namespace boomgov {
namespace {

// Block b holds the states 2 i + b (kBlockIndices for N = 8).
template <int N>
Eigen::Matrix<double, N / 2, N / 2> block_of(const Eigen::Matrix<double, N, N>& M, int a, int b) {
  Eigen::Matrix<double, N / 2, N / 2> out;
  for (int i = 0; i < N / 2; ++i)
    for (int j = 0; j < N / 2; ++j) out(i, j) = M(2 * i + a, 2 * j + b);
  return out;
}

template <int N>
Eigen::Matrix<double, N / 2, 1> block_vector(const Eigen::Matrix<double, N, 1>& v, int block) {
  Eigen::Matrix<double, N / 2, 1> out;
  for (int i = 0; i < N / 2; ++i) out(i) = v(2 * i + block);
  return out;
}

// solve_max_det remembered by its exact data, process-wide: every site of a campaign, and every
// compile of one crane, designs the same block shapes at the same pitches (the pitch table's
// nodes, docs/erg.md); the solver is deterministic, so a remembered result is the result.
MaxDetResult solve_max_det_memo(const MaxDetProblem& problem) {
  static std::mutex mutex;
  static std::map<std::vector<double>, MaxDetResult> known;
  constexpr std::size_t kMaxRemembered = 100000;
  std::vector<double> key(problem.A.data(), problem.A.data() + problem.A.size());
  key.push_back(problem.alpha);
  key.push_back(problem.q_max);
  key.push_back(problem.bound);
  if (problem.direction) key.insert(key.end(), problem.direction->data(), problem.direction->data() + problem.direction->size());
  key.push_back(problem.direction ? 1.0 : 0.0);
  key.push_back(static_cast<double>(problem.also.size()));
  for (const Eigen::MatrixXd& A : problem.also) key.insert(key.end(), A.data(), A.data() + A.size());
  {
    const std::lock_guard lock(mutex);
    const auto found = known.find(key);
    if (found != known.end()) return found->second;
  }
  MaxDetResult r = solve_max_det(problem);
  const std::lock_guard lock(mutex);
  if (known.size() >= kMaxRemembered) known.clear();
  known.emplace(std::move(key), r);
  return r;
}

}  // namespace

double default_decay_rate(const Matrix8& closed_loop) {
  return -0.25 * largest_real_part(closed_loop);
}

double default_decay_rate(const Eigen::Matrix<double, 10, 10>& closed_loop) {
  return -0.25 * largest_real_part(closed_loop);
}

bool certifies(const Matrix8& P, const Matrix8& closed_loop) {
  const Matrix8 L = closed_loop.transpose() * P + P * closed_loop;
  return Eigen::SelfAdjointEigenSolver<Matrix8>(0.5 * (L + L.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff() < 0.0;
}

bool certifies(const Eigen::Matrix<double, 10, 10>& P, const Eigen::Matrix<double, 10, 10>& closed_loop) {
  using M = Eigen::Matrix<double, 10, 10>;
  const M L = closed_loop.transpose() * P + P * closed_loop;
  return Eigen::SelfAdjointEigenSolver<M>(0.5 * (L + L.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff() < 0.0;
}

template <int N>
LyapunovDesignerN<N>::LyapunovDesignerN(const Matrix& closed_loop, double alpha, double q_max, const std::vector<Matrix>& also)
    : closed_loop_(closed_loop), also_(also), alpha_(alpha), q_max_(q_max) {
  decoupled_ = true;
  for (std::size_t k = 0; k <= also.size(); ++k) decoupled_ = decoupled_ && loop_decouples(k == 0 ? closed_loop : also[k - 1]);
}

template <int N>
bool LyapunovDesignerN<N>::shape(int block, const BlockVector& direction, const Shape*& out, std::string& error) {
  // Key: the block and the unit direction rounded to 12 digits (zero vector = no direction).
  std::vector<double> key{static_cast<double>(block)};
  for (int i = 0; i < kBlock; ++i) key.push_back(std::round(direction(i) * 1e12) / 1e12);
  const auto found = shapes_.find(key);
  if (found != shapes_.end()) {
    out = &found->second;
    return true;
  }
  MaxDetProblem problem;
  problem.A = block_of<N>(closed_loop_, block, block);
  for (const Matrix& loop : also_) problem.also.push_back(block_of<N>(loop, block, block));
  problem.alpha = alpha_;
  problem.q_max = q_max_;
  problem.bound = 1.0;
  if (direction.squaredNorm() > 0.0) problem.direction = Eigen::VectorXd(direction);
  const MaxDetResult r = solve_max_det_memo(problem);
  ++solves_;
  if (!r.ok) {
    error = "Lyapunov LMI of block " + std::to_string(block + 1) + " has no solution: " + r.message;
    return false;
  }
  out = &shapes_.emplace(key, Shape{r.Q, r.certificate.duality_gap}).first->second;
  return true;
}

template <int N>
bool LyapunovDesignerN<N>::block_shape(int block, const BlockVector& direction, BlockMatrix& Q, std::string& error) {
  const Shape* found = nullptr;
  if (!shape(block, direction, found, error)) return false;
  Q = found->Q;
  return true;
}

template <int N>
bool LyapunovDesignerN<N>::design(const Vector& beta, LyapunovMatrixN<N>& out, std::string& error) {
  const double beta_norm2 = beta.squaredNorm();
  if (!(beta_norm2 > 0.0)) {
    error = "constraint with a zero normal";
    return false;
  }
  Matrix Q = Matrix::Zero();
  double gap = 0.0;
  if (decoupled_) {
    // Q = blockdiag(s1 Q1, s2 Q2), Qj the block's shape for the unit direction of beta's part
    // in it (e^T Qj e <= 1). log det Q = n log s1 + n log s2 + const (n = N/2) is maximised subject to
    // s1 a1 + s2 a2 <= |beta|^2 (aj = |beta_j|^2 e^T Qj e) and sj <= 1 (keeps Q <= q_max I).
    const Shape* shapes[2];
    double a[2];
    for (int b = 0; b < 2; ++b) {
      const BlockVector part = block_vector<N>(beta, b);
      const double norm = part.norm();
      const BlockVector direction = norm > 0.0 ? BlockVector(part / norm) : BlockVector::Zero();
      if (!shape(b, direction, shapes[b], error)) return false;
      a[b] = norm > 0.0 ? part.dot(shapes[b]->Q * part) : 0.0;
      gap = std::max(gap, shapes[b]->gap);
    }
    double s[2];
    block_scalings(a, beta_norm2, s);
    for (int b = 0; b < 2; ++b)
      for (int i = 0; i < kBlock; ++i)
        for (int j = 0; j < kBlock; ++j) Q(2 * i + b, 2 * j + b) = s[b] * shapes[b]->Q(i, j);
  } else {
    MaxDetProblem problem;
    problem.A = closed_loop_;
    problem.alpha = alpha_;
    problem.q_max = q_max_;
    problem.direction = Eigen::VectorXd(beta / std::sqrt(beta_norm2));
    problem.bound = 1.0;
    const MaxDetResult r = solve_max_det(problem);
    ++solves_;
    if (!r.ok) {
      error = "Lyapunov LMI has no solution: " + r.message;
      return false;
    }
    Q = r.Q;
    gap = r.certificate.duality_gap;
  }
  // Normalise: beta^T P^-1 beta = 1 (the ERG gain k then means the same for every constraint).
  const double level = beta.dot(Q * beta);
  Q /= level;
  out.P = Q.inverse();
  out.P = 0.5 * (out.P + out.P.transpose());
  const Matrix L = closed_loop_ * Q + Q * closed_loop_.transpose() + 2.0 * alpha_ * Q;
  out.certificate.lyapunov_max_eigenvalue =
      Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (L + L.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  out.certificate.q_min_eigenvalue = Eigen::SelfAdjointEigenSolver<Matrix>(Q, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  out.certificate.duality_gap = gap;
  out.certificate.normalisation = beta.dot(out.P.ldlt().solve(beta));
  return true;
}

template class LyapunovDesignerN<8>;
template class LyapunovDesignerN<10>;

}  // namespace boomgov
