#include "boomgov/runtime/torque_constraints.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace boomgov {

TorqueConstraintSet::TorqueConstraintSet(const Artifact& artifact) {
  for (const TorqueConstraint& c : artifact.torque_constraints) {
    if (rows_.size() == kMaxRows) break;  // validation allows no more (both signs of two inputs)
    Row r;
    r.input = c.input;
    r.sign = c.sign;
    r.limit = c.limit;
    r.P = c.P;
    r.P_inverse = c.P.inverse();
    rows_.push_back(r);
  }
}

double TorqueConstraintSet::margin(const Controller& controller, const Vector8& x, const Vector2& v, int& limiting) const noexcept {
  limiting = -1;
  double best = std::numeric_limits<double>::infinity();
  if (rows_.empty()) return best;
  const Vector8 xv = equilibrium_state(v);
  const Matrix28 K = controller.gain_at(v(0));
  const Vector2 at_rest = controller.torque(xv, v);  // u_eq(v), through the controller
  const Vector8 e = x - xv;
  for (std::size_t t = 0; t < rows_.size(); ++t) {
    const Row& r = rows_[t];
    const Vector8 b = -r.sign * K.row(r.input).transpose();
    const double level = b.dot(r.P_inverse * b);
    const double slack = std::max(r.limit - r.sign * at_rest(r.input), 0.0);
    // A row with no dependence on x (a zero gain row) holds or fails by its slack alone.
    const double m = level > 0.0 ? slack * slack / level - e.dot(r.P * e)
                                 : (slack > 0.0 ? std::numeric_limits<double>::infinity() : -e.dot(r.P * e));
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

bool TorqueConstraintSet::admissible(const Controller& controller, const Vector8& x, const Vector2& v) const noexcept {
  if (rows_.empty()) return true;
  const Vector2 u = controller.torque(x, v);
  for (const Row& r : rows_)
    if (r.sign * u(r.input) > r.limit) return false;
  return true;
}

}  // namespace boomgov
