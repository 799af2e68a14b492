#include "boomgov/runtime/lyapunov_table.hpp"

#include <algorithm>
#include <cmath>

namespace boomgov {

int LyapunovTable::node_of(double theta3v) const noexcept {
  // serves adjoin: node i serves [serves[i][0], serves[i][1]]; the upper end belongs to i + 1.
  int lo = 0, hi = static_cast<int>(nodes.size()) - 1;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (theta3v < nodes[static_cast<std::size_t>(mid)].serves[1]) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

const char* to_string(LyapunovScheme scheme) {
  return scheme == LyapunovScheme::pitch_table ? "pitch_table" : "design_pitch";
}

int LyapunovTable::key_of(int block, const std::vector<double>& direction) const noexcept {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k].block != block || keys[k].direction.size() != direction.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < direction.size() && same; ++i) same = std::abs(keys[k].direction[i] - direction[i]) <= 1e-9;
    if (same) return static_cast<int>(k);
  }
  return -1;
}

Eigen::VectorXd block_part(const Eigen::VectorXd& beta, int block, int size) {
  Eigen::VectorXd part = Eigen::VectorXd::Zero(size);
  const int entries = std::min(size, static_cast<int>(beta.size() / 2));
  for (int i = 0; i < entries; ++i) part(i) = beta(2 * i + block);
  return part;
}

Eigen::MatrixXd node_lyapunov_matrix(const LyapunovTable& table, const LyapunovNode& node, const Eigen::VectorXd& beta) {
  const int n = static_cast<int>(beta.size() / 2);
  int key[2];
  double a[2], c[2], norm2 = 0.0;
  for (int b = 0; b < 2; ++b) {
    const Eigen::VectorXd part = block_part(beta, b, n);
    key[b] = table.key_of(b, shape_direction(part));
    if (key[b] < 0 || static_cast<std::size_t>(key[b]) >= node.Q.size() || node.Q[static_cast<std::size_t>(key[b])].rows() != n) return {};
    a[b] = part.dot(node.Q[static_cast<std::size_t>(key[b])] * part);
    norm2 += part.squaredNorm();
  }
  lyapunov_coefficients(a, norm2, c);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (int b = 0; b < 2; ++b) {
    const Eigen::MatrixXd S = node.Q[static_cast<std::size_t>(key[b])].inverse();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) P(2 * i + b, 2 * j + b) = c[b] * 0.5 * (S(i, j) + S(j, i));
  }
  return P;
}

void block_scalings(const double a[2], double beta_norm2, double s[2]) noexcept {
  s[0] = s[1] = 1.0;
  if (a[0] > 0.0 && a[1] > 0.0) {
    s[0] = 0.5 * beta_norm2 / a[0];
    s[1] = 0.5 * beta_norm2 / a[1];
    for (int b = 0; b < 2; ++b) {
      if (s[b] > 1.0) {  // this block saturates at q_max: give the other block the rest
        s[b] = 1.0;
        s[1 - b] = std::min(1.0, (beta_norm2 - a[b]) / a[1 - b]);
      }
    }
  } else {
    for (int b = 0; b < 2; ++b)
      if (a[b] > 0.0) s[b] = std::min(1.0, beta_norm2 / a[b]);
  }
}

void lyapunov_coefficients(const double a[2], double beta_norm2, double c[2]) noexcept {
  double s[2];
  block_scalings(a, beta_norm2, s);
  const double level = s[0] * a[0] + s[1] * a[1];
  for (int b = 0; b < 2; ++b) c[b] = level / s[b];
}

std::vector<double> shape_direction(const Eigen::VectorXd& part) {
  const double norm = part.norm();
  if (!(norm > 0.0)) return {};
  Eigen::VectorXd unit = part / norm;
  for (Eigen::Index i = 0; i < unit.size(); ++i) {
    if (std::abs(unit(i)) <= 1e-12) continue;
    if (unit(i) < 0.0) unit = -unit;
    break;
  }
  return {unit.data(), unit.data() + unit.size()};
}

}  // namespace boomgov
