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

double predictive_margin(const PredictionLoop& loop, const PredictionGrid& grid, const Vector8& x0, const Vector2& xi0,
                         const Vector2& xi_w, const Vector2& v, int& limiting) noexcept {
  const ConstraintSet& constraints = loop.constraints;
  const std::vector<ConstraintSet::HalfPlane>& stand_alone = constraints.constraints();
  const std::vector<ConstraintSet::AngleRow>& edge_rows = constraints.edge_rows();
  const std::vector<ConstraintSet::Polygon>& polygons = constraints.polygons();
  const int n = static_cast<int>(stand_alone.size());
  const int first_torque = n + static_cast<int>(polygons.size());
  const double half_step = 0.5 * grid.plant_step;
  const Vector8 xv = equilibrium_state(v);
  const double near = constraints.near_distance();
  const ConstraintSet::Evaluated near_v = constraints.near(v);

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
  struct Piece {
    double s_v;
    int first;  // the edge to start at: the one that set the slack, or stopped the loop, last time
  };
  auto piece = [&](int j) {
    const ConstraintSet::Polygon& p = polygons[static_cast<std::size_t>(j)];
    const ConstraintSet::AngleRow* row = edge_rows.data() + p.first_edge;
    Piece out{-std::numeric_limits<double>::infinity(), 0};
    for (int l = 0; l < p.edge_count; ++l) out.s_v = std::max(out.s_v, row[l].d - row[l].beta_q.dot(q_v));
    return out;
  };
  // The slack at the sample, edge by edge, stopping once the term reaches the smallest so far:
  // the term is non-decreasing in s, so the polygon's cannot lower it. The edge that stopped it
  // (or set the slack) is tried first at the next sample, which the boom reaches 1 ms later: most
  // pieces near v then stop at their first edge.
  auto polygon = [&](int j, Piece& k, const Vector4& q, const Vector4& qdot) {
    const ConstraintSet::Polygon& p = polygons[static_cast<std::size_t>(j)];
    const ConstraintSet::AngleRow* row = edge_rows.data() + p.first_edge;
    double s = -std::numeric_limits<double>::infinity();
    int largest = k.first;
    for (int c = 0, l = k.first; c < p.edge_count; ++c, l = l + 1 == p.edge_count ? 0 : l + 1) {
      const double slack = sampled_slack(row[l].beta_q, row[l].d, q, qdot, half_step);
      if (slack > s) s = slack, largest = l;
      if (term(s, k.s_v) >= best) {
        k.first = largest;
        return;
      }
    }
    k.first = largest;
    take(term(s, k.s_v), n + j);
  };
  // v's list, which the samples near v visit, keeps its pieces' s_v and first edges (the first
  // kKept of them; the others, and the other lists, start afresh).
  constexpr int kKept = 256;
  Piece kept[kKept];
  const int near_count = static_cast<int>(near_v.end - near_v.begin);
  for (int k = 0; k < std::min(near_count, kKept); ++k) kept[k] = piece(near_v.begin[k]);
  auto visit = [&](const ConstraintSet::Evaluated& list, const Vector8& x) {
    const Vector4 q = x.head<4>(), qdot = x.tail<4>();
    auto fresh = [&](int j) {
      Piece k = piece(j);
      polygon(j, k, q, qdot);
    };
    if (list.all && list.begin == nullptr) {
      for (int j = 0; j < static_cast<int>(polygons.size()); ++j) fresh(j);
    } else if (list.begin == near_v.begin && list.end == near_v.end) {
      for (int k = 0; k < near_count; ++k)
        if (k < kKept) polygon(list.begin[k], kept[k], q, qdot);
        else fresh(list.begin[k]);
    } else {
      for (const int* j = list.begin; j != list.end; ++j) fresh(*j);
    }
  };
  auto sample = [&](const Vector8& x) {
    for (int i = 0; i < n; ++i) {
      const ConstraintSet::HalfPlane& h = stand_alone[static_cast<std::size_t>(i)];
      take(term(sampled_slack(h.beta.head<4>(), h.d, x.head<4>(), x.tail<4>(), half_step), h.d - h.beta.dot(xv)), i);
    }
    if (polygons.empty()) return;
    // Which polygons to evaluate (the grid's lists, ConstraintSet): with a the distance of the
    // state's (theta3, theta4) from v, grown by the allowance, a polygon that v's cell does not
    // list has an edge with s_v >= near, so its term is >= near^2 - a^2; one that the state's
    // cell does not list has an edge with s >= near there, so its term is >= (near - a)^2. A
    // bound >= the smallest term so far cannot set the margin: those polygons are skipped.
    const double a = Vector2(x(2) - v(0), x(3) - v(1)).norm() + half_step * Vector2(x(6), x(7)).norm();
    if (near * near - a * a >= best) return visit(near_v, x);
    if (a < near && (near - a) * (near - a) >= best) return visit(constraints.near(Vector2(x(2), x(3))), x);
    visit({nullptr, nullptr, true}, x);
  };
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
