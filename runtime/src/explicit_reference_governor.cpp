#include "boomgov/runtime/explicit_reference_governor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace boomgov {

ExplicitReferenceGovernor::ExplicitReferenceGovernor(const Artifact& artifact, const Controller& controller,
                                                     const CraneModel& prediction_model)
    : controller_(controller),
      prediction_model_(prediction_model),
      erg_(artifact.erg),
      plant_step_(artifact.simulation.plant_step),
      prediction_steps_(artifact.simulation.governor_every),
      control_every_(artifact.simulation.control_every) {
  auto convert = [](const LinearConstraint& c) {
    HalfPlane h{c.beta, c.d, c.P, Vector2(c.beta(2), c.beta(3)), 0.0};
    h.beta_v_norm = h.beta_v.norm();
    return h;
  };
  for (const LinearConstraint& c : artifact.constraints) {
    constraints_.push_back(convert(c));
    names_.push_back(c.kind + " " + c.name);
  }
  // Edges are stored polygon by polygon so that each polygon is a contiguous range.
  for (const PolygonConstraint& p : artifact.polygons) {
    polygons_.push_back({static_cast<int>(edges_.size()), static_cast<int>(p.edges.size())});
    for (const int e : p.edges) edges_.push_back(convert(artifact.edges[static_cast<std::size_t>(e)]));
    std::string label = "polygon of";
    for (const std::string& o : p.obstacles) label += " " + o;
    names_.push_back(label);
  }
  maximising_edge_.assign(polygons_.size(), 0);
}

std::string ExplicitReferenceGovernor::describe(int limiting) const {
  if (limiting < 0 || limiting >= static_cast<int>(names_.size())) return "none";
  return names_[static_cast<std::size_t>(limiting)];
}

// Delta_i = Gamma_i(v) - V_i(x, v) with Gamma_i = max(d - beta^T x_v, 0)^2 / (beta^T P^-1 beta)
// (eq 22 with the sign kept; the compiler normalised beta^T P^-1 beta = 1) and
// V_i = (x - x_v)^T P_i (x - x_v).
double ExplicitReferenceGovernor::half_plane_margin(const HalfPlane& h, const Vector8& x, const Vector2& v) const noexcept {
  const double threshold = std::max(h.d - h.beta_v.dot(v), 0.0);
  Vector8 e = x;
  e(2) -= v(0);
  e(3) -= v(1);
  return threshold * threshold - e.dot(h.P * e);
}

double ExplicitReferenceGovernor::safety_margin(const Vector8& x, const Vector2& v, int& limiting) noexcept {
  double margin = std::numeric_limits<double>::infinity();
  limiting = -1;
  for (std::size_t i = 0; i < constraints_.size(); ++i) {
    const double m = half_plane_margin(constraints_[i], x, v);
    if (m < margin) {
      margin = m;
      limiting = static_cast<int>(i);
    }
  }
  // A union of half-planes is safe if any one of them is (eq 24): max over the polygon's edges.
  for (std::size_t j = 0; j < polygons_.size(); ++j) {
    const Polygon& p = polygons_[j];
    double best = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < p.edge_count; ++l) {
      const double m = half_plane_margin(edges_[static_cast<std::size_t>(p.first_edge + l)], x, v);
      if (m > best) {
        best = m;
        maximising_edge_[j] = p.first_edge + l;
      }
    }
    if (best < margin) {
      margin = best;
      limiting = static_cast<int>(constraints_.size() + j);
    }
  }
  return erg_.k * margin;
}

Vector2 ExplicitReferenceGovernor::navigation_field(const Vector2& requested, const Vector2& v) const noexcept {
  // Attraction (eq 26).
  const Vector2 to_goal = requested - v;
  Vector2 field = to_goal / std::max(to_goal.norm(), erg_.eta);
  // Repulsion (eqs 27-28) in v-space, away from each constraint that involves v, and from the
  // maximising half-plane of each polygon: weight max((zeta - dist)/(zeta - delta), 0) with dist
  // the distance of v to the half-plane's boundary.
  auto repel = [&](const HalfPlane& h) {
    if (h.beta_v_norm <= 0.0) return;
    const double distance = (h.d - h.beta_v.dot(v)) / h.beta_v_norm;
    const double weight = std::max((erg_.zeta - distance) / (erg_.zeta - erg_.delta), 0.0);
    field -= weight * h.beta_v / h.beta_v_norm;
  };
  for (const HalfPlane& h : constraints_) repel(h);
  for (std::size_t j = 0; j < polygons_.size(); ++j) repel(edges_[static_cast<std::size_t>(maximising_edge_[j])]);
  return field;
}

bool ExplicitReferenceGovernor::state_admissible(const Vector8& x) const noexcept {
  for (const HalfPlane& h : constraints_)
    if (h.beta.dot(x) > h.d) return false;
  for (const Polygon& p : polygons_) {
    bool inside = true;
    for (int l = 0; l < p.edge_count && inside; ++l) {
      const HalfPlane& h = edges_[static_cast<std::size_t>(p.first_edge + l)];
      inside = h.beta.dot(x) > h.d;
    }
    if (inside) return false;
  }
  return true;
}

bool ExplicitReferenceGovernor::predict(Vector8& x, const Vector2& v) const noexcept {
  Vector2 u = Vector2::Zero();
  for (int i = 0; i < prediction_steps_; ++i) {
    if (i % control_every_ == 0) u = controller_.torque(x, v);
    if (!rk4_step(prediction_model_, x, u, plant_step_)) return false;
  }
  return true;
}

GovernorOutput ExplicitReferenceGovernor::reset(const Vector8& x0, const Vector2& v0) noexcept {
  applied_ = v0;
  still_time_ = 0.0;
  int limiting = -1;
  const double margin = x0.allFinite() && v0.allFinite() ? safety_margin(x0, v0, limiting) : -1.0;
  infeasible_ = !x0.allFinite() || !state_admissible(x0) || margin < 0.0;
  return {applied_, infeasible_ ? GovernorStatus::infeasible_start : GovernorStatus::ok, margin, limiting};
}

GovernorOutput ExplicitReferenceGovernor::step(const Vector8& x, const Vector2& requested) noexcept {
  if (infeasible_) return {applied_, GovernorStatus::infeasible_start, 0.0, -1};
  if (!x.allFinite() || !requested.allFinite()) return {applied_, GovernorStatus::invalid_input, 0.0, -1};
  int limiting = -1;
  const double margin = safety_margin(x, applied_, limiting);
  const Vector2 field = navigation_field(requested, applied_);
  // Euler step of vdot = Delta rho (eq 21 / eq 29 with k only in Delta), clamped so that v never
  // overshoots r: with eta = 1e-3 and Ts = 0.01 s a plain step would oscillate inside the eta-ball.
  Vector2 increment = erg_.governor_period * std::max(margin, 0.0) * field;
  const double remaining = (requested - applied_).norm();
  if (increment.norm() > remaining) increment *= remaining / increment.norm();
  const Vector2 candidate = applied_ + increment;
  const Vector2 before = applied_;

  GovernorStatus status = GovernorStatus::ok;
  if (increment.squaredNorm() > 0.0) {
    // One-step check: keep the candidate only if the margin stays non-negative now and at the
    // state predicted one governor period ahead with the candidate held.
    int ignored = -1;
    Vector8 predicted = x;
    const bool safe = safety_margin(x, candidate, ignored) >= 0.0 && predict(predicted, candidate) &&
                      safety_margin(predicted, candidate, ignored) >= 0.0;
    if (safe) applied_ = candidate;
    else status = GovernorStatus::holding;
  } else if (remaining > 0.0) {
    status = GovernorStatus::holding;
  }
  if (remaining > erg_.stall_tolerance && (applied_ - before).norm() <= erg_.stall_tolerance)
    still_time_ += erg_.governor_period;
  else still_time_ = 0.0;
  if (still_time_ >= erg_.stall_time) status = GovernorStatus::stalled;
  return {applied_, status, margin, limiting};
}

}  // namespace boomgov
