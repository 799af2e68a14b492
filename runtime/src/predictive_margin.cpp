#include "boomgov/runtime/predictive_margin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "boomgov/runtime/integrator.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

// A constraint's term at one sample: with s its slack there (less the discretisation allowance)
// and s_v = max(d - beta^T x_v, 0) its slack at rest at v (sqrt(Gamma)), c = s_v^2 - (s_v - s^)^2,
// s^ = min(s, s_v): Gamma less the square of how far the state has come towards the constraint
// from x_v. c >= 0 exactly where s >= 0, c = 0 on the constraint, c = Gamma at rest; and as
// (beta^T e)^2 <= e^T P e (beta^T P^-1 beta = 1), c >= Gamma - V(x(t)): along a trajectory on
// which V does not grow the predictive margin is never below the Lyapunov one (docs/erg.md).
double term(double s, double s_v) noexcept {
  const double at_rest = std::max(s_v, 0.0);
  const double used = std::min(s, at_rest);
  return used * (2.0 * at_rest - used);
}

// The slack of a linear constraint at sample x less the discretisation allowance h/2 |g'|:
// every instant of the prediction lies within h/2 of a sample, and to second order in h the
// slack between two samples is no lower than the nearer sample's less h/2 its rate (docs/erg.md).
// The compiler's constraints act on the angles only (artifact validation), so g' = -beta_q^T qdot.
double sampled_slack(const Vector4& beta_q, double d, const Vector4& q, const Vector4& qdot, double half_step) noexcept {
  return d - beta_q.dot(q) - half_step * std::abs(beta_q.dot(qdot));
}

constexpr int kTerminalEvery = 50;  // controller samples between checks for an early terminal state

// The level-set margin (without k) about the rest (x_v, xi_w) the model's disturbance estimate
// holds the integrator at: the sets at (x, xi - xi_w), the torque rows about the torque commanded
// there (u_eq(v) - K_i xi_w), torque rows included; and its constraint.
double lyapunov_margin(const PredictionLoop& loop, const Vector8& x, const Vector2& xi, const Vector2& xi_w, const Vector2& v,
                       int& limiting, ConstraintSet::Evaluated& evaluated) noexcept {
  const Vector2 offset = xi - xi_w;
  double lyapunov = loop.constraints.margin(x, offset, v, limiting, evaluated);
  if (loop.tracking != nullptr) {
    const double m = loop.tracking->margin(loop.constraints, static_cast<std::size_t>(loop.pitch_constraint), x, offset, v);
    if (m < lyapunov) {
      lyapunov = m;
      limiting = loop.tracking_index;
    }
  }
  if (!loop.torque.empty()) {
    int row = -1;
    const double torque = loop.torque.margin(loop.controller, x, xi, xi_w, v, loop.constraints.node_of(v), row);
    if (torque < lyapunov) {
      lyapunov = torque;
      limiting = static_cast<int>(loop.constraints.constraints().size() + loop.constraints.polygon_count()) + row;
    }
  }
  return lyapunov;
}

}  // namespace

PredictionScratch::PredictionScratch(const ConstraintSet& constraints) {
  const std::vector<ConstraintSet::AngleRow>& rows = constraints.edge_rows();
  const bool angles_only = std::all_of(rows.begin(), rows.end(), [](const ConstraintSet::AngleRow& r) {
    return r.beta_q(0) == 0.0 && r.beta_q(1) == 0.0;
  });
  if (angles_only) metric = Vector4(0.0, 0.0, 1.0, 1.0);
  for (const ConstraintSet::Polygon& p : constraints.polygons()) {
    double largest = 0.0;
    for (int l = 0; l < p.edge_count; ++l)
      largest = std::max(largest, metric.cwiseProduct(rows[static_cast<std::size_t>(p.first_edge + l)].beta_q).norm());
    lipschitz.push_back(largest);
  }
  slack_at_v.resize(constraints.polygon_count());
  due.resize(constraints.polygon_count());
}

double predictive_margin(const PredictionLoop& loop, const PredictionGrid& grid, PredictionScratch& scratch, const Vector8& x0,
                         const Vector2& xi0, const Vector2& xi_w, const Vector2& v, int& limiting) noexcept {
  const ConstraintSet& constraints = loop.constraints;
  const std::vector<ConstraintSet::HalfPlane>& stand_alone = constraints.constraints();
  const std::vector<ConstraintSet::AngleRow>& edge_rows = constraints.edge_rows();
  const std::vector<ConstraintSet::Polygon>& polygons = constraints.polygons();
  const int n = static_cast<int>(stand_alone.size());
  const int polygon_count = static_cast<int>(polygons.size());
  const int first_torque = n + polygon_count;
  const double half_step = 0.5 * grid.plant_step;
  const Vector8 xv = equilibrium_state(v);
  // A scratch sized for another constraint set would be read out of bounds: no certificate.
  const std::size_t pieces = polygons.size();
  if (scratch.lipschitz.size() != pieces || scratch.slack_at_v.size() != pieces || scratch.due.size() != pieces) {
    limiting = -1;
    return -std::numeric_limits<double>::infinity();
  }

  double best = std::numeric_limits<double>::infinity();
  limiting = -1;
  auto take = [&](double c, int index) {
    if (c < best) {
      best = c;
      limiting = index;
    }
  };
  // Polygon j (the union of its edges' outer half-planes): one term from the polygon's own slack,
  // its largest edge slack, at the sample and at v. The state is outside exactly where that slack
  // is >= 0, and between samples it is no lower than the largest of the edges' slacks less their
  // allowances. Not the largest of the edges' own terms: each of those is capped by its edge's slack
  // at v, so a v just past the end of an edge (0.4 deg from its line, 24 deg from the polygon)
  // capped the polygon at (0.4 deg)^2 with the boom far from it, and v stopped there (yard_behind,
  // docs/erg.md "Predictive margin"). Where the term is >= 0 it is >= every edge's term.
  // A polygon's slack at v, s_v: the largest over its edges (x_v is at rest, so beta^T x_v is
  // the pitch and yaw part's). The same at every sample.
  const Vector4 q_v(0.0, 0.0, v(0), v(1));
  for (int j = 0; j < polygon_count; ++j) {
    const ConstraintSet::Polygon& p = polygons[static_cast<std::size_t>(j)];
    const ConstraintSet::AngleRow* row = edge_rows.data() + p.first_edge;
    double s_v = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < p.edge_count; ++l) s_v = std::max(s_v, row[l].d - row[l].beta_q.dot(q_v));
    scratch.slack_at_v[static_cast<std::size_t>(j)] = s_v;
  }
  // A polygon is evaluated at the first sample and then only once the boom may have come near
  // enough to lower the smallest term so far. The path length S (the sum of |q(t_k+1) - q(t_k)|
  // in the scratch's metric) bounds how far the angles have moved, so at a later sample every
  // edge's slack is at least its slack s where the polygon was last evaluated less
  // B (S_now - S_then + h/2 |qdot_now|), B the polygon's largest |beta_q| (the allowance
  // h/2 |beta_q^T qdot| is at most B h/2 |qdot|). The term rises with the slack, so it stays at
  // or above the smallest so far while that bound is at least the slack `need` at which the term
  // equals it; and the smallest so far only falls, and `need` with it. So the polygon is due again
  // once S_now + h/2 |qdot_now| passes S_then + (s - need) / B, less a guard for rounding.
  const std::vector<double>& lipschitz = scratch.lipschitz;
  PredictionScratch::Due* const due = scratch.due.data();
  auto later = [](const PredictionScratch::Due& a, const PredictionScratch::Due& b) { return a.at > b.at; };
  double path = 0.0;
  Vector4 q_before = x0.head<4>();
  auto evaluate = [&](int j, const Vector4& q, const Vector4& qdot) {
    const ConstraintSet::Polygon& p = polygons[static_cast<std::size_t>(j)];
    const ConstraintSet::AngleRow* row = edge_rows.data() + p.first_edge;
    double s = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < p.edge_count; ++l) s = std::max(s, sampled_slack(row[l].beta_q, row[l].d, q, qdot, half_step));
    const double s_v = scratch.slack_at_v[static_cast<std::size_t>(j)];
    take(term(s, s_v), n + j);
    // The slack at which the term equals best: s_v^ - sqrt(s_v^2 - best), s_v^ = max(s_v, 0),
    // written without the cancellation (best <= the term just taken <= s_v^2).
    const double at_rest = std::max(s_v, 0.0), root = std::sqrt(std::max(at_rest * at_rest - best, 0.0));
    const double need = at_rest + root > 0.0 ? best / (at_rest + root) : 0.0;
    const double room = (s - need) - 1e-12 * (1.0 + std::abs(s));
    const double b = lipschitz[static_cast<std::size_t>(j)];
    return b > 0.0 ? path + room / b : (room >= 0.0 ? std::numeric_limits<double>::infinity() : path);
  };
  auto sample = [&](const Vector8& x) {
    for (int i = 0; i < n; ++i) {
      const ConstraintSet::HalfPlane& h = stand_alone[static_cast<std::size_t>(i)];
      take(term(sampled_slack(h.beta.head<4>(), h.d, x.head<4>(), x.tail<4>(), half_step), h.d - h.beta.dot(xv)), i);
    }
    if (polygon_count == 0) return;
    const Vector4 q = x.head<4>(), qdot = x.tail<4>();
    path += scratch.metric.cwiseProduct(q - q_before).norm();
    q_before = q;
    const double reach = path + half_step * scratch.metric.cwiseProduct(qdot).norm();
    // Every polygon due at this sample leaves the heap, is evaluated, and goes back in.
    int size = polygon_count;
    while (size > 0 && due[0].at < reach) std::pop_heap(due, due + size--, later);
    for (int i = size; i < polygon_count; ++i) due[i].at = evaluate(due[i].polygon, q, qdot);
    while (size < polygon_count) std::push_heap(due, due + ++size, later);
  };
  for (int j = 0; j < polygon_count; ++j) due[j] = {-std::numeric_limits<double>::infinity(), j};

  // The torque rows at the commanded torque, which changes only at the controller's samples (no
  // allowance), normalised by sqrt(b^T P^-1 b), b = -sign K_i, as Gamma_t is.
  const std::vector<TorqueConstraintSet::Row>& rows = loop.torque.rows();
  Vector2 at_rest = Vector2::Zero();
  double normaliser[TorqueConstraintSet::kMaxRows] = {0.0, 0.0, 0.0, 0.0};
  if (!rows.empty()) {
    at_rest = loop.controller.torque(xv, v);  // u_eq(v)
    loop.torque.normalisers(loop.controller, v, loop.constraints.node_of(v), normaliser);
  }
  auto torque_sample = [&](const Vector2& commanded) {
    for (std::size_t t = 0; t < rows.size(); ++t) {
      const TorqueConstraintSet::Row& r = rows[t];
      const double level = normaliser[t];
      const double slack = r.limit - r.sign * commanded(r.input), slack_v = r.limit - r.sign * at_rest(r.input);
      const double c = level > 0.0 ? term(slack / level, slack_v / level)
                                   : (slack >= 0.0 ? std::numeric_limits<double>::infinity() : -1.0);
      take(c, first_torque + static_cast<int>(t));
    }
  };

  // The loop as ExplicitReferenceGovernor::predict runs it: u from xi(k), then xi(k+1) from the
  // same sample; the model gets the disturbance estimate; the actuator saturates.
  Vector8 x = x0;
  Vector2 xi = xi0, u = Vector2::Zero();
  const int steps = std::clamp(grid.steps, 0, kMaxHorizonSteps);
  const int every = std::max(grid.control_every, 1);
  sample(x);
  ConstraintSet::Evaluated evaluated;
  int terminal = -1;
  // How far the boom's pitch lies outside v's side of the gaps (PredictionLoop::side_lo), 0 on it.
  auto outside_v_side = [&](const Vector8& s) { return std::max({loop.side_lo - s(2), s(2) - loop.side_hi, 0.0}); };
  // Leaving v's side once on it, or ending off it: minus the square of how far, the tracking
  // bound's row named (the boom too far from v for the level sets to speak for it).
  auto off_v_side = [&](double outside) {
    limiting = loop.tracking_index;
    return std::min(best, -outside * outside);
  };
  bool on_side = outside_v_side(x) == 0.0;
  // Within 0.5 deg of v, swing under 1 deg, rates under 2 deg/s (the gap's rest, as crossing it).
  auto near_rest = [&](const Vector8& s) {
    return std::abs(s(2) - v(0)) <= 0.5 * kDeg && std::abs(s(3) - v(1)) <= 0.5 * kDeg && s.head<2>().cwiseAbs().maxCoeff() <= 1.0 * kDeg &&
           s.tail<4>().cwiseAbs().maxCoeff() <= 2.0 * kDeg;
  };
  for (int i = 0; i < steps; ++i) {
    // Once the state lies so deep in every level set that its Lyapunov margin is at least the
    // smallest term so far, the rest of the horizon cannot lower the margin (each later term is
    // >= Gamma_i - V_i >= that margin, and so is the terminal state's): the state is the terminal
    // one from here. Checked at every kTerminalEvery-th controller sample.
    // Only from near rest at v, where the loop linearised at x_v is the loop: away from it the
    // nonlinear loop leaves level sets near the 90 deg gap (session 10's red team: a cut 0.14 s
    // before the boom crossed the gap read +0.32).
    if (i % (every * kTerminalEvery) == 0 && i > 0 && on_side && near_rest(x) &&
        lyapunov_margin(loop, x, xi, xi_w, v, terminal, evaluated) >= best)
      break;
    if (i % every == 0) {
      const Vector2 commanded = loop.controller.torque(x, v, xi);
      torque_sample(commanded);
      u = (commanded + loop.disturbance).cwiseMax(-loop.torque_max).cwiseMin(loop.torque_max);
      xi = loop.controller.integrate(xi, x, v);
    }
    if (!rk4_step(loop.model, x, u, grid.plant_step)) return -std::numeric_limits<double>::infinity();
    sample(x);
    const double outside = outside_v_side(x);
    if (outside > 0.0 && on_side) return off_v_side(outside);
    on_side = on_side || outside == 0.0;
  }
  double margin = best;
  // A boom still across a gap from v at the horizon's end: no certificate beyond it.
  if (!on_side) return off_v_side(outside_v_side(x));
  // The terminal state's Lyapunov margin (eqs 22-24, I6-I7, torque rows): inside every level set
  // the loop with v held stays for all later time, so the constraints hold beyond the horizon.
  const double lyapunov = lyapunov_margin(loop, x, xi, xi_w, v, terminal, evaluated);
  if (lyapunov < margin) {
    margin = lyapunov;
    limiting = terminal;
  }
  return margin;
}

}  // namespace boomgov
