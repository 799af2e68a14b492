#pragma once
// The actuator limits |u_i| <= u_i,max as governor constraints (docs/erg.md, "Torque limits").
// For an applied reference v the inner loop u = -K(v3) (x - x_v) - K_i(v3) xi + u_eq(v) is affine
// in the state z = (x - x_v [, xi]), so sign * u_i <= limit is the state constraint
// b(v)^T z <= limit - sign u_i(x_v, v) with b(v) = -sign (K_i(v3) [, K_i,xi(v3)]). Both the normal
// and the offset are taken from the Controller at every evaluation (its gains at v3, its torque at
// x_v), never frozen at compile time, so a Controller whose gain, feed-forward or payload changes
// carries its torque constraints along. The Lyapunov matrix of each row is the node's serving v
// where the artifact has Lyapunov tables (certified over the node's interval, as every other
// constraint's), else the row's own, designed at design_pitch.
// Built once from an artifact (allocates); evaluation allocates nothing.

#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/controller.hpp"

namespace boomgov {

// The normal b of sign * u_input on the loop's error at applied pitch theta3: -sign K_input(theta3)^T
// (8 entries), with integral action followed by -sign K_i,xi(theta3)'s row (10 entries, the
// augmented state's order: x, then xi3, xi4).
Eigen::VectorXd torque_normal(const Controller& controller, double theta3, int input, double sign, bool integral);
// A torque row's design normal: torque_normal of the artifact's nominal controller at
// design_pitch (with integral action on the augmented state). Its direction picks the row's P,
// compiled at the design point and keyed in the Lyapunov tables: the compiler, the loader and
// the runtime all take it from here, so that the keys match.
Eigen::VectorXd design_torque_normal(const Artifact& artifact, int input, double sign);

class TorqueConstraintSet {
 public:
  explicit TorqueConstraintSet(const Artifact& artifact);

  struct Row {
    int input = 0;
    double sign = 1.0, limit = 0.0;
  };

  // min_t Delta_t (without the gain k), Delta_t = max(slack_t, 0)^2 / (b^T P^-1 b) - z^T P z about
  // the rest (x_v, xi_rest): slack_t = limit - sign u_i(x_v, v, xi_rest) (u_eq(v) - K_i xi_rest),
  // z = (x - x_v [, xi - xi_rest]) and P the row's at `node` (ConstraintSet::node_of(v): the node
  // serving v of the selected load case; 0 without tables). xi_rest is 0 for the level sets about
  // x_v, the disturbance estimate's rest for the prediction's terminal set; both are ignored
  // without integral action. The limiting row t (-1 if none, and then +infinity).
  double margin(const Controller& controller, const Vector8& x, const Vector2& xi, const Vector2& xi_rest, const Vector2& v,
                int node, int& limiting) const noexcept;
  // sqrt(b(v)^T P^-1 b(v)) of each row at `node` (margin()'s normaliser: Gamma_t = slack^2 / it^2).
  void normalisers(const Controller& controller, const Vector2& v, int node, double* out) const noexcept;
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
  // Whether the torque the loop commands at (x, xi, v) lies within every limit.
  bool admissible(const Controller& controller, const Vector8& x, const Vector2& xi, const Vector2& v) const noexcept;

  const std::vector<Row>& rows() const { return rows_; }
  std::size_t size() const { return rows_.size(); }
  bool empty() const { return rows_.empty(); }
  // Row t's P at `node`, as margin() uses it: 10 x 10 on (x - x_v, xi), without integral action
  // the 8 x 8 of x - x_v in its top-left corner and zeros beside it.
  const Matrix10& lyapunov_matrix(std::size_t t, int node) const noexcept { return P_[index(t, node)]; }
  int node_count() const { return node_count_; }

 private:
  std::size_t index(std::size_t t, int node) const noexcept {
    const int n = node >= 0 && node < node_count_ ? node : 0;
    return static_cast<std::size_t>(n) * rows_.size() + t;
  }
  // b(v) of every row at v3, padded to the augmented state (zeros for xi without integral action).
  void normals(const Controller& controller, double v3, Vector10* out) const noexcept;
  // z^T M z of a padded matrix.
  double form(const Matrix10& M, const Vector10& z) const noexcept;

  bool integral_ = false;
  int node_count_ = 1;
  std::vector<Row> rows_;
  std::vector<Matrix10> P_, P_inverse_;  // node by node, row by row; padded as lyapunov_matrix()
};

}  // namespace boomgov
