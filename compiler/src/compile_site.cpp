#include "boomgov/compiler/compile_site.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <numbers>

#include "boomgov/compiler/load_cases.hpp"
#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/tightening.hpp"
#include "boomgov/compiler/lyapunov_design.hpp"
#include "boomgov/compiler/pitch_table.hpp"
#include "boomgov/compiler/obstacle_image.hpp"
#include "boomgov/compiler/input_error.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/compiler/tangent_embedding.hpp"
#include "boomgov/runtime/closed_loop.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/reference_clearance.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }


LinearConstraint state_constraint(ConstraintKind kind, std::string name, int index, double sign, double d) {
  LinearConstraint c;
  c.kind = kind;
  c.name = std::move(name);
  c.beta(index) = sign;
  c.d = d;
  return c;
}

// The stand-alone linear constraints beta^T x <= d: pitch (eqs 8-9), ground, yaw, swing (10-13).
std::vector<LinearConstraint> linear_constraints(const Site& site) {
  std::vector<LinearConstraint> out;
  const SiteLimits& l = site.limits;
  out.push_back(state_constraint(ConstraintKind::pitch_min, "theta3 >= pitch_min", 2, -1.0, -l.pitch_min));
  out.push_back(state_constraint(ConstraintKind::pitch_max, "theta3 <= pitch_max", 2, 1.0, l.pitch_max));
  if (site.ground_z) {
    // The load is lowest at rest (a swing only lifts it): L cos theta3 - l - r >= ground_z. The
    // boom's lowest point is its tip (the pivot is above ground), L cos theta3 - r_boom, and the
    // hook block's L cos theta3 - r_hook: the deepest of the three below the tip decides.
    double below_tip = site.crane.rope_length + site.load_radius;
    if (site.compiler.body_images) {
      below_tip = std::max(below_tip, site.bodies.boom_growth());
      if (site.bodies.hook_block) below_tip = std::max(below_tip, site.bodies.hook_growth());
    }
    const double c = (*site.ground_z + below_tip) / site.crane.boom_length;
    if (c >= std::cos(l.pitch_min))
      throw InputError(site.path + ": ground_z: the load hits the ground at every pitch inside the limits");
    if (c > -1.0 && std::acos(c) < l.pitch_max) out.push_back(state_constraint(ConstraintKind::ground, "load above ground_z", 2, 1.0, std::acos(c)));
    // The ballast arm's end, L1 behind the pivot, is lowest at the smallest pitch:
    // -L1 cos theta3 - r_ballast >= ground_z. On most sites it never binds (docs/compiler.md s.1b).
    const double cb = (-*site.ground_z - site.bodies.ballast_growth()) / site.crane.ballast_length;
    if (site.compiler.body_images && cb < std::cos(l.pitch_min)) {
      if (cb <= -1.0 || std::acos(cb) >= l.pitch_max)
        throw InputError(site.path + ": ground_z: the ballast arm hits the ground at every pitch inside the limits");
      out.push_back(state_constraint(ConstraintKind::ballast_ground, "ballast arm above ground_z", 2, -1.0, -std::acos(cb)));
    }
  }
  // The obstacles are embedded over the yaw span only, so v must stay inside it: the site's yaw
  // limits where it has them, the span otherwise.
  out.push_back(state_constraint(ConstraintKind::yaw_min, l.yaw_min ? "theta4 >= yaw_min" : "theta4 >= yaw span", 3, -1.0,
                                 -l.yaw_min.value_or(site.compiler.yaw_span_min)));
  out.push_back(state_constraint(ConstraintKind::yaw_max, l.yaw_max ? "theta4 <= yaw_max" : "theta4 <= yaw span", 3, 1.0,
                                 l.yaw_max.value_or(site.compiler.yaw_span_max)));
  out.push_back(state_constraint(ConstraintKind::swing, "theta1 <= swing", 0, 1.0, l.swing));
  out.push_back(state_constraint(ConstraintKind::swing, "-theta1 <= swing", 0, -1.0, l.swing));
  out.push_back(state_constraint(ConstraintKind::swing, "theta2 <= swing", 1, 1.0, l.swing));
  out.push_back(state_constraint(ConstraintKind::swing, "-theta2 <= swing", 1, -1.0, l.swing));
  return out;
}

// Half-planes of a counter-clockwise convex polygon in (theta3, theta4): edge p_i -> p_i+1 has the
// outward normal n = (t_y, -t_x); outside the polygon across it means -n^T v <= -n^T p_i.
void add_polygon(const ConvexPiece& piece, std::size_t piece_index, ImageFamily family, Artifact& a) {
  PolygonConstraint polygon;
  polygon.family = family;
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
    c.kind = ConstraintKind::edge;
    c.name = "polygon " + std::to_string(piece_index) + " edge " + std::to_string(i);
    c.beta(2) = beta_v(0);
    c.beta(3) = beta_v(1);
    c.d = beta_v.dot(p);
    polygon.edges.push_back(static_cast<int>(a.edges.size()));
    a.edges.push_back(c);
  }
  a.polygons.push_back(std::move(polygon));
}

// A family of images other than the load's (docs/compiler.md s.1b): a body of the crane and the
// obstacle boxes as that body's embedding sees them.
struct BodyFamily {
  ImageFamily family;  // boom, hook_block, ballast_arm
  std::string words;   // for messages
  EmbeddingSettings settings;
  std::vector<Box> boxes;
  TangentEmbedding embedding;
};

std::vector<BodyFamily> body_families(const Site& site, const EmbeddingSettings& load) {
  std::vector<BodyFamily> out;
  if (!site.compiler.body_images) return out;
  const CraneBodies& b = site.bodies;
  auto grown = [&](double by) {
    std::vector<Box> boxes;
    for (const Box& box : site.obstacles) boxes.push_back(inflate(box, by, by));
    return boxes;
  };
  BodyFamily boom{ImageFamily::boom, "the boom", load, grown(b.boom_growth()), {}};
  boom.settings.body = ImageBody::segment;
  out.push_back(std::move(boom));
  // A hook block no larger than the boom's radius lies inside the boom's capsule at the tip.
  if (b.hook_block && b.hook_growth() > b.boom_growth()) {
    BodyFamily hook{ImageFamily::hook_block, "the hook block", load, grown(b.hook_growth()), {}};
    hook.settings.rope_length = 0.0;  // a point at the tip, grown by the block's radius
    out.push_back(std::move(hook));
  }
  BodyFamily ballast{ImageFamily::ballast_arm, "the ballast arm", load, grown(b.ballast_growth()), {}};
  ballast.settings.body = ImageBody::segment;
  ballast.settings.boom_length = site.crane.ballast_length;
  for (Box& box : ballast.boxes) box = reflect_through_pivot(box);
  out.push_back(std::move(ballast));
  return out;
}

bool family_contains(const BodyFamily& f, std::size_t i, const Vector2& v) {
  if (f.settings.body == ImageBody::segment) return segment_image_contains(f.settings.boom_length, f.boxes[i], v(0), v(1));
  return image_contains(f.settings.boom_length, f.settings.rope_length, f.boxes[i], v(0), v(1));
}


std::string payload_cell_text(const LoadCase& c) {
  return number_text(c.payload[0], "%.4g") + " .. " + number_text(c.payload[1], "%.4g") + " kg measured";
}

// The closed loop linearised at applied pitch theta3: of x (N = 8), or of (x, xi) (N = 10).
template <int N>
Eigen::Matrix<double, N, N> loop_at(const Controller& controller, double theta3) {
  if constexpr (N == 10) return augmented_closed_loop(controller, theta3);
  else return closed_loop(controller, theta3);
}
template <int N>
auto& P_of(LinearConstraint& c) {
  if constexpr (N == 10) return c.P_augmented;
  else return c.P;
}

// Sections 5 and 6 of docs/compiler.md: every constraint's P (max-det LMI at the design point),
// then the applied pitch range over which it still certifies a decrease.
template <int N>
void lyapunov_matrices(const Site& site, const Controller& controller, Artifact& a, CompileReport& report,
                       const CompileProgress& progress) {
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  // 5. Lyapunov matrices at the design point.
  auto t = Clock::now();
  const Matrix design_loop = loop_at<N>(controller, a.design_pitch);
  if (largest_real_part(design_loop) >= 0.0)
    throw InputError(site.path + ": controller: the closed loop is not stable at design_pitch");
  a.decay_rate = site.compiler.decay_rate > 0.0 ? site.compiler.decay_rate : default_decay_rate(design_loop);
  a.q_max = site.compiler.q_max;
  LyapunovDesignerN<N> designer(design_loop, a.decay_rate, a.q_max);
  const std::size_t total = a.constraints.size() + a.edges.size();
  std::size_t done = 0;
  // The P of a unit direction of the loop's state (x - x_v [, xi]).
  auto design_direction = [&](const Vector& beta, const std::string& name) -> Matrix {
    LyapunovMatrixN<N> m;
    std::string error;
    if (!designer.design(beta, m, error)) throw InputError(site.path + ": compiler: " + name + ": " + error);
    report.worst_lyapunov_eigenvalue = std::max(report.worst_lyapunov_eigenvalue, m.certificate.lyapunov_max_eigenvalue);
    report.worst_duality_gap = std::max(report.worst_duality_gap, m.certificate.duality_gap);
    return m.P;
  };
  auto design = [&](LinearConstraint& c) {
    Vector beta = Vector::Zero();
    beta.template head<8>() = c.beta;
    P_of<N>(c) = design_direction(beta, c.name);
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
  std::vector<Matrix> loops;
  for (const double th : grid) loops.push_back(loop_at<N>(controller, th));
  std::size_t centre = 0;
  while (centre + 1 < grid.size() && grid[centre + 1] <= a.design_pitch) ++centre;
  // Whether A^T P + P A < 0 does not change when the decoupled blocks of P are scaled (A_cl is
  // block diagonal at every theta3v), so the range is computed once per normalised P.
  std::map<std::vector<double>, std::array<double, 2>> ranges;
  auto certify = [&](LinearConstraint& c) {
    const Matrix& P = P_of<N>(c);
    Matrix shape = P;
    if (report.decoupled) {
      for (int b = 0; b < 2; ++b) {  // block b: the states 2 i + b
        double norm = 0.0;
        for (int i = b; i < N; i += 2)
          for (int j = b; j < N; j += 2) norm += P(i, j) * P(i, j);
        for (int i = b; i < N; i += 2)
          for (int j = b; j < N; j += 2) shape(i, j) /= std::sqrt(norm);
      }
    } else {
      shape /= P.norm();
    }
    std::vector<double> key(shape.data(), shape.data() + N * N);
    for (double& k : key) k = std::round(k * 1e9);
    const auto known = ranges.find(key);
    if (known != ranges.end()) {
      c.certified_pitch = known->second;
      return;
    }
    if (!certifies(P, loops[centre])) {
      c.certified_pitch = {a.design_pitch, a.design_pitch};
    } else {
      std::size_t lo = centre, hi = centre;
      while (lo > 0 && certifies(P, loops[lo - 1])) --lo;
      while (hi + 1 < grid.size() && certifies(P, loops[hi + 1])) ++hi;
      c.certified_pitch = {grid[lo], grid[hi]};
    }
    ranges.emplace(std::move(key), c.certified_pitch);
  };
  for (LinearConstraint& c : a.constraints) certify(c);
  for (LinearConstraint& c : a.edges) certify(c);
  // Torque limits (docs/erg.md, "Torque limits"): each sign of each limit gets the P of the unit
  // direction of its normal -sign (K_i [, K_i,xi]) at the design point (design_torque_normal), designed
  // and certified as above; the normal and the offset themselves are the runtime controller's at
  // every v.
  const Vector2 torque_max = a.constrained_limits().torque_max;  // less the tightening
  for (int input = 0; input < 2; ++input) {
    if (!std::isfinite(a.limits.torque_max(input))) continue;
    const std::string field = site.path + ": limits.torque." + (input == 0 ? "u3" : "u4") + ": ";
    for (const double sign : {1.0, -1.0}) {
      const Vector b = design_torque_normal(a, input, sign);  // (a.controller() is `controller`)
      if (!(b.norm() > 0.0)) throw InputError(field + "the gain at design_pitch does not act on this input");
      LinearConstraint c;  // (its beta unused: certify() reads P)
      c.name = std::string(sign < 0.0 ? "-" : "") + (input == 0 ? "u3" : "u4") + " <= limit";
      P_of<N>(c) = design_direction(b / b.norm(), c.name);
      certify(c);
      TorqueConstraint tc;
      tc.input = input;
      tc.sign = sign;
      tc.limit = torque_max(input);
      tc.P = c.P;
      tc.P_augmented = c.P_augmented;
      tc.certified_pitch = c.certified_pitch;
      a.torque_constraints.push_back(tc);
    }
  }
  report.seconds_certify = seconds_since(t);
  if (!site.compiler.pitch_table) {
    std::array<double, 2> everywhere = {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    for (const std::vector<LinearConstraint>* list : {&a.constraints, &a.edges})
      for (const LinearConstraint& c : *list)
        everywhere = {std::max(everywhere[0], c.certified_pitch[0]), std::min(everywhere[1], c.certified_pitch[1])};
    report.warnings.push_back(site.path + ": compiler.lyapunov: design_pitch (the paper's scheme): its P certify the loop's decrease only for applied pitch " +
                              number_text(everywhere[0] / kDeg, "%.2f") + " .. " + number_text(everywhere[1] / kDeg, "%.2f") +
                              " deg; elsewhere the margin is a heuristic, and heavy payloads have broken limits with it (docs/robustness.md); "
                              "the default, pitch_table, certifies every applied pitch");
  }

  // 6b. The Lyapunov shapes per load case (docs/erg.md, "Lyapunov sets per load case"): for the
  // design_pitch scheme one node at the design pitch, with pitch_table the nodes over every pitch
  // the case's loop is certified at; each designed and certified on the case's own loops (its
  // gain, every true payload of Artifact::load_case_loop_payloads). The nominal payload measured
  // exactly with design_pitch (the paper) keeps the constraints' own P.
  const bool nominal_only = a.load_cases.size() == 1 && a.payload_accuracy == 0.0;
  if (!site.compiler.pitch_table && nominal_only) return;
  if (!report.decoupled) {
    report.warnings.push_back(site.path + ": compiler.lyapunov: the closed loop does not decouple (a gain with cross terms): "
                              "one P per constraint, designed at controller.design_pitch on the nominal payload's loop, is used "
                              "at every pitch and payload");
    return;
  }
  t = Clock::now();
  a.lyapunov_scheme = site.compiler.pitch_table ? LyapunovScheme::pitch_table : LyapunovScheme::design_pitch;
  PitchTableSettings settings;
  settings.design_pitch = a.design_pitch;
  settings.design_decay_rate = a.decay_rate;
  settings.design_loop_rate = -largest_real_part(Eigen::MatrixXd(design_loop));
  settings.q_max = a.q_max;
  const std::vector<LyapunovShapeKey> keys = shape_keys(a, N / 2);
  for (std::size_t k = 0; k < a.load_cases.size(); ++k) {
    std::vector<Controller> plants;
    for (const double m : a.load_case_loop_payloads(k)) plants.push_back(a.load_case_loop(k, m));
    const std::function<std::vector<Matrix>(double)> loops = [&](double theta3v) {
      std::vector<Matrix> out;
      for (const Controller& plant : plants) out.push_back(loop_at<N>(plant, theta3v));
      return out;
    };
    const std::vector<std::array<double, 2>>& cover = a.load_cases[k].certified_pitch;  // increasing, disjoint
    const std::string field = site.path + ": compiler.lyapunov: " +
                              (nominal_only ? std::string() : "load case " + std::to_string(k) + " (" + payload_cell_text(a.load_cases[k]) + "): ");
    LyapunovTable table;
    std::string error;
    const bool designed = site.compiler.pitch_table
                              ? design_pitch_table<N>(loops, keys, cover, settings, table, error,
                                                      a.lyapunov_tables.empty() ? nullptr : &a.lyapunov_tables.back())
                              : design_pitch_node<N>(loops, keys, {cover.front()[0], cover.back()[1]}, settings, table, error);
    if (!designed) throw InputError(field + error);
    for (const UncertifiedPitch& u : table.uncertified)
      report.warnings.push_back(field + "applied pitch " + number_text(u.pitch[0] / kDeg, "%.2f") + " .. " +
                                number_text(u.pitch[1] / kDeg, "%.2f") + " deg: " + u.reason +
                                ": the governor applies no v there (as in the gap at 90 deg)");
    a.lyapunov_tables.push_back(std::move(table));
  }
  report.seconds_pitch_table = seconds_since(t);
}

std::string payloads_text(const CertifiedLoadCase& c) {
  return number_text(c.lightest, "%.4g") + " .. " + number_text(c.heaviest, "%.4g") + " kg";
}

// The certified pitch range of the inner loop (docs/erg.md, "Certified pitch range"), per load
// case: the sampled loop must hold wherever the continuous one does, each case's range becomes
// its certified_pitch, the ends of their hull below the site's limits become constraints on
// theta3, and every scenario point must lie inside the range of the scenario payload's case.
void certify_inner_loop(const Site& site, const std::vector<CertifiedLoadCase>& cases, Artifact& a) {
  const double period = control_period(site), margin = site.compiler.stability_margin;
  const bool declared = site.payload.declared || cases.size() > 1;
  // The tightening may have raised the margin (docs/robustness.md): then that is the cause to name.
  const std::string raised = a.tightening.stability_margin > 0.0 ? " (raised from its declared value by the tightening for the uncertainty)" : "";
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const LoopCertificate& loop = cases[k].certificate;
    const std::string gain = cases[k].load_case.gain_schedule.empty() ? "fixed K" : "scheduled K";
    const std::string payload = declared ? " for true payloads " + payloads_text(cases[k]) : "";
    if (loop.sampling_fails)
      throw InputError(site.path + ": simulation.control_period: " + number_text(period, "%g") + " s is too long: the " +
                       gain + " sampled at it decays at " + number_text(loop.sampling_worst_rate, "%.3g") +
                       " 1/s at pitch " + number_text(loop.sampling_worst_theta3v / kDeg, "%.2f") +
                       " deg" + payload + ", below compiler.stability_margin " + number_text(margin, "%g") + " 1/s" + raised);
    if (loop.certified.empty())
      throw InputError(site.path + (declared ? ": crane.payload_range: " : ": controller: ") + "the inner loop (" + gain +
                       ") decays at compiler.stability_margin " + number_text(margin, "%g") + " 1/s" + raised + " at no pitch inside limits.pitch" +
                       payload + (declared ? " (narrow the range, or measure the payload better: crane.payload_accuracy)" : ""));
    a.load_cases[k].certified_pitch.clear();
    for (const PitchInterval& i : loop.certified) a.load_cases[k].certified_pitch.push_back({i.lo, i.hi});
    lowest = std::min(lowest, loop.certified.front().lo);
    highest = std::max(highest, loop.certified.back().hi);
  }
  a.stability_margin = margin;
  if (lowest > site.limits.pitch_min)
    a.constraints.push_back(state_constraint(ConstraintKind::stability_min, "theta3 >= certified pitch", 2, -1.0, -lowest));
  if (highest < site.limits.pitch_max && highest < pitch_ceiling(site))
    a.constraints.push_back(state_constraint(ConstraintKind::stability_max, "theta3 <= certified pitch", 2, 1.0, highest));
  const bool fixed = cases.front().load_case.gain_schedule.empty();
  const std::string remedy = fixed && site.controller.gain_schedule.has_value()
                                 ? " (remove controller.gain_schedule.enabled: false to let the compiler schedule K)"
                             : fixed && site.controller.gain ? " (remove controller.gain to let the compiler schedule K)"
                                                             : "";
  for (std::size_t s = 0; s < site.scenarios.size(); ++s) {
    const Scenario& sc = site.scenarios[s];
    const double mass = sc.payload > 0.0 ? sc.payload : site.crane.payload_mass;
    const int k = find_load_case(a.load_cases, mass);
    if (k < 0)
      throw InputError(site.path + ": scenarios[" + std::to_string(s) + "].payload: " + number_text(mass, "%g") +
                       " kg lies outside crane.payload_range");
    const CertifiedLoadCase& c = cases[static_cast<std::size_t>(k)];
    const std::string gain = c.load_case.gain_schedule.empty() ? "fixed K" : "scheduled K";
    std::vector<std::array<double, 2>> certified;
    for (const PitchInterval& i : c.certificate.certified) certified.push_back({i.lo, i.hi});
    std::vector<std::pair<std::string, double>> points{{"initial_state", sc.initial_state(2)}};
    for (std::size_t r = 0; r < sc.references.size(); ++r)
      points.push_back({"references[" + std::to_string(r) + "].target", sc.references[r].target(0)});
    for (const auto& [field, pitch] : points)
      if (!c.certificate.contains(pitch)) {
        const auto [pitch_text, range] = refused_pitch_text(pitch, certified);
        throw InputError(site.path + ": scenarios[" + std::to_string(s) + "]." + field + ": pitch " + pitch_text +
                         " deg lies where the inner loop is not certified stable (" + gain + " certified on " + range + " deg" +
                         (declared ? " for true payloads " + payloads_text(c) : "") + " at compiler.stability_margin " +
                         number_text(margin, "%g") + " 1/s)" + remedy);
      }
  }
}

// The torque that holds the crane at rest at v (u_eq, eq 18) must lie within the limits (less
// their tightening) at every scenario point, else v could never rest there: refused. Where it
// exceeds a limit elsewhere in the pitch range, v cannot pass that pitch: a warning (docs/erg.md,
// "Torque limits"). Checked for the heaviest payload the site declares, which needs the most.
void check_static_torque(const Site& site, const Controller& controller, const Artifact& a, CompileReport& report) {
  if (!a.limits.torque_limited()) return;
  CraneModel heaviest = controller.model;
  heaviest.parameters.payload_mass = site.payload.declared ? site.payload.hi : site.crane.payload_mass;
  auto need = [&](const Vector2& v) -> Vector2 { return equilibrium_input(heaviest, v(0)).cwiseAbs(); };
  const Vector2 torque_max = a.constrained_limits().torque_max;
  for (std::size_t s = 0; s < site.scenarios.size(); ++s) {
    const Scenario& sc = site.scenarios[s];
    std::vector<std::pair<std::string, Vector2>> points{{"initial_state", Vector2(sc.initial_state(2), sc.initial_state(3))}};
    for (std::size_t r = 0; r < sc.references.size(); ++r)
      points.push_back({"references[" + std::to_string(r) + "].target", sc.references[r].target});
    for (const auto& [field, p] : points)
      for (int i = 0; i < 2; ++i)
        if (need(p)(i) >= torque_max(i))
          throw InputError(site.path + ": scenarios[" + std::to_string(s) + "]." + field + ": holding the crane at rest there takes " +
                           number_text(need(p)(i), "%.2f") + " N m of " + (i == 0 ? "u3" : "u4") + ", not below limits.torque." +
                           (i == 0 ? "u3" : "u4") + " less its tightening (" + number_text(torque_max(i), "%g") + " N m)");
  }
  double worst = 0.0, at = 0.0;
  for (double th = site.limits.pitch_min; th <= pitch_ceiling(site) + 1e-12; th += 0.1 * kDeg)
    if (need(Vector2(th, 0.0))(0) > worst) worst = need(Vector2(th, 0.0))(0), at = th;
  if (worst >= torque_max(0))
    report.warnings.push_back(site.path + ": limits.torque.u3: holding the crane at rest at pitch " + number_text(at / kDeg, "%.1f") +
                              " deg takes " + number_text(worst, "%.2f") + " N m, above the limit: the governor cannot take v across the pitches where it exceeds it");
}

}  // namespace

const char* compiler_version() { return "boomgov-compiler 0.1.0"; }

CompiledSite compile_site(const Site& declared, CompileReport& report, const CompileProgress& progress) {
  const auto start = Clock::now();
  report = {};
  // The constraints are those of the site tightened for its declared uncertainty; a run is
  // judged against the declared limits (docs/robustness.md).
  const ConstraintTightening tightening = tightening_for(declared);
  const Site site = tightened(declared, tightening);
  report.warnings = tightening_warnings(declared, tightening);
  report.worst_lyapunov_eigenvalue = -std::numeric_limits<double>::infinity();
  if ((site.limits.yaw_min && *site.limits.yaw_min < site.compiler.yaw_span_min) ||
      (site.limits.yaw_max && *site.limits.yaw_max > site.compiler.yaw_span_max))
    throw InputError(site.path + ": limits.yaw: reaches beyond compiler.yaw_span, where the obstacles are not embedded");
  for (std::size_t i = 0; i < site.obstacles.size(); ++i) {
    const Box& b = site.obstacles[i];
    if (signed_distance(b, Vector3::Zero()) <= 0.0)
      throw InputError(site.path + ": obstacles[" + std::to_string(i) + "] (" + b.name + "): contains the crane's pivot");
  }
  Artifact a;
  a.compiler_version = compiler_version();
  a.site_name = site.name;
  a.site_path = site.canonical_path.empty() ? site.path : site.canonical_path;
  a.site_hash = site.content_hash;
  a.crane = site.crane;
  a.design_kinematics = site.design_kinematics;
  a.design_pitch = site.controller.design_pitch;
  const std::vector<CertifiedLoadCase> cases = design_load_cases(site);
  for (const CertifiedLoadCase& c : cases) a.load_cases.push_back(c.load_case);
  a.payload_accuracy = site.payload.accuracy;
  a.erg = site.erg;
  a.timing = site.simulation.timing;
  // Integral action's fixed K_i and its limit, the same for every case (the schedules carry theirs).
  a.integral = design_controller(site, site.crane.payload_mass, false).integral;
  const Controller controller = a.controller();  // the nominal payload's: P's design point
  a.limits = safety_limits(declared);
  a.uncertainty = declared.uncertainty;
  a.tightening = tightening;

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
  // 3b. The crane's bodies: their own images and embeddings, one family each.
  std::vector<BodyFamily> families = body_families(site, settings);
  for (BodyFamily& f : families)
    for (std::size_t i = 0; i < f.boxes.size(); ++i)
      if (signed_distance(f.boxes[i], Vector3::Zero()) <= 0.0)
        throw InputError(site.path + ": obstacles[" + std::to_string(i) + "] (" + site.obstacles[i].name + "): grown by the radius and clearance of " +
                         f.words + " it contains the crane's pivot");
  for (BodyFamily& f : families)
    f.embedding = embed_obstacles(f.settings, f.boxes, [&](std::size_t done, std::size_t total) {
      if (progress) progress(std::string("embedding ") + to_string(f.family), done, total);
    });
  a.bodies = site.bodies;
  a.body_images = site.compiler.body_images;
  std::vector<std::string> reached_by(site.obstacles.size());  // the bodies whose image of it is embedded
  for (const BodyFamily& f : families)
    for (std::size_t i = 0; i < f.embedding.images.size(); ++i) {
      const ObstacleImage& image = f.embedding.images[i];
      if (image.dropped) continue;
      reached_by[i] += (reached_by[i].empty() ? "" : ", ") + f.words;
      BodyImageRecord record;
      record.family = f.family;
      record.obstacle = site.obstacles[i].name;
      record.grown = image.inflated;
      for (const ImageOutline& o : image.outline) record.outline.push_back({o.outer, o.holes});
      record.image_area = image.image_area;
      record.polygon_area = image.polygon_area;
      record.max_excess = image.max_excess;
      a.body_images_list.push_back(std::move(record));
    }
  if (!site.compiler.body_images)
    report.warnings.push_back(site.path + ": compiler.body_images: false: the boom, the hook block and the ballast arm are "
                              "not kept clear of the obstacles");
  report.seconds_embedding = seconds_since(t);
  report.column_width = embedding.column_width;
  std::vector<std::size_t> dropped, load_only_dropped;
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
    if (image.dropped) (reached_by[i].empty() ? dropped : load_only_dropped).push_back(i);
    a.obstacles.push_back(std::move(record));
  }
  // A scan drops hundreds of boxes (those near the ground): one warning then, not one each.
  // Dropped means out of reach of every body the compiler embeds; a box only the load cannot
  // reach stays, embedded for the bodies that can.
  std::string whose = "the load's";
  for (std::size_t f = 0; f < families.size(); ++f)
    whose += (f + 1 == families.size() ? " and " : ", ") + families[f].words + "'s";
  if (dropped.size() <= 5) {
    for (const std::size_t i : dropped)
      report.warnings.push_back(site.path + ": obstacles[" + std::to_string(i) + "] (" + site.obstacles[i].name + "): out of " +
                                whose + " reach within the limits: dropped");
  } else {
    report.warnings.push_back(site.path + ": obstacles: " + std::to_string(dropped.size()) + " of " +
                              std::to_string(site.obstacles.size()) + " boxes (" + site.obstacles[dropped.front()].name +
                              ", ...) are out of " + whose + " reach within the limits: dropped");
  }
  if (load_only_dropped.size() <= 5) {
    for (const std::size_t i : load_only_dropped)
      report.warnings.push_back(site.path + ": obstacles[" + std::to_string(i) + "] (" + site.obstacles[i].name +
                                "): out of the load's reach within the limits: embedded for " + reached_by[i] + " only");
  } else {
    report.warnings.push_back(site.path + ": obstacles: " + std::to_string(load_only_dropped.size()) + " of " +
                              std::to_string(site.obstacles.size()) + " boxes (" + site.obstacles[load_only_dropped.front()].name +
                              ", ...) are out of the load's reach within the limits: embedded for the crane's bodies only");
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
      for (const BodyFamily& f : families)
        for (std::size_t i = 0; i < f.boxes.size(); ++i)
          if (family_contains(f, i, p))
            throw InputError(where + "(" + std::to_string(p(0) / kDeg) + ", " + std::to_string(p(1) / kDeg) + ") deg puts " + f.words +
                             " inside obstacle '" + site.obstacles[i].name + "' (grown by its radius and clearance)");
    }
  }

  // 4. Half-planes.
  a.constraints = linear_constraints(site);
  certify_inner_loop(site, cases, a);
  for (std::size_t p = 0; p < embedding.pieces.size(); ++p) add_polygon(embedding.pieces[p], p, ImageFamily::load, a);
  for (const BodyFamily& f : families)
    for (const ConvexPiece& piece : f.embedding.pieces) add_polygon(piece, a.polygons.size(), f.family, a);
  for (const LinearConstraint& c : a.constraints)
    if (c.kind == ConstraintKind::ground)
      for (const auto& sc : site.scenarios)
        for (const auto& r : sc.references)
          if (r.target(0) > c.d)
            throw InputError(site.path + ": scenarios (" + sc.name + "): a reference puts the load below ground_z");
  for (const LinearConstraint& c : a.constraints)
    if (c.kind == ConstraintKind::ballast_ground)
      for (const auto& sc : site.scenarios)
        for (const auto& r : sc.references)
          if (-r.target(0) > c.d)
            throw InputError(site.path + ": scenarios (" + sc.name + "): a reference puts the ballast arm below ground_z");

  // A reference closer than delta to a constraint cannot be reached: the navigation field's
  // repulsion balances the attraction at distance delta (docs/erg.md).
  for (std::size_t s = 0; s < site.scenarios.size(); ++s)
    for (std::size_t r = 0; r < site.scenarios[s].references.size(); ++r) {
      const ReferenceClearance clearance = reference_clearance(a, site.scenarios[s].references[r].target);
      if (!(clearance.distance < site.erg.delta)) continue;
      const std::size_t nearest = static_cast<std::size_t>(clearance.nearest), n = a.constraints.size();
      std::string what;
      if (nearest < n) {
        what = to_string(a.constraints[nearest].kind);
      } else {
        const PolygonConstraint& p = a.polygons[nearest - n];
        what = (p.family == ImageFamily::load ? "the embedding of " : "the " + std::string(to_string(p.family)) + " embedding of ") +
               p.obstacles.front();
      }
      report.warnings.push_back(site.path + ": scenarios[" + std::to_string(s) + "].references[" + std::to_string(r) +
                                "].target: lies " + std::to_string(clearance.distance / kDeg) + " deg from " + what +
                                ", closer than erg.delta: the governor will stop short of it");
    }

  // Period check (docs/performance.md, "Constraint set size and the governor period"): at worst
  // a governor step evaluates every half-plane three times (the margin at v, at the candidate
  // before and after the one-step prediction), 20 ns each on the reference machine.
  {
    const double half_planes = static_cast<double>(a.constraints.size() + a.edges.size());
    const double worst = kGovernorEvaluationsPerStep * kSecondsPerHalfPlane * half_planes;
    if (worst > kGovernorShareOfPeriod * site.simulation.timing.governor_period()) {
      char text[400];
      std::snprintf(text, sizeof text,
                    ": erg.governor_period: %.0f half-planes in %zu polygons can cost a governor step up to %.2f ms on the "
                    "reference machine (3 x %.0f x 20 ns), more than %.0f %% of the %.3g ms period: lengthen the period, "
                    "coarsen the site (compiler.tolerance, scan.max_boxes) and check the worst step 'boomgov run' reports",
                    half_planes, a.polygons.size(), worst * 1e3, half_planes, kGovernorShareOfPeriod * 100.0,
                    site.simulation.timing.governor_period() * 1e3);
      report.warnings.push_back(site.path + text);
    }
  }

  // 5-6. Lyapunov matrices at the design point, and the pitch range each certifies: of the
  // loop's state x, or with integral action of the augmented (x, xi) (docs/erg.md).
  if (controller.integral.enabled)
    lyapunov_matrices<10>(site, controller, a, report, progress);
  else
    lyapunov_matrices<8>(site, controller, a, report, progress);
  check_static_torque(site, controller, a, report);

  // Every start must pass the governor's own check (swing, rates, every constraint, a
  // non-negative margin, a certified pitch): else `boomgov run` would refuse it.
  ExplicitReferenceGovernor governor(a);
  for (std::size_t s = 0; s < site.scenarios.size(); ++s) {
    const Vector8& x0 = site.scenarios[s].initial_state;
    const std::string where = site.path + ": scenarios[" + std::to_string(s) + "].initial_state: ";
    if (!(x0(0) * x0(0) + x0(1) * x0(1) < 1.0))
      throw InputError(where + "theta1, theta2 lie outside the pendulum's domain (theta1^2 + theta2^2 < 1)");
    const double payload = site.scenarios[s].payload > 0.0 ? site.scenarios[s].payload : site.crane.payload_mass;
    if (governor.set_payload(payload, 0.0) != PayloadStatus::ok)
      throw InputError(site.path + ": scenarios[" + std::to_string(s) + "].payload: " + a.payload_problem(payload, 0.0));
    // The governor's own words (start_problem: the test that refused it, not only the margin's
    // limiting constraint, which a start refused for its pitch or torque would misname).
    const Vector2 v0(x0(2), x0(3));
    if (governor.reset(x0, v0).status == GovernorStatus::infeasible_start)
      throw InputError(where + "the governor refuses this start: " + governor.start_problem(x0, v0));
  }
  report.seconds_total = seconds_since(start);
  return {std::move(a), site.simulation, site.scenarios};
}

}  // namespace boomgov
