#include "boomgov/runtime/torque_constraints.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "boomgov/runtime/lyapunov_table.hpp"

namespace boomgov {

Eigen::VectorXd torque_normal(const Controller& controller, double theta3, int input, double sign, bool integral) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(integral ? 10 : 8);
  b.head<8>() = -sign * controller.gain_at(theta3).row(input).transpose();
  if (integral) b.tail<2>() = -sign * controller.integral_gain_at(theta3).row(input).transpose();
  return b;
}

Eigen::VectorXd design_torque_normal(const Artifact& artifact, int input, double sign) {
  return torque_normal(artifact.controller(), artifact.design_pitch, input, sign, artifact.integral.enabled);
}

namespace {

// P (8 x 8 or 10 x 10) padded to the augmented state's 10 x 10, and its inverse padded alike.
void padded(const Eigen::MatrixXd& P, Matrix10& out, Matrix10& inverse) {
  const Eigen::Index n = P.rows();
  out = Matrix10::Zero();
  inverse = Matrix10::Zero();
  out.topLeftCorner(n, n) = P;
  inverse.topLeftCorner(n, n) = P.inverse();
}

}  // namespace

TorqueConstraintSet::TorqueConstraintSet(const Artifact& artifact) : integral_(artifact.integral.enabled) {
  std::vector<Eigen::MatrixXd> own;
  for (const TorqueConstraint& c : artifact.torque_constraints) {
    if (rows_.size() == kMaxRows) break;  // validation allows no more (both signs of two inputs)
    rows_.push_back({c.input, c.sign, c.limit});
    own.push_back(integral_ ? Eigen::MatrixXd(c.P_augmented) : Eigen::MatrixXd(c.P));
  }
  // The nodes in ConstraintSet's numbering: the load cases' tables one after another.
  std::vector<std::pair<const LyapunovTable*, const LyapunovNode*>> nodes;
  for (const LyapunovTable& t : artifact.lyapunov_tables)
    for (const LyapunovNode& n : t.nodes) nodes.emplace_back(&t, &n);
  node_count_ = std::max<int>(1, static_cast<int>(nodes.size()));
  P_.resize(static_cast<std::size_t>(node_count_) * rows_.size());
  P_inverse_.resize(P_.size());
  for (std::size_t t = 0; t < rows_.size(); ++t) {
    const Eigen::VectorXd b = design_torque_normal(artifact, rows_[t].input, rows_[t].sign);
    for (int node = 0; node < node_count_; ++node) {
      // The node's P of the design normal's direction (any P certified at v bounds the
      // torque; the design normal keeps it tight); the row's own P where the table has none of
      // that direction (an artifact built in code: the loader refuses one from a file).
      Eigen::MatrixXd P;
      if (!nodes.empty() && b.norm() > 0.0)
        P = node_lyapunov_matrix(*nodes[static_cast<std::size_t>(node)].first, *nodes[static_cast<std::size_t>(node)].second, b / b.norm());
      if (P.size() == 0) P = own[t];
      padded(P, P_[index(t, node)], P_inverse_[index(t, node)]);
    }
  }
}

double TorqueConstraintSet::form(const Matrix10& M, const Vector10& z) const noexcept {
  // Without integral action only the 8 x 8 corner is non-zero.
  if (integral_) return z.dot(M * z);
  return z.head<8>().dot(M.topLeftCorner<8, 8>() * z.head<8>());
}

void TorqueConstraintSet::normals(const Controller& controller, double v3, Vector10* out) const noexcept {
  const Matrix28 K = controller.gain_at(v3);
  const Matrix2 K_xi = integral_ ? controller.integral_gain_at(v3) : Matrix2::Zero();
  for (std::size_t t = 0; t < rows_.size(); ++t) {
    const Row& r = rows_[t];
    out[t].head<8>() = -r.sign * K.row(r.input).transpose();
    out[t].tail<2>() = -r.sign * K_xi.row(r.input).transpose();
  }
}

void TorqueConstraintSet::normalisers(const Controller& controller, const Vector2& v, int node, double* out) const noexcept {
  Vector10 b[kMaxRows];
  normals(controller, v(0), b);
  for (std::size_t t = 0; t < rows_.size(); ++t) out[t] = std::sqrt(std::max(form(P_inverse_[index(t, node)], b[t]), 0.0));
}

double TorqueConstraintSet::margin(const Controller& controller, const Vector8& x, const Vector2& xi, const Vector2& xi_rest,
                                   const Vector2& v, int node, int& limiting) const noexcept {
  limiting = -1;
  double best = std::numeric_limits<double>::infinity();
  if (rows_.empty()) return best;
  const Vector8 xv = equilibrium_state(v);
  // The torque commanded at the rest (x_v, xi_rest), through the controller: u_eq(v) - K_i xi_rest.
  const Vector2 at_rest = controller.torque(xv, v, xi_rest);
  Vector10 z;
  z << x - xv, integral_ ? Vector2(xi - xi_rest) : Vector2::Zero();
  Vector10 b[kMaxRows];
  normals(controller, v(0), b);
  for (std::size_t t = 0; t < rows_.size(); ++t) {
    const Row& r = rows_[t];
    const std::size_t i = index(t, node);
    const double level = form(P_inverse_[i], b[t]);
    const double slack = std::max(r.limit - r.sign * at_rest(r.input), 0.0);
    const double V = form(P_[i], z);
    // A row with no dependence on the state (a zero gain row) holds or fails by its slack alone.
    const double m = level > 0.0 ? slack * slack / level - V : (slack > 0.0 ? std::numeric_limits<double>::infinity() : -V);
    if (m < best) {
      best = m;
      limiting = static_cast<int>(t);
    }
  }
  return best;
}

void TorqueConstraintSet::static_distances(const Controller& controller, const Vector2& v, StaticDistance* out) const noexcept {
  if (rows_.empty()) return;
  auto at_rest = [&](const Vector2& w) -> Vector2 { return controller.torque(equilibrium_state(w), w); };
  constexpr double kStep = 1e-5;  // [rad] central differences
  const Vector2 here = at_rest(v);
  Eigen::Matrix2d jacobian;  // d u_eq / d v: column k for axis k
  for (int k = 0; k < 2; ++k) {
    Vector2 plus = v, minus = v;
    plus(k) += kStep;
    minus(k) -= kStep;
    jacobian.col(k) = (at_rest(plus) - at_rest(minus)) / (2.0 * kStep);
  }
  for (std::size_t t = 0; t < rows_.size(); ++t) {
    const Row& r = rows_[t];
    const Vector2 gradient = -r.sign * jacobian.row(r.input).transpose();  // of the slack
    const double norm = gradient.norm();
    // Below 1e-9 of the limit per rad the need is flat (the yaw torque's, or the gravity torque
    // at 90 deg): a Newton step would not reach a boundary.
    out[t].repels = norm > 1e-9 * r.limit;
    if (!out[t].repels) continue;
    out[t].distance = (r.limit - r.sign * here(r.input)) / norm;
    out[t].away = gradient / norm;
  }
}

bool TorqueConstraintSet::admissible(const Controller& controller, const Vector8& x, const Vector2& xi, const Vector2& v) const noexcept {
  if (rows_.empty()) return true;
  const Vector2 u = controller.torque(x, v, xi);
  for (const Row& r : rows_)
    if (r.sign * u(r.input) > r.limit) return false;
  return true;
}

}  // namespace boomgov
