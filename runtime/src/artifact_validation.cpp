#include "artifact_validation.hpp"

#include "artifact_pitch_table.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <set>
#include <vector>

#include "boomgov/runtime/closed_loop.hpp"
#include "boomgov/runtime/parameter_ranges.hpp"
#include "boomgov/runtime/predictive_margin.hpp"
#include "boomgov/runtime/torque_constraints.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

using namespace artifact_fields;


// Equal up to rounding: what the compiler computed and what is recomputed here from the same
// inputs agree to far better than this.
bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(a) + std::abs(b)); }

void check_crane(const CraneParameters& c) {
  positive(c.boom_mass, "crane.boom_mass");
  positive(c.payload_mass, "crane.payload_mass");
  nonnegative(c.ballast_mass, "crane.ballast_mass");
  positive(c.boom_length, "crane.boom_length");
  positive(c.rope_length, "crane.rope_length");
  nonnegative(c.ballast_length, "crane.ballast_length");
  positive(c.gravity, "crane.gravity");
  nonnegative(c.inertia_x, "crane.inertia_x");
  positive(c.inertia_y, "crane.inertia_y");
  nonnegative(c.inertia_z, "crane.inertia_z");
  nonnegative(c.ballast_inertia, "crane.ballast_inertia");
}

void check_limits(const SafetyLimits& l) {
  if (!(l.theta3_min > ranges::kPitchMin) || !(l.theta3_max < ranges::kPitchMax) || !(l.theta3_min < l.theta3_max))
    refuse("limits.theta3_min", "the pitch range [" + number_text(l.theta3_min) + ", " + number_text(l.theta3_max) +
                                    "] rad must be increasing and inside (0, pi)");
  if (!(l.swing_limit > 0.0) || !(l.swing_limit < ranges::kSwingMax))
    refuse("limits.swing", "must lie in (0, " + number_text(ranges::kSwingMax) + ") rad, got " + number_text(l.swing_limit));
  nonnegative(l.load_radius, "limits.load_radius");
  for (int i = 0; i < 2; ++i)
    if (l.torque_max(i) != std::numeric_limits<double>::infinity()) positive(l.torque_max(i), i == 0 ? "limits.torque.u3" : "limits.torque.u4");
  std::set<std::string> names;
  for (std::size_t i = 0; i < l.boxes.size(); ++i) {
    const Box& b = l.boxes[i];
    const std::string field = indexed("limits.boxes", i);
    if (b.name.empty() || !names.insert(b.name).second) refuse(field + ".name", "must be a non-empty, unique name");
    for (int k = 0; k < 3; ++k)
      if (!(b.max(k) > b.min(k))) refuse(field + ".max", std::string("must exceed min in ") + "xyz"[k]);
  }
}

// The declared uncertainty and the tightening are non-negative, and the tightened limits are
// still limits (the compiler refuses a site whose margin leaves no range).
void check_uncertainty(const Artifact& a) {
  const DeclaredUncertainty& u = a.uncertainty;
  nonnegative(u.wind_mean, "uncertainty.wind_mean");
  nonnegative(u.wind_gust, "uncertainty.wind_gust");
  nonnegative(u.noise_angle, "uncertainty.noise_angle");
  nonnegative(u.noise_rate, "uncertainty.noise_rate");
  nonnegative(u.rope_tolerance, "uncertainty.rope_tolerance");
  const ConstraintTightening& t = a.tightening;
  nonnegative(t.swing, "tightening.swing");
  nonnegative(t.pitch, "tightening.pitch");
  nonnegative(t.yaw, "tightening.yaw");
  nonnegative(t.load_radius, "tightening.load_radius");
  nonnegative(t.stability_margin, "tightening.stability_margin");
  nonnegative(t.body_clearance, "tightening.body_clearance");
  nonnegative(t.torque_u3, "tightening.torque_u3");
  nonnegative(t.torque_u4, "tightening.torque_u4");
  for (int i = 0; i < 2; ++i)
    if (std::isinf(a.limits.torque_max(i)) && (i == 0 ? t.torque_u3 : t.torque_u4) > 0.0)
      refuse(i == 0 ? "tightening.torque_u3" : "tightening.torque_u4", "must be zero without that torque limit");
  if (t.stability_margin > a.stability_margin)
    refuse("tightening.stability_margin", "exceeds controller.stability_margin, which it raises");
  // The payload's measurement error is declared uncertainty too (payload_accuracy).
  if (!u.declared() && a.payload_accuracy == 0.0 &&
      (t.swing > 0.0 || t.pitch > 0.0 || t.yaw > 0.0 || t.load_radius > 0.0 || t.body_clearance > 0.0 || t.stability_margin > 0.0 || t.torque_u3 > 0.0 || t.torque_u4 > 0.0))
    refuse("tightening", "must be zero where no uncertainty is declared");
  const SafetyLimits l = a.constrained_limits();
  if (!(l.swing_limit > 0.0)) refuse("tightening.swing", "leaves no swing range (limits.swing " + number_text(a.limits.swing_limit) + " rad)");
  if (!(l.theta3_min < l.theta3_max)) refuse("tightening.pitch", "leaves no pitch range");
  for (int i = 0; i < 2; ++i)
    if (!(l.torque_max(i) > 0.0)) refuse(i == 0 ? "tightening.torque_u3" : "tightening.torque_u4", "leaves no torque range");
}

void check_timing(const ErgParameters& e, const LoopTiming& s, double governor_period) {
  positive(e.k, "erg.k");
  if (!(e.k <= ranges::kErgGainMax)) refuse("erg.k", "must be at most " + number_text(ranges::kErgGainMax) + ", got " + number_text(e.k));
  positive(e.eta, "erg.eta");
  positive(e.delta, "erg.delta");
  if (!(e.zeta > e.delta)) refuse("erg.zeta", "must exceed erg.delta (" + number_text(e.delta) + "), got " + number_text(e.zeta));
  positive(governor_period, "erg.governor_period");
  positive(e.stall_time, "erg.stall_time");
  positive(e.stall_tolerance, "erg.stall_tolerance");
  if (e.margin == SafetyMarginKind::predictive) {
    positive(e.horizon, "erg.horizon");
    if (!(e.horizon / s.plant_step >= 1.0 && e.horizon / s.plant_step <= kMaxHorizonSteps))  // as the site loader
      refuse("erg.horizon", "must span 1 to " + number_text(kMaxHorizonSteps) + " plant steps, got " + number_text(e.horizon) + " s");
  }
  if (!(s.plant_step >= ranges::kPlantStepMin && s.plant_step <= ranges::kPlantStepMax))
    refuse("simulation.plant_step", "must lie in [" + number_text(ranges::kPlantStepMin) + ", " + number_text(ranges::kPlantStepMax) +
                                        "] s, got " + number_text(s.plant_step));
  const std::initializer_list<std::pair<int, const char*>> periods{
      {s.control_every, "control_every"}, {s.governor_every, "governor_every"}};
  for (const auto& [every, name] : periods)
    if (every < 1 || every > ranges::kMaxStepsPerPeriod)
      refuse(std::string("simulation.") + name, "must be between 1 and " + number_text(ranges::kMaxStepsPerPeriod) + " plant steps");
  if (s.governor_every % s.control_every != 0) refuse("simulation.governor_every", "must be a whole multiple of control_every");
  if (!same(governor_period, s.governor_period()))
    refuse("erg.governor_period", "must equal simulation.governor_every x plant_step (" + number_text(s.governor_period()) + " s)");
}

void check_controller(const Artifact& a) {
  const SafetyLimits l = a.constrained_limits();
  if (!within(a.design_pitch, l.theta3_min, l.theta3_max)) refuse("controller.design_pitch", "must lie inside the pitch limits");
  // The payload's load cases: increasing cells that adjoin, the nominal payload among them.
  if (!(a.payload_accuracy >= 0.0 && a.payload_accuracy < 1.0)) refuse("controller.payload_accuracy", "must lie in [0, 1)");
  if (a.load_cases.empty()) refuse("controller.load_cases", "must list at least one load case");
  for (std::size_t k = 0; k < a.load_cases.size(); ++k) {
    const LoadCase& lc = a.load_cases[k];
    const std::string cp = indexed("controller.load_cases", k);
    if (!(lc.payload[0] > 0.0 && lc.payload[0] <= lc.payload[1]) || (k > 0 && lc.payload[0] != a.load_cases[k - 1].payload[1]))
      refuse(cp + ".payload", "must be increasing, positive cells [lo, hi] [kg], each starting where the previous one ends");
  }
  if (a.check_payload(a.crane.payload_mass, 0.0) != PayloadStatus::ok)
    refuse("crane.payload_mass", "must lie inside the load cases' payload range");
  nonnegative(a.stability_margin, "controller.stability_margin");
  if (a.integral.enabled) positive(a.integral.limit, "controller.integral.limit");
  for (std::size_t k = 0; k < a.load_cases.size(); ++k) {
    const LoadCase& lc = a.load_cases[k];
    const std::string cp = indexed("controller.load_cases", k);
    if (lc.gain_schedule.theta3.size() != lc.gain_schedule.gains.size()) refuse(cp + ".gain_schedule", "one gain per theta3");
    if (a.integral.enabled && lc.gain_schedule.integral_gains.size() != lc.gain_schedule.theta3.size())
      refuse(cp + ".gain_schedule", "one K_i per theta3 with controller.integral");
    for (std::size_t i = 0; i < lc.gain_schedule.theta3.size(); ++i)
      if (!within(lc.gain_schedule.theta3[i], l.theta3_min, l.theta3_max))
        refuse(indexed(cp + ".gain_schedule", i) + ".theta3", "must lie inside the pitch limits");
    // The certified pitch range (docs/erg.md): increasing, disjoint intervals inside the limits,
    // over which the case's own gain does stabilise the linearised loop at its mid payload.
    // Checked on a grid of each interval: a gain edited into a destabilising one (K negated,
    // scaled down) is refused.
    double previous = -std::numeric_limits<double>::infinity();
    const Controller controller = a.controller(0.5 * (lc.payload[0] + lc.payload[1]));
    for (std::size_t i = 0; i < lc.certified_pitch.size(); ++i) {
      const auto [lo, hi] = lc.certified_pitch[i];
      const std::string field = indexed(cp + ".certified_pitch", i);
      if (!(lo <= hi) || !(lo > previous) || !within(lo, l.theta3_min, l.theta3_max) || !within(hi, l.theta3_min, l.theta3_max))
        refuse(field, "must be increasing, disjoint intervals inside the pitch limits");
      previous = hi;
      constexpr int kPoints = 16;
      for (int p = 0; p <= kPoints; ++p) {
        const double pitch = lo + (hi - lo) * p / kPoints;
        // With integral action the augmented loop (x - x_v, xi).
        const double rate = a.integral.enabled ? largest_real_part(augmented_closed_loop(controller, pitch))
                                               : largest_real_part(closed_loop(controller, pitch));
        if (!(rate < 0.0))
          refuse(field, "the gain does not stabilise the loop at pitch " + number_text(pitch) + " rad (largest real part of an eigenvalue " +
                            number_text(rate) + " 1/s)");
      }
    }
  }
  positive(a.decay_rate, "lyapunov.decay_rate");
  positive(a.q_max, "lyapunov.q_max");
  positive(a.swing_margin_horizontal, "swing_margin.horizontal");
  nonnegative(a.swing_margin_vertical, "swing_margin.vertical");
}

// A P (symmetric, checked while reading) positive definite, normalised to beta^T P^-1 beta = 1
// for its unit direction beta, certified over a pitch range inside the limits.
template <int N>
void check_lyapunov_matrix(const Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, N, 1>& beta,
                           const std::array<double, 2>& certified_pitch, const SafetyLimits& l, const std::string& field) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> cholesky(P);
  if (cholesky.info() != Eigen::Success) refuse(field + ".P", "must be positive definite (its Cholesky factorisation fails)");
  const double level = beta.dot(cholesky.solve(beta));
  if (!(std::abs(level - 1.0) <= 1e-6)) refuse(field + ".P", "must be normalised, beta^T P^-1 beta = 1 (got " + number_text(level) + ")");
  if (!(certified_pitch[0] <= certified_pitch[1]) || !within(certified_pitch[0], l.theta3_min, l.theta3_max) ||
      !within(certified_pitch[1], l.theta3_min, l.theta3_max))
    refuse(field + ".certified_pitch", "must be an increasing range inside the pitch limits");
}

// Every constraint's P, as above; with integral action the augmented one, normalised on [beta; 0].
void check_lyapunov(const LinearConstraint& c, const SafetyLimits& l, const std::string& field, bool integral) {
  if (integral) {
    Vector10 beta = Vector10::Zero();
    beta.head<8>() = c.beta;
    check_lyapunov_matrix<10>(c.P_augmented, beta, c.certified_pitch, l, field);
  } else {
    check_lyapunov_matrix<8>(c.P, c.beta, c.certified_pitch, l, field);
  }
}

Vector8 unit(int index, double sign) {
  Vector8 v = Vector8::Zero();
  v(index) = sign;
  return v;
}

// The stand-alone constraints are those compile_site writes from `limits` (paper eqs 8-13):
// each of pitch_min, pitch_max, yaw_min, yaw_max once, the four swing bounds, and the ground
// exactly where the limits make one.
// The lowest and highest pitch any load case certifies (the load cases are checked before).
std::array<double, 2> certified_span(const Artifact& a) {
  std::array<double, 2> span{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const LoadCase& c : a.load_cases)
    if (!c.certified_pitch.empty()) {
      span[0] = std::min(span[0], c.certified_pitch.front()[0]);
      span[1] = std::max(span[1], c.certified_pitch.back()[1]);
    }
  return span;
}
// Written only where needed: the certified ends inside the limits, the ballast arm's ground.
bool optional_kind(ConstraintKind kind) {
  return kind == ConstraintKind::stability_min || kind == ConstraintKind::stability_max || kind == ConstraintKind::ballast_ground;
}

void check_standard_constraints(const Artifact& a) {
  const SafetyLimits l = a.constrained_limits();
  const CraneParameters& crane = a.crane;
  const double ground_c = (l.ground_z + crane.rope_length + l.load_radius) / crane.boom_length;
  if (ground_c >= std::cos(l.theta3_min)) refuse("limits.ground_z", "the load would hit the ground at every pitch inside the limits");
  const bool ground_needed = ground_c > -1.0 && std::acos(ground_c) < l.theta3_max;
  struct Expected {
    ConstraintKind kind;
    Vector8 beta;
    double d;  // NaN: not fixed by the limits (the yaw range)
    int count = 0;
  };
  const double free = std::numeric_limits<double>::quiet_NaN();
  const std::array<double, 2> certified = certified_span(a);
  Expected expected[] = {{ConstraintKind::pitch_min, unit(2, -1.0), -l.theta3_min},
                         {ConstraintKind::pitch_max, unit(2, 1.0), l.theta3_max},
                         {ConstraintKind::ground, unit(2, 1.0), ground_needed ? std::acos(ground_c) : free},
                         {ConstraintKind::yaw_min, unit(3, -1.0), free},
                         {ConstraintKind::yaw_max, unit(3, 1.0), free},
                         {ConstraintKind::swing, unit(0, 1.0), l.swing_limit},
                         {ConstraintKind::swing, unit(0, -1.0), l.swing_limit},
                         {ConstraintKind::swing, unit(1, 1.0), l.swing_limit},
                         {ConstraintKind::swing, unit(1, -1.0), l.swing_limit},
                         // Where the load cases leave the ends of the pitch range uncertified, v
                         // is held inside what they certify (compile_site; red team, session 6:
                         // these were refused, so such an artifact did not load).
                         {ConstraintKind::stability_min, unit(2, -1.0), -certified[0]},
                         {ConstraintKind::stability_max, unit(2, 1.0), certified[1]},
                         {ConstraintKind::ballast_ground, unit(2, -1.0), free}};
  double yaw_min = free, yaw_max = free;
  for (std::size_t i = 0; i < a.constraints.size(); ++i) {
    const LinearConstraint& c = a.constraints[i];
    const std::string field = indexed("constraints", i);
    Expected* match = nullptr;
    for (Expected& e : expected)
      if (c.kind == e.kind && c.beta == e.beta) match = &e;
    if (match == nullptr) refuse(field, std::string("kind '") + to_string(c.kind) + "' with this beta is not a constraint the compiler writes");
    if (c.kind == ConstraintKind::ground && !ground_needed) refuse(field, "a ground constraint where limits.ground_z makes none");
    if (!std::isnan(match->d) && !same(c.d, match->d))
      refuse(field + ".d", "must be " + number_text(match->d) + " (from limits), got " + number_text(c.d));
    if (++match->count > 1) refuse(field, std::string("a second '") + to_string(c.kind) + "' constraint with the same beta");
    if (c.kind == ConstraintKind::yaw_min) yaw_min = -c.d;
    if (c.kind == ConstraintKind::yaw_max) yaw_max = c.d;
    check_lyapunov(c, l, field, a.integral.enabled);
  }
  for (const Expected& e : expected)
    if (e.count == 0 && !optional_kind(e.kind) && (e.kind != ConstraintKind::ground || ground_needed))
      refuse("constraints", std::string("the '") + to_string(e.kind) + "' constraint is missing");
  if (!(yaw_min < yaw_max)) refuse("constraints", "yaw_min must lie below yaw_max");
}

// Polygons (tangent embedding, docs/compiler.md): counter-clockwise and convex, n vertices and n
// edges, edge i the half-plane of v_i -> v_i+1 exactly as compile_site's add_polygon writes it;
// every edge belongs to exactly one polygon.
void check_polygons(const Artifact& a, const std::set<std::string>& kept_obstacles) {
  std::vector<int> owner(a.edges.size(), -1);
  std::set<std::string> covered;
  for (std::size_t p = 0; p < a.polygons.size(); ++p) {
    const PolygonConstraint& poly = a.polygons[p];
    const std::string field = indexed("polygons", p);
    const std::size_t n = poly.vertices.size();
    if (n < 3 || poly.edges.size() != n) refuse(field + ".vertices", "a polygon needs n >= 3 vertices and as many edges");
    if (poly.obstacles.empty()) refuse(field + ".obstacles", "must name the obstacles it embeds");
    for (const std::string& name : poly.obstacles) {
      // A body's polygon may embed an obstacle out of the load's reach (dropped for the load only).
      const bool known = poly.family == ImageFamily::load ? kept_obstacles.count(name) > 0
                                               : std::any_of(a.limits.boxes.begin(), a.limits.boxes.end(),
                                                             [&](const Box& b) { return b.name == name; });
      if (!known) refuse(field + ".obstacles", "'" + name + "' is not an obstacle of this artifact within reach");
      if (poly.family == ImageFamily::load) covered.insert(name);
    }
    double turning = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2 t = poly.vertices[(i + 1) % n] - poly.vertices[i];
      const Vector2 next = poly.vertices[(i + 2) % n] - poly.vertices[(i + 1) % n];
      if (t.norm() == 0.0) refuse(field + ".vertices", "two consecutive vertices coincide");
      const double cross = t(0) * next(1) - t(1) * next(0);
      if (cross < -1e-12 * t.norm() * next.norm()) refuse(field + ".vertices", "not convex and counter-clockwise (turns right at vertex " + std::to_string((i + 1) % n) + ")");
      turning += std::atan2(cross, t.dot(next));
      const int e = poly.edges[i];
      if (owner[static_cast<std::size_t>(e)] >= 0) refuse(field + ".edges", "edge " + std::to_string(e) + " belongs to another polygon too");
      owner[static_cast<std::size_t>(e)] = static_cast<int>(p);
      const LinearConstraint& c = a.edges[static_cast<std::size_t>(e)];
      const Vector2 outward(t(1), -t(0));
      const Vector2 beta_v = -outward / outward.norm();
      const std::string edge_field = indexed("edges", static_cast<std::size_t>(e));
      if (c.kind != ConstraintKind::edge) refuse(edge_field + ".kind", "must be 'edge'");
      const bool only_v = c.beta(0) == 0 && c.beta(1) == 0 && c.beta.tail<4>().isZero(0.0);
      if (!only_v || !same(c.beta(2), beta_v(0)) || !same(c.beta(3), beta_v(1)) || !same(c.d, beta_v.dot(poly.vertices[i])))
        refuse(edge_field, "is not the half-plane of " + field + "'s edge " + std::to_string(i));
    }
    // Left turns only that add up to one turn: a convex, simple polygon (not a star winding twice).
    if (std::abs(turning - 2.0 * std::numbers::pi) > 1e-6) refuse(field + ".vertices", "does not wind once counter-clockwise");
  }
  for (std::size_t e = 0; e < owner.size(); ++e)
    if (owner[e] < 0) refuse(indexed("edges", e), "belongs to no polygon");
  for (const std::string& name : kept_obstacles)
    if (covered.count(name) == 0) refuse("polygons", "obstacle '" + name + "' is within reach but no polygon embeds it");
}

// The torque constraints are those compile_site writes from limits.torque: both signs of each
// limit, once each, the limit copied; P positive definite and normalised for the unit direction
// of its normal -sign (K_i [, K_i,xi]) at the design pitch (docs/erg.md, "Torque limits").
void check_torque_constraints(const Artifact& a) {
  int count[2][2] = {{0, 0}, {0, 0}};
  for (std::size_t i = 0; i < a.torque_constraints.size(); ++i) {
    const TorqueConstraint& t = a.torque_constraints[i];
    const std::string field = indexed("torque_constraints", i);
    if (t.sign != 1.0 && t.sign != -1.0) refuse(field + ".sign", "must be 1 or -1");
    if (std::isinf(a.limits.torque_max(t.input))) refuse(field + ".input", "has no limit in limits.torque");
    const double limit = a.constrained_limits().torque_max(t.input);  // less the tightening
    if (!same(t.limit, limit)) refuse(field + ".limit", "must be limits.torque's less tightening's (" + number_text(limit) + ")");
    if (++count[t.input][t.sign > 0.0] > 1) refuse(field, "a second constraint with the same input and sign");
    const Eigen::VectorXd b = design_torque_normal(a, t.input, t.sign);
    if (!(b.norm() > 0.0)) refuse(field, "the gain at design_pitch does not act on this input");
    if (a.integral.enabled) check_lyapunov_matrix<10>(t.P_augmented, b / b.norm(), t.certified_pitch, a.limits, field);
    else check_lyapunov_matrix<8>(t.P, b / b.norm(), t.certified_pitch, a.limits, field);
  }
  for (int i = 0; i < 2; ++i)
    if (!std::isinf(a.limits.torque_max(i)) && (count[i][0] != 1 || count[i][1] != 1))
      refuse("torque_constraints", std::string("must hold both signs of the ") + (i == 0 ? "u3" : "u4") + " limit");
}

// One record per box of `limits`, in order; inflated by the swing margin and the load radius.
std::set<std::string> check_obstacles(const Artifact& a) {
  if (a.obstacles.size() != a.limits.boxes.size())
    refuse("obstacles", "must hold one record per box of limits.boxes (" + std::to_string(a.limits.boxes.size()) + "), has " +
                            std::to_string(a.obstacles.size()));
  const double load_radius = a.constrained_limits().load_radius;
  const double horizontal = a.swing_margin_horizontal + load_radius, vertical = load_radius;
  std::set<std::string> kept;
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const ObstacleRecord& o = a.obstacles[i];
    const Box& b = a.limits.boxes[i];
    const std::string field = indexed("obstacles", i);
    if (o.box.name != b.name || o.box.min != b.min || o.box.max != b.max || o.box.yaw != b.yaw)
      refuse(field + ".box", "must be limits.boxes[" + std::to_string(i) + "] ('" + b.name + "')");
    const Vector3 by(horizontal, horizontal, vertical);
    for (int k = 0; k < 3; ++k)
      if (!same(o.inflated.min(k), b.min(k) - by(k)) || !same(o.inflated.max(k), b.max(k) + by(k)))
        refuse(field + ".inflated", "must be the box grown by the swing margin and the load radius");
    if (!o.dropped) kept.insert(o.box.name);
  }
  return kept;
}


}  // namespace

std::optional<FieldError> validate_artifact(const Artifact& a, double governor_period) {
  try {
    check_crane(a.crane);
    check_limits(a.limits);
    check_uncertainty(a);
    check_timing(a.erg, a.timing, governor_period);
    // The predictive margin's cap (the terminal state inside the level sets) certifies the time
    // after the horizon only where P certifies the loop at v: at every applied pitch, the pitch
    // table (session 10's red team broke the swing limit with the design pitch's P).
    // At least one swing period, as the site loader: a shorter prediction ends before the swing's
    // first rebound and hands it to the terminal level sets (red team: 0.5 and 1 s broke the limit).
    const double swing_period = 2.0 * std::numbers::pi * std::sqrt(a.crane.rope_length / a.crane.gravity);
    if (a.erg.margin == SafetyMarginKind::predictive && a.erg.horizon < swing_period * (1.0 - 1e-12))
      refuse("erg.horizon", "must be at least one swing period of the rope (" + number_text(swing_period) + " s) with erg.margin predictive, got " +
                                number_text(a.erg.horizon) + " s");
    if (a.erg.margin == SafetyMarginKind::predictive && a.lyapunov_scheme != LyapunovScheme::pitch_table)
      refuse("erg.margin", "predictive needs lyapunov.scheme pitch_table (the Lyapunov sets certified at every applied pitch), got " +
                               std::string(to_string(a.lyapunov_scheme)));
    check_controller(a);
    check_standard_constraints(a);
    const std::set<std::string> kept = check_obstacles(a);
    check_polygons(a, kept);  // the shape first: an edge's P is normalised to its (checked) beta
    const SafetyLimits constrained = a.constrained_limits();
    for (std::size_t i = 0; i < a.edges.size(); ++i) check_lyapunov(a.edges[i], constrained, indexed("edges", i), a.integral.enabled);
    check_torque_constraints(a);
    check_lyapunov_tables(a);
  } catch (const FieldError& problem) {
    return problem;
  }
  return std::nullopt;
}

}  // namespace boomgov
