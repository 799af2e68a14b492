#pragma once
// The actuator limits |u_i| <= u_i,max as governor constraints (docs/erg.md, "Torque limits").
// For an applied reference v the inner loop u = -K(v3) (x - x_v) + u_eq(v) is affine in x, so
// sign * u_i <= limit is the state constraint b(v)^T (x - x_v) <= limit - sign u_i(x_v, v) with
// b(v) = -sign K_i(v3). Both the normal and the offset are taken from the Controller at every
// evaluation (its gain at v3, its torque at x_v), never frozen at compile time, so a Controller
// whose gain, feed-forward or payload changes carries its torque constraints along.
// Built once from an artifact (allocates); evaluation allocates nothing.

#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/controller.hpp"

namespace boomgov {

class TorqueConstraintSet {
 public:
  explicit TorqueConstraintSet(const Artifact& artifact);

  struct Row {
    int input = 0;
    double sign = 1.0, limit = 0.0;
    Matrix8 P = Matrix8::Identity();
    Matrix8 P_inverse = Matrix8::Identity();
  };

  // min_t Delta_t (without the gain k), Delta_t = max(slack_t(v), 0)^2 / (b^T P^-1 b) - e^T P e
  // with slack_t(v) = limit - sign u_i(x_v, v), e = x - x_v; the limiting row t (-1 if none,
  // and then +infinity).
  double margin(const Controller& controller, const Vector8& x, const Vector2& v, int& limiting) const noexcept;
  // The static slack of each row at v (what is left of the limit at equilibrium) as a distance
  // in v-space, for the navigation field: slack / |grad_v slack| (a Newton step to where the
  // static need reaches the limit; never more than the true distance where the need is concave
  // in v, as the gravity torque's sin v3 is), and the unit direction in which the slack grows.
  // `repels` false where the static need does not depend on v (the yaw torque's is zero).
  // Five controller evaluations in all (u_eq at v and at v +- h per axis), shared by the rows.
  struct StaticDistance {
    bool repels = false;
    double distance = 0.0;
    Vector2 away = Vector2::Zero();
  };
  static constexpr std::size_t kMaxRows = 4;  // two inputs, two signs
  void static_distances(const Controller& controller, const Vector2& v, StaticDistance* out) const noexcept;
  // Whether the torque the loop commands at (x, v) lies within every limit.
  bool admissible(const Controller& controller, const Vector8& x, const Vector2& v) const noexcept;

  const std::vector<Row>& rows() const { return rows_; }
  std::size_t size() const { return rows_.size(); }
  bool empty() const { return rows_.empty(); }

 private:
  std::vector<Row> rows_;
};

}  // namespace boomgov
