#include "boomgov/compiler/compile_site.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <array>
#include <limits>
#include <map>
#include <numbers>

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/lyapunov_design.hpp"
#include "boomgov/compiler/obstacle_image.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/compiler/tangent_embedding.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"

namespace boomgov {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kDeg = std::numbers::pi / 180.0;

LinearConstraint state_constraint(std::string kind, std::string name, int index, double sign, double d) {
  LinearConstraint c;
  c.kind = std::move(kind);
  c.name = std::move(name);
  c.beta(index) = sign;
  c.d = d;
  return c;
}

// The stand-alone linear constraints beta^T x <= d: pitch (eqs 8-9), ground, yaw, swing (10-13).
std::vector<LinearConstraint> linear_constraints(const Site& site) {
  std::vector<LinearConstraint> out;
  const SiteLimits& l = site.limits;
  out.push_back(state_constraint("pitch_min", "theta3 >= pitch_min", 2, -1.0, -l.pitch_min));
  out.push_back(state_constraint("pitch_max", "theta3 <= pitch_max", 2, 1.0, l.pitch_max));
  if (site.ground_z) {
    // The load is lowest at rest (a swing only lifts it): L cos theta3 - l - r >= ground_z.
    const double c = (*site.ground_z + site.crane.rope_length + site.load_radius) / site.crane.boom_length;
    if (c >= std::cos(l.pitch_min))
      throw InputError(site.path + ": ground_z: the load hits the ground at every pitch inside the limits");
    if (c > -1.0 && std::acos(c) < l.pitch_max) out.push_back(state_constraint("ground", "load above ground_z", 2, 1.0, std::acos(c)));
  }
  // The obstacles are embedded over the yaw span only, so v must stay inside it: the site's yaw
  // limits where it has them, the span otherwise.
  out.push_back(state_constraint("yaw_min", l.yaw_min ? "theta4 >= yaw_min" : "theta4 >= yaw span", 3, -1.0,
                                 -l.yaw_min.value_or(site.compiler.yaw_span_min)));
  out.push_back(state_constraint("yaw_max", l.yaw_max ? "theta4 <= yaw_max" : "theta4 <= yaw span", 3, 1.0,
                                 l.yaw_max.value_or(site.compiler.yaw_span_max)));
  out.push_back(state_constraint("swing", "theta1 <= swing", 0, 1.0, l.swing));
  out.push_back(state_constraint("swing", "-theta1 <= swing", 0, -1.0, l.swing));
  out.push_back(state_constraint("swing", "theta2 <= swing", 1, 1.0, l.swing));
  out.push_back(state_constraint("swing", "-theta2 <= swing", 1, -1.0, l.swing));
  return out;
}

// Half-planes of a counter-clockwise convex polygon in (theta3, theta4): edge p_i -> p_i+1 has the
// outward normal n = (t_y, -t_x); outside the polygon across it means -n^T v <= -n^T p_i.
void add_polygon(const ConvexPiece& piece, std::size_t piece_index, Artifact& a) {
  PolygonConstraint polygon;
  polygon.obstacles = piece.obstacles;
  polygon.yaw_copy = piece.yaw_copy;
  polygon.vertices = piece.vertices;
  const std::size_t n = piece.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2& p = piece.vertices[i];
    const Vector2 t = piece.vertices[(i + 1) % n] - p;
    const Vector2 outward(t(1), -t(0));
    const Vector2 beta_v = -outward / outward.norm();
    LinearConstraint c;
    c.kind = "edge";
    c.name = "polygon " + std::to_string(piece_index) + " edge " + std::to_string(i);
    c.beta(2) = beta_v(0);
    c.beta(3) = beta_v(1);
    c.d = beta_v.dot(p);
    polygon.edges.push_back(static_cast<int>(a.edges.size()));
    a.edges.push_back(c);
  }
  a.polygons.push_back(std::move(polygon));
}

Matrix8 closed_loop_at(const Controller& controller, double theta3) {
  const Linearization lin = linearize_at_equilibrium(controller.model, Vector2(theta3, 0.0));
  return lin.A - lin.B * controller.gain_at(theta3);
}

std::string number_text(double v, const char* format = "%.2f") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

// The certified pitch range of the inner loop (docs/erg.md, "Certified pitch range"): the
// sampled loop must hold wherever the continuous one does, the range becomes the artifact's
// certified_pitch, its ends below the site's limits become constraints on theta3, and every
// scenario point must lie inside it.
void certify_inner_loop(const Site& site, const Controller& controller, Artifact& a) {
  const double period = control_period(site), margin = site.compiler.stability_margin;
  const LoopCertificate loop = certify_loop(controller, site.limits.pitch_min, pitch_ceiling(site), period, margin);
  const std::string gain = controller.schedule.empty() ? "fixed K" : "scheduled K";
  if (loop.sampling_fails)
    throw InputError(site.path + ": simulation.control_period: " + number_text(period, "%g") + " s is too long: the " +
                     gain + " sampled at it decays at " + number_text(loop.sampling_worst_rate, "%.3g") +
                     " 1/s at pitch " + number_text(loop.sampling_worst_theta3v / kDeg) +
                     " deg, below compiler.stability_margin " + number_text(margin, "%g") + " 1/s");
  if (loop.certified.empty())
    throw InputError(site.path + ": controller: the inner loop (" + gain + ") decays at compiler.stability_margin " +
                     number_text(margin, "%g") + " 1/s at no pitch inside limits.pitch");
  std::string range;
  for (const PitchInterval& i : loop.certified) {
    a.certified_pitch.push_back({i.lo, i.hi});
    range += (range.empty() ? "" : ", ") + number_text(i.lo / kDeg) + " .. " + number_text(i.hi / kDeg) + " deg";
  }
  a.stability_margin = margin;
  if (loop.certified.front().lo > site.limits.pitch_min)
    a.constraints.push_back(state_constraint("stability_min", "theta3 >= certified pitch", 2, -1.0, -loop.certified.front().lo));
  if (loop.certified.back().hi < site.limits.pitch_max && loop.certified.back().hi < pitch_ceiling(site))
    a.constraints.push_back(state_constraint("stability_max", "theta3 <= certified pitch", 2, 1.0, loop.certified.back().hi));
  const std::string remedy = controller.schedule.empty() && site.controller.gain_schedule.has_value()
                                 ? " (remove controller.gain_schedule.enabled: false to let the compiler schedule K)"
                             : controller.schedule.empty() && site.controller.gain ? " (remove controller.gain to let the compiler schedule K)"
                                                                                   : "";
  for (std::size_t s = 0; s < site.scenarios.size(); ++s) {
    const Scenario& sc = site.scenarios[s];
    std::vector<std::pair<std::string, double>> points{{"initial_state", sc.initial_state(2)}};
    for (std::size_t r = 0; r < sc.references.size(); ++r)
      points.push_back({"references[" + std::to_string(r) + "].target", sc.references[r].target(0)});
    for (const auto& [field, pitch] : points)
      if (!loop.contains(pitch))
        throw InputError(site.path + ": scenarios[" + std::to_string(s) + "]." + field + ": pitch " + number_text(pitch / kDeg) +
                         " deg lies where the inner loop is not certified stable (" + gain + " certified on " + range +
                         " at compiler.stability_margin " + number_text(margin, "%g") + " 1/s)" + remedy);
  }
}

}  // namespace

const char* compiler_version() { return "boomgov-compiler 0.1.0"; }

Artifact compile_site(const Site& site, CompileReport& report, const CompileProgress& progress) {
  const auto start = Clock::now();
  report = {};
  report.worst_lyapunov_eigenvalue = -std::numeric_limits<double>::infinity();
  if ((site.limits.yaw_min && *site.limits.yaw_min < site.compiler.yaw_span_min) ||
      (site.limits.yaw_max && *site.limits.yaw_max > site.compiler.yaw_span_max))
    throw InputError(site.path + ": limits.yaw: reaches beyond compiler.yaw_span, where the obstacles are not embedded");
  if (site.limits.torque_u3 || site.limits.torque_u4)
    throw InputError(site.path + ": limits.torque: torque constraints are not supported by this compiler version");
  for (std::size_t i = 0; i < site.obstacles.size(); ++i) {
    const Box& b = site.obstacles[i];
    if (signed_distance(b, Vector3::Zero()) <= 0.0)
      throw InputError(site.path + ": obstacles[" + std::to_string(i) + "] (" + b.name + "): contains the crane's pivot");
  }
  Artifact a;
  a.compiler_version = compiler_version();
  a.site_name = site.name;
  a.site_path = site.path;
  a.site_hash = site.content_hash;
  a.crane = site.crane;
  a.design_kinematics = site.design_kinematics;
  a.design_pitch = site.controller.design_pitch;
  const Controller controller = design_controller(site);
  a.gain = controller.gain;
  a.gain_schedule = controller.schedule;
  a.erg = site.erg;
  a.simulation = site.simulation;
  a.limits = safety_limits(site);
  a.scenarios = site.scenarios;

  // 1. Inflate by the swing margin (and the load radius).
  const SwingMargin margin = swing_margin(site.crane.rope_length, site.limits.swing, site.design_kinematics);
  a.swing_margin_horizontal = margin.horizontal;
  a.swing_margin_vertical = margin.vertical_rise;
  std::vector<Box> inflated;
  for (const Box& b : site.obstacles) inflated.push_back(inflate(b, margin.horizontal + site.load_radius, site.load_radius));
  for (std::size_t i = 0; i < inflated.size(); ++i)
    if (signed_distance(inflated[i], Vector3::Zero()) <= 0.0)
      throw InputError(site.path + ": obstacles[" + std::to_string(i) + "] (" + inflated[i].name +
                       "): inflated by the swing margin it contains the crane's pivot");

  // 2-3. Joint-space images and their tangent embedding.
  auto t = Clock::now();
  EmbeddingSettings settings;
  settings.boom_length = site.crane.boom_length;
  settings.rope_length = site.crane.rope_length;
  settings.pitch_min = site.limits.pitch_min;
  settings.pitch_max = site.limits.pitch_max;
  settings.yaw_span_min = site.compiler.yaw_span_min;
  settings.yaw_span_max = site.compiler.yaw_span_max;
  settings.tolerance = site.compiler.tolerance;
  const TangentEmbedding embedding = embed_obstacles(settings, inflated, [&](std::size_t done, std::size_t total) {
    if (progress) progress("embedding", done, total);
  });
  report.seconds_embedding = seconds_since(t);
  report.column_width = embedding.column_width;
  std::vector<std::size_t> dropped;
  for (std::size_t i = 0; i < embedding.images.size(); ++i) {
    const ObstacleImage& image = embedding.images[i];
    ObstacleRecord record;
    record.box = site.obstacles[i];
    record.inflated = image.inflated;
    for (const ImageOutline& o : image.outline) record.outline.push_back({o.outer, o.holes});
    record.image_area = image.image_area;
    record.polygon_area = image.polygon_area;
    record.max_excess = image.max_excess;
    record.dropped = image.dropped;
    if (image.dropped) dropped.push_back(i);
    a.obstacles.push_back(std::move(record));
  }
  // A scan drops hundreds of boxes (those near the ground): one warning then, not one each.
  if (dropped.size() <= 5) {
    for (const std::size_t i : dropped)
      report.warnings.push_back(site.path + ": obstacles[" + std::to_string(i) + "] (" + site.obstacles[i].name +
                                "): out of the load's reach within the limits: dropped");
  } else {
    report.warnings.push_back(site.path + ": obstacles: " + std::to_string(dropped.size()) + " of " +
                              std::to_string(site.obstacles.size()) + " boxes (" + site.obstacles[dropped.front()].name +
                              ", ...) are out of the load's reach within the limits: dropped");
  }

  // Scenario points must be admissible: outside every image and inside the limits.
  for (std::size_t s = 0; s < site.scenarios.size(); ++s) {
    const Scenario& sc = site.scenarios[s];
    std::vector<std::pair<std::string, Vector2>> points{{"initial_state", Vector2(sc.initial_state(2), sc.initial_state(3))}};
    for (std::size_t r = 0; r < sc.references.size(); ++r)
      points.push_back({"references[" + std::to_string(r) + "].target", sc.references[r].target});
    for (const auto& [field, p] : points) {
      const std::string where = site.path + ": scenarios[" + std::to_string(s) + "]." + field + ": ";
      if (p(0) < site.limits.pitch_min || p(0) > site.limits.pitch_max)
        throw InputError(where + "pitch " + std::to_string(p(0) / kDeg) + " deg lies outside limits.pitch");
      const double yaw_lo = site.limits.yaw_min.value_or(site.compiler.yaw_span_min);
      const double yaw_hi = site.limits.yaw_max.value_or(site.compiler.yaw_span_max);
      if (p(1) < yaw_lo || p(1) > yaw_hi)
        throw InputError(where + "yaw " + std::to_string(p(1) / kDeg) + " deg lies outside " +
                         (site.limits.yaw_min ? "limits.yaw" : "compiler.yaw_span (the obstacles are embedded over it only)"));
      for (std::size_t i = 0; i < inflated.size(); ++i)
        if (image_contains(site.crane.boom_length, site.crane.rope_length, inflated[i], p(0), p(1)))
          throw InputError(where + "(" + std::to_string(p(0) / kDeg) + ", " + std::to_string(p(1) / kDeg) +
                           ") deg puts the load inside obstacle '" + site.obstacles[i].name + "' (inflated by the swing margin)");
    }
  }

  // 4. Half-planes.
  a.constraints = linear_constraints(site);
  certify_inner_loop(site, controller, a);
  for (std::size_t p = 0; p < embedding.pieces.size(); ++p) add_polygon(embedding.pieces[p], p, a);
  for (const LinearConstraint& c : a.constraints)
    if (c.kind == "ground")
      for (const auto& sc : site.scenarios)
        for (const auto& r : sc.references)
          if (r.target(0) > c.d)
            throw InputError(site.path + ": scenarios (" + sc.name + "): a reference puts the load below ground_z");

  // A reference closer than delta to a constraint cannot be reached: the navigation field's
  // repulsion balances the attraction at distance delta (docs/erg.md).
  for (std::size_t s = 0; s < site.scenarios.size(); ++s)
    for (std::size_t r = 0; r < site.scenarios[s].references.size(); ++r) {
      const Vector2 target = site.scenarios[s].references[r].target;
      double nearest = std::numeric_limits<double>::infinity();
      std::string what;
      for (const LinearConstraint& c : a.constraints) {
        const Vector2 beta_v(c.beta(2), c.beta(3));
        if (beta_v.norm() == 0.0) continue;
        const double distance = (c.d - beta_v.dot(target)) / beta_v.norm();
        if (distance < nearest) nearest = distance, what = c.kind;
      }
      for (const PolygonConstraint& p : a.polygons) {
        double distance = -std::numeric_limits<double>::infinity();
        for (const int e : p.edges) {
          const LinearConstraint& c = a.edges[static_cast<std::size_t>(e)];
          distance = std::max(distance, c.d - c.beta(2) * target(0) - c.beta(3) * target(1));
        }
        if (distance < nearest) nearest = distance, what = "the embedding of " + p.obstacles.front();
      }
      if (nearest < site.erg.delta)
        report.warnings.push_back(site.path + ": scenarios[" + std::to_string(s) + "].references[" + std::to_string(r) +
                                  "].target: lies " + std::to_string(nearest / kDeg) + " deg from " + what +
                                  ", closer than erg.delta: the governor will stop short of it");
    }

  // 5. Lyapunov matrices at the design point.
  t = Clock::now();
  const Matrix8 design_loop = closed_loop_at(controller, a.design_pitch);
  if (Eigen::EigenSolver<Matrix8>(design_loop).eigenvalues().real().maxCoeff() >= 0.0)
    throw InputError(site.path + ": controller: the closed loop is not stable at design_pitch");
  a.decay_rate = site.compiler.decay_rate > 0.0 ? site.compiler.decay_rate : default_decay_rate(design_loop);
  a.q_max = site.compiler.q_max;
  LyapunovDesigner designer(design_loop, a.decay_rate, a.q_max);
  const std::size_t total = a.constraints.size() + a.edges.size();
  std::size_t done = 0;
  auto design = [&](LinearConstraint& c) {
    LyapunovMatrix m;
    std::string error;
    if (!designer.design(c.beta, m, error)) throw InputError(site.path + ": compiler: " + c.name + ": " + error);
    c.P = m.P;
    report.worst_lyapunov_eigenvalue = std::max(report.worst_lyapunov_eigenvalue, m.certificate.lyapunov_max_eigenvalue);
    report.worst_duality_gap = std::max(report.worst_duality_gap, m.certificate.duality_gap);
    if (progress && ++done % 64 == 0) progress("lyapunov", done, total);
  };
  for (LinearConstraint& c : a.constraints) design(c);
  for (LinearConstraint& c : a.edges) design(c);
  report.max_det_solves = designer.max_det_solves();
  report.decoupled = designer.decoupled();
  report.seconds_lyapunov = seconds_since(t);

  // 6. Certify: the pitch range of applied references around the design point over which each
  // P still proves a Lyapunov decrease of the closed loop linearised there (1 deg grid).
  t = Clock::now();
  std::vector<double> grid;
  for (double th = site.limits.pitch_min; th <= site.limits.pitch_max + 1e-12; th += kDeg) grid.push_back(th);
  std::vector<Matrix8> loops;
  for (const double th : grid) loops.push_back(closed_loop_at(controller, th));
  std::size_t centre = 0;
  while (centre + 1 < grid.size() && grid[centre + 1] <= a.design_pitch) ++centre;
  // Whether A^T P + P A < 0 does not change when the decoupled blocks of P are scaled (A_cl is
  // block diagonal at every theta3v), so the range is computed once per normalised P.
  std::map<std::vector<double>, std::array<double, 2>> ranges;
  auto certify = [&](LinearConstraint& c) {
    Matrix8 shape = c.P;
    if (report.decoupled) {
      for (const auto& block : kBlockIndices) {
        double norm = 0.0;
        for (const int i : block)
          for (const int j : block) norm += c.P(i, j) * c.P(i, j);
        for (const int i : block)
          for (const int j : block) shape(i, j) /= std::sqrt(norm);
      }
    } else {
      shape /= c.P.norm();
    }
    std::vector<double> key(shape.data(), shape.data() + 64);
    for (double& k : key) k = std::round(k * 1e9);
    const auto known = ranges.find(key);
    if (known != ranges.end()) {
      c.certified_pitch = known->second;
      return;
    }
    if (!certifies(c.P, loops[centre])) {
      c.certified_pitch = {a.design_pitch, a.design_pitch};
    } else {
      std::size_t lo = centre, hi = centre;
      while (lo > 0 && certifies(c.P, loops[lo - 1])) --lo;
      while (hi + 1 < grid.size() && certifies(c.P, loops[hi + 1])) ++hi;
      c.certified_pitch = {grid[lo], grid[hi]};
    }
    ranges.emplace(std::move(key), c.certified_pitch);
  };
  for (LinearConstraint& c : a.constraints) certify(c);
  for (LinearConstraint& c : a.edges) certify(c);
  report.seconds_certify = seconds_since(t);

  // Every start must pass the governor's own check (swing, rates, every constraint, a
  // non-negative margin, a certified pitch): else `boomgov run` would refuse it.
  const CraneModel design_model{a.crane, a.design_kinematics};
  ExplicitReferenceGovernor governor(a, a.controller(), design_model);
  for (std::size_t s = 0; s < site.scenarios.size(); ++s) {
    const Vector8& x0 = site.scenarios[s].initial_state;
    const std::string where = site.path + ": scenarios[" + std::to_string(s) + "].initial_state: ";
    if (!(x0(0) * x0(0) + x0(1) * x0(1) < 1.0))
      throw InputError(where + "theta1, theta2 lie outside the pendulum's domain (theta1^2 + theta2^2 < 1)");
    const GovernorOutput out = governor.reset(x0, Vector2(x0(2), x0(3)));
    if (out.status == GovernorStatus::infeasible_start)
      throw InputError(where + "the governor refuses this start: " +
                       (out.limiting_constraint >= 0 ? governor.describe(out.limiting_constraint) + " (safety margin " + number_text(out.safety_margin, "%.3g") + ")"
                                          : std::string("it violates a constraint")));
  }
  report.seconds_total = seconds_since(start);
  return a;
}

}  // namespace boomgov
