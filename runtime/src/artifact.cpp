#include "boomgov/runtime/artifact.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "artifact_pitch_table.hpp"
#include "artifact_validation.hpp"
#include "boomgov/runtime/artifact_fields.hpp"
#include "boomgov/runtime/content_hash.hpp"
#include "boomgov/runtime/parameter_ranges.hpp"
#include "boomgov/runtime/signature.hpp"
#include "boomgov/runtime/files.hpp"

namespace boomgov {
namespace {

using nlohmann::json;
using namespace artifact_fields;

constexpr const char* kFormat = "boomgov-artifact";

// ---- writing ----

json points_json(const std::vector<Vector2>& points) {
  json out = json::array();
  for (const Vector2& p : points) out.push_back({p(0), p(1)});
  return out;
}
json box_json(const Box& b) {
  return {{"name", b.name}, {"min", vector_json<3>(b.min)}, {"max", vector_json<3>(b.max)}, {"yaw", b.yaw}};
}
// With integral action P is the 10 x 10 of the augmented error (x - x_v, xi).
json constraint_json(const LinearConstraint& c, bool integral) {
  return {{"kind", to_string(c.kind)},     {"name", c.name}, {"beta", vector_json<8>(c.beta)},
          {"d", c.d},           {"P", integral ? matrix_json<10, 10>(c.P_augmented) : matrix_json<8, 8>(c.P)},
          {"certified_pitch", {c.certified_pitch[0], c.certified_pitch[1]}}};
}
json outline_json(const std::vector<ImageOutlineData>& rings) {
  json outline = json::array();
  for (const ImageOutlineData& ring : rings) {
    json holes = json::array();
    for (const auto& h : ring.holes) holes.push_back(points_json(h));
    outline.push_back({{"outer", points_json(ring.outer)}, {"holes", holes}});
  }
  return outline;
}
// ---- reading: a FieldError carries the field path up to parse_artifact ----

std::vector<Vector2> points(const json& j, const std::string& path) {
  if (!j.is_array()) throw FieldError{path, "must be a list of points"};
  std::vector<Vector2> out;
  for (const json& p : j) out.push_back(vector<2>(p, path));
  return out;
}
Box box(const json& j, const std::string& path) {
  Box b;
  b.name = text(j, "name", path);
  b.min = vector<3>(at(j, "min", path), join(path, "min"));
  b.max = vector<3>(at(j, "max", path), join(path, "max"));
  b.yaw = number(j, "yaw", path);
  return b;
}
LinearConstraint constraint(const json& j, const std::string& path, bool integral) {
  LinearConstraint c;
  if (const std::string kind = text(j, "kind", path); !parse_constraint_kind(kind, c.kind))
    throw FieldError{join(path, "kind"), "'" + kind + "' is not a constraint kind (" + constraint_kind_names() + ")"};
  c.name = text(j, "name", path);
  c.beta = vector<8>(at(j, "beta", path), join(path, "beta"));
  c.d = number(j, "d", path);
  if (integral)
    c.P_augmented = matrix<10, 10>(at(j, "P", path), join(path, "P"));
  else
    c.P = matrix<8, 8>(at(j, "P", path), join(path, "P"));
  const Vector2 range = vector<2>(at(j, "certified_pitch", path), join(path, "certified_pitch"));
  c.certified_pitch = {range(0), range(1)};
  if (c.beta.squaredNorm() == 0.0) throw FieldError{join(path, "beta"), "must not be zero"};
  const bool symmetric = integral ? (c.P_augmented - c.P_augmented.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * c.P_augmented.cwiseAbs().maxCoeff()
                                  : (c.P - c.P.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * c.P.cwiseAbs().maxCoeff();
  if (!symmetric) throw FieldError{join(path, "P"), "must be symmetric"};
  return c;
}
std::vector<ImageOutlineData> outline(const json& j, const std::string& key, const std::string& path) {
  std::vector<ImageOutlineData> rings;
  for (const json& ring : array(j, key, path)) {
    ImageOutlineData d;
    d.outer = points(at(ring, "outer", join(path, key)), join(path, key) + ".outer");
    for (const json& h : array(ring, "holes", join(path, key))) d.holes.push_back(points(h, join(path, key) + ".holes"));
    rings.push_back(std::move(d));
  }
  return rings;
}

json to_json(const Artifact& a) {
  json j;
  j["format"] = kFormat;
  j["schema_version"] = a.schema_version;
  j["compiler_version"] = a.compiler_version;
  j["site"] = {{"name", a.site_name}, {"path", a.site_path}, {"content_hash", a.site_hash}};
  const CraneParameters& c = a.crane;
  j["crane"] = {{"boom_mass", c.boom_mass},       {"payload_mass", c.payload_mass}, {"ballast_mass", c.ballast_mass},
                {"boom_length", c.boom_length},   {"rope_length", c.rope_length},   {"ballast_length", c.ballast_length},
                {"gravity", c.gravity},           {"inertia_x", c.inertia_x},       {"inertia_y", c.inertia_y},
                {"inertia_z", c.inertia_z},       {"ballast_inertia", c.ballast_inertia}};
  j["design_kinematics"] = a.design_kinematics == PlantModel::paper ? "paper" : "exact";
  json cases = json::array();
  for (const LoadCase& lc : a.load_cases) {
    json schedule = json::array();
    for (std::size_t i = 0; i < lc.gain_schedule.theta3.size(); ++i) {
      schedule.push_back({{"theta3", lc.gain_schedule.theta3[i]}, {"K", matrix_json<2, 8>(lc.gain_schedule.gains[i])}});
      if (a.integral.enabled) schedule.back()["K_i"] = matrix_json<2, 2>(lc.gain_schedule.integral_gains[i]);
    }
    json certified = json::array();
    for (const auto& [lo, hi] : lc.certified_pitch) certified.push_back({lo, hi});
    cases.push_back({{"payload", {lc.payload[0], lc.payload[1]}},
                     {"K", matrix_json<2, 8>(lc.gain)},
                     {"gain_schedule", schedule},
                     {"certified_pitch", certified}});
  }
  j["controller"] = {{"design_pitch", a.design_pitch},
                     {"payload_accuracy", a.payload_accuracy},
                     {"load_cases", cases},
                     {"stability_margin", a.stability_margin}};
  if (a.integral.enabled) j["controller"]["integral"] = {{"K_i", matrix_json<2, 2>(a.integral.gain)}, {"limit", a.integral.limit}};
  const ErgParameters& e = a.erg;
  j["erg"] = {{"k", e.k}, {"eta", e.eta}, {"zeta", e.zeta}, {"delta", e.delta}, {"governor_period", a.timing.governor_period()},
              {"stall_time", e.stall_time}, {"stall_tolerance", e.stall_tolerance}};
  // The predictive margin only where the site asks for it: a Lyapunov artifact's bytes (and its
  // hash and signature) are what they were before the field existed.
  if (e.margin == SafetyMarginKind::predictive) {
    j["erg"]["margin"] = "predictive";
    j["erg"]["horizon"] = e.horizon;
  }
  const LoopTiming& t = a.timing;
  j["simulation"] = {{"plant_step", t.plant_step}, {"control_every", t.control_every}, {"governor_every", t.governor_every}};
  json boxes = json::array();
  for (const Box& b : a.limits.boxes) boxes.push_back(box_json(b));
  j["limits"] = {{"theta3_min", a.limits.theta3_min}, {"theta3_max", a.limits.theta3_max},
                 {"swing", a.limits.swing_limit},     {"load_radius", a.limits.load_radius},
                 {"ground_z", a.limits.ground_z},     {"boxes", boxes}};
  const DeclaredUncertainty& u = a.uncertainty;
  j["uncertainty"] = {{"wind_mean", u.wind_mean},     {"wind_gust", u.wind_gust},   {"noise_angle", u.noise_angle},
                      {"noise_rate", u.noise_rate},   {"rope_tolerance", u.rope_tolerance}};
  const ConstraintTightening& tt = a.tightening;
  j["tightening"] = {{"swing", tt.swing}, {"pitch", tt.pitch}, {"yaw", tt.yaw}, {"load_radius", tt.load_radius},
                     {"stability_margin", tt.stability_margin}, {"body_clearance", tt.body_clearance}, {"torque_u3", tt.torque_u3}, {"torque_u4", tt.torque_u4}};
  // Written only for a torque-limited site: absent means none.
  if (a.limits.torque_limited()) {
    json torque = json::object();
    for (int i = 0; i < 2; ++i)
      if (std::isfinite(a.limits.torque_max(i))) torque[i == 0 ? "u3" : "u4"] = a.limits.torque_max(i);
    j["limits"]["torque"] = torque;
    j["torque_constraints"] = json::array();
    for (const TorqueConstraint& t : a.torque_constraints)
      j["torque_constraints"].push_back({{"input", t.input == 0 ? "u3" : "u4"}, {"sign", t.sign}, {"limit", t.limit},
                                         {"P", a.integral.enabled ? matrix_json<10, 10>(t.P_augmented) : matrix_json<8, 8>(t.P)},
                                         {"certified_pitch", {t.certified_pitch[0], t.certified_pitch[1]}}});
  }
  j["swing_margin"] = {{"horizontal", a.swing_margin_horizontal}, {"vertical", a.swing_margin_vertical}};
  j["lyapunov"] = {{"decay_rate", a.decay_rate}, {"q_max", a.q_max}};
  write_lyapunov_tables(a, j["lyapunov"]);  // absent without tables: one P each
  j["constraints"] = json::array();
  for (const LinearConstraint& k : a.constraints) j["constraints"].push_back(constraint_json(k, a.integral.enabled));
  j["edges"] = json::array();
  for (const LinearConstraint& k : a.edges) j["edges"].push_back(constraint_json(k, a.integral.enabled));
  j["polygons"] = json::array();
  for (const PolygonConstraint& p : a.polygons)
    j["polygons"].push_back({{"family", to_string(p.family)}, {"obstacles", p.obstacles}, {"yaw_copy", p.yaw_copy}, {"vertices", points_json(p.vertices)}, {"edges", p.edges}});
  j["obstacles"] = json::array();
  for (const ObstacleRecord& o : a.obstacles) {
    json outline = json::array();
    for (const ImageOutlineData& ring : o.outline) {
      json holes = json::array();
      for (const auto& h : ring.holes) holes.push_back(points_json(h));
      outline.push_back({{"outer", points_json(ring.outer)}, {"holes", holes}});
    }
    j["obstacles"].push_back({{"box", box_json(o.box)}, {"inflated", box_json(o.inflated)}, {"outline", outline},
                              {"image_area", o.image_area}, {"polygon_area", o.polygon_area},
                              {"max_excess", o.max_excess}, {"dropped", o.dropped}});
  }
  const CraneBodies& b = a.bodies;
  j["bodies"] = {{"boom_radius", b.boom_radius},       {"boom_clearance", b.boom_clearance},
                 {"hook_block", b.hook_block},         {"hook_radius", b.hook_radius},
                 {"hook_clearance", b.hook_clearance}, {"ballast_radius", b.ballast_radius},
                 {"ballast_clearance", b.ballast_clearance}, {"embedded", a.body_images}};
  j["body_images"] = json::array();
  for (const BodyImageRecord& r : a.body_images_list)
    j["body_images"].push_back({{"family", to_string(r.family)}, {"obstacle", r.obstacle}, {"grown", box_json(r.grown)},
                                {"outline", outline_json(r.outline)}, {"image_area", r.image_area},
                                {"polygon_area", r.polygon_area}, {"max_excess", r.max_excess}});
  return j;
}

}  // namespace

SafetyLimits Artifact::constrained_limits() const {
  SafetyLimits l = limits;
  l.theta3_min += tightening.pitch;
  l.theta3_max -= tightening.pitch;
  l.swing_limit -= tightening.swing;
  l.load_radius += tightening.load_radius;
  l.torque_max -= Vector2(tightening.torque_u3, tightening.torque_u4);  // infinity stays infinity
  return l;
}

namespace {

// governor_period: the file's erg.governor_period, which must agree with the timing (validated).
Artifact from_json(const json& j, double& governor_period) {
  Artifact a;
  a.compiler_version = text(j, "compiler_version", "");
  const json& site = at(j, "site", "");
  a.site_name = text(site, "name", "site");
  a.site_path = text(site, "path", "site");
  a.site_hash = text(site, "content_hash", "site");
  const json& c = at(j, "crane", "");
  CraneParameters& p = a.crane;
  p.boom_mass = number(c, "boom_mass", "crane");
  p.payload_mass = number(c, "payload_mass", "crane");
  p.ballast_mass = number(c, "ballast_mass", "crane");
  p.boom_length = number(c, "boom_length", "crane");
  p.rope_length = number(c, "rope_length", "crane");
  p.ballast_length = number(c, "ballast_length", "crane");
  p.gravity = number(c, "gravity", "crane");
  p.inertia_x = number(c, "inertia_x", "crane");
  p.inertia_y = number(c, "inertia_y", "crane");
  p.inertia_z = number(c, "inertia_z", "crane");
  p.ballast_inertia = number(c, "ballast_inertia", "crane");
  const std::string kinematics = text(j, "design_kinematics", "");
  if (kinematics != "exact" && kinematics != "paper") throw FieldError{"design_kinematics", "must be 'exact' or 'paper'"};
  a.design_kinematics = kinematics == "paper" ? PlantModel::paper : PlantModel::exact;
  const json& ctl = at(j, "controller", "");
  a.design_pitch = number(ctl, "design_pitch", "controller");
  a.payload_accuracy = number(ctl, "payload_accuracy", "controller");
  // Integral action: present only when the site turned it on (docs/formats.md).
  if (ctl.contains("integral")) {
    const json& integral = at(ctl, "integral", "controller");
    a.integral.enabled = true;
    a.integral.gain = matrix<2, 2>(at(integral, "K_i", "controller.integral"), "controller.integral.K_i");
    a.integral.limit = number(integral, "limit", "controller.integral");
  }
  const json& cases = array(ctl, "load_cases", "controller");
  if (cases.empty()) throw FieldError{"controller.load_cases", "must list at least one load case"};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string cp = "controller.load_cases[" + std::to_string(k) + "]";
    LoadCase lc;
    const Vector2 payload = vector<2>(at(cases[k], "payload", cp), cp + ".payload");
    lc.payload = {payload(0), payload(1)};
    lc.gain = matrix<2, 8>(at(cases[k], "K", cp), cp + ".K");
    const json& schedule = array(cases[k], "gain_schedule", cp);
    for (std::size_t i = 0; i < schedule.size(); ++i) {
      const std::string sp = cp + ".gain_schedule[" + std::to_string(i) + "]";
      lc.gain_schedule.theta3.push_back(number(schedule[i], "theta3", sp));
      lc.gain_schedule.gains.push_back(matrix<2, 8>(at(schedule[i], "K", sp), sp + ".K"));
      if (a.integral.enabled) lc.gain_schedule.integral_gains.push_back(matrix<2, 2>(at(schedule[i], "K_i", sp), sp + ".K_i"));
      if (i > 0 && !(lc.gain_schedule.theta3[i] > lc.gain_schedule.theta3[i - 1])) throw FieldError{sp, "theta3 must increase"};
    }
    const json& certified = array(cases[k], "certified_pitch", cp);
    if (certified.empty()) throw FieldError{cp + ".certified_pitch", "must list at least one pitch interval"};
    for (std::size_t i = 0; i < certified.size(); ++i) {
      const std::string ip = cp + ".certified_pitch[" + std::to_string(i) + "]";
      if (!certified[i].is_array() || certified[i].size() != 2 || !certified[i][0].is_number() || !certified[i][1].is_number())
        throw FieldError{ip, "must be [lo, hi] in rad"};
      const double lo = certified[i][0].get<double>(), hi = certified[i][1].get<double>();
      if (!(lo <= hi) || (i > 0 && !(lo > lc.certified_pitch.back()[1])))
        throw FieldError{ip, "intervals must be increasing and disjoint"};
      lc.certified_pitch.push_back({lo, hi});
    }
    a.load_cases.push_back(std::move(lc));
  }
  a.stability_margin = number(ctl, "stability_margin", "controller");
  const json& e = at(j, "erg", "");
  a.erg.k = number(e, "k", "erg");
  a.erg.eta = number(e, "eta", "erg");
  a.erg.zeta = number(e, "zeta", "erg");
  a.erg.delta = number(e, "delta", "erg");
  governor_period = number(e, "governor_period", "erg");
  a.erg.stall_time = number(e, "stall_time", "erg");
  a.erg.stall_tolerance = number(e, "stall_tolerance", "erg");
  if (e.contains("margin")) {
    const std::string kind = text(e, "margin", "erg");
    if (kind != "lyapunov" && kind != "predictive") throw FieldError{"erg.margin", "must be 'lyapunov' or 'predictive', got '" + kind + "'"};
    a.erg.margin = kind == "predictive" ? SafetyMarginKind::predictive : SafetyMarginKind::lyapunov;
  }
  if (a.erg.margin == SafetyMarginKind::predictive) a.erg.horizon = number(e, "horizon", "erg");
  const json& s = at(j, "simulation", "");
  a.timing.plant_step = number(s, "plant_step", "simulation");
  a.timing.control_every = whole(s, "control_every", "simulation", 1, ranges::kMaxStepsPerPeriod);
  a.timing.governor_every = whole(s, "governor_every", "simulation", 1, ranges::kMaxStepsPerPeriod);
  const json& l = at(j, "limits", "");
  a.limits.theta3_min = number(l, "theta3_min", "limits");
  a.limits.theta3_max = number(l, "theta3_max", "limits");
  a.limits.swing_limit = number(l, "swing", "limits");
  a.limits.load_radius = number(l, "load_radius", "limits");
  a.limits.ground_z = number(l, "ground_z", "limits");
  if (l.contains("torque")) {
    const json& torque = at(l, "torque", "limits");
    if (!torque.is_object() || torque.empty()) throw FieldError{"limits.torque", "must be {u3: N m, u4: N m} with at least one"};
    for (const auto& [key, value] : torque.items()) {
      if (key != "u3" && key != "u4") throw FieldError{"limits.torque." + key, "unknown input (u3 or u4)"};
      a.limits.torque_max(key == "u3" ? 0 : 1) = number(torque, key, "limits.torque");
    }
  }
  const json& boxes = array(l, "boxes", "limits");
  for (std::size_t i = 0; i < boxes.size(); ++i) a.limits.boxes.push_back(box(boxes[i], "limits.boxes[" + std::to_string(i) + "]"));
  const json& u = at(j, "uncertainty", "");
  a.uncertainty.wind_mean = number(u, "wind_mean", "uncertainty");
  a.uncertainty.wind_gust = number(u, "wind_gust", "uncertainty");
  a.uncertainty.noise_angle = number(u, "noise_angle", "uncertainty");
  a.uncertainty.noise_rate = number(u, "noise_rate", "uncertainty");
  a.uncertainty.rope_tolerance = number(u, "rope_tolerance", "uncertainty");
  const json& tt = at(j, "tightening", "");
  a.tightening.swing = number(tt, "swing", "tightening");
  a.tightening.pitch = number(tt, "pitch", "tightening");
  a.tightening.yaw = number(tt, "yaw", "tightening");
  a.tightening.load_radius = number(tt, "load_radius", "tightening");
  a.tightening.stability_margin = number(tt, "stability_margin", "tightening");
  a.tightening.body_clearance = number(tt, "body_clearance", "tightening");
  a.tightening.torque_u3 = number(tt, "torque_u3", "tightening");
  a.tightening.torque_u4 = number(tt, "torque_u4", "tightening");
  const json& margin = at(j, "swing_margin", "");
  a.swing_margin_horizontal = number(margin, "horizontal", "swing_margin");
  a.swing_margin_vertical = number(margin, "vertical", "swing_margin");
  const json& lyapunov = at(j, "lyapunov", "");
  a.decay_rate = number(lyapunov, "decay_rate", "lyapunov");
  a.q_max = number(lyapunov, "q_max", "lyapunov");
  read_lyapunov_tables(lyapunov, a);
  const json& constraints = array(j, "constraints", "");
  for (std::size_t i = 0; i < constraints.size(); ++i)
    a.constraints.push_back(constraint(constraints[i], "constraints[" + std::to_string(i) + "]", a.integral.enabled));
  const json& edges = array(j, "edges", "");
  for (std::size_t i = 0; i < edges.size(); ++i) a.edges.push_back(constraint(edges[i], "edges[" + std::to_string(i) + "]", a.integral.enabled));
  const json& polygons = array(j, "polygons", "");
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const std::string pp = "polygons[" + std::to_string(i) + "]";
    PolygonConstraint poly;
    if (!parse_image_family(text(polygons[i], "family", pp), poly.family))
      throw FieldError{pp + ".family", "must be load, boom, hook_block or ballast_arm"};
    const json& names = array(polygons[i], "obstacles", pp);
    for (const json& n : names) {
      if (!n.is_string()) throw FieldError{pp + ".obstacles", "must be strings"};
      poly.obstacles.push_back(n.get<std::string>());
    }
    poly.yaw_copy = whole(polygons[i], "yaw_copy", pp, -1e6, 1e6);
    poly.vertices = points(at(polygons[i], "vertices", pp), pp + ".vertices");
    for (const json& k : array(polygons[i], "edges", pp)) {
      if (!k.is_number_integer() || k.get<long>() < 0 || k.get<std::size_t>() >= a.edges.size())
        throw FieldError{pp + ".edges", "must index the edges list"};
      poly.edges.push_back(k.get<int>());
    }
    if (poly.edges.size() < 3) throw FieldError{pp + ".edges", "a polygon needs at least 3 edges"};
    a.polygons.push_back(std::move(poly));
  }
  if (j.contains("torque_constraints")) {
    const json& torque = array(j, "torque_constraints", "");
    for (std::size_t i = 0; i < torque.size(); ++i) {
      const std::string tp = "torque_constraints[" + std::to_string(i) + "]";
      TorqueConstraint t;
      const std::string input = text(torque[i], "input", tp);
      if (input != "u3" && input != "u4") throw FieldError{tp + ".input", "must be u3 or u4"};
      t.input = input == "u3" ? 0 : 1;
      t.sign = number(torque[i], "sign", tp);
      t.limit = number(torque[i], "limit", tp);
      // With integral action P is the 10 x 10 of the augmented error (x - x_v, xi).
      bool symmetric = true;
      if (a.integral.enabled) {
        t.P_augmented = matrix<10, 10>(at(torque[i], "P", tp), tp + ".P");
        symmetric = (t.P_augmented - t.P_augmented.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * t.P_augmented.cwiseAbs().maxCoeff();
      } else {
        t.P = matrix<8, 8>(at(torque[i], "P", tp), tp + ".P");
        symmetric = (t.P - t.P.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * t.P.cwiseAbs().maxCoeff();
      }
      if (!symmetric) throw FieldError{tp + ".P", "must be symmetric"};
      const Vector2 range = vector<2>(at(torque[i], "certified_pitch", tp), tp + ".certified_pitch");
      t.certified_pitch = {range(0), range(1)};
      a.torque_constraints.push_back(t);
    }
  }
  const json& obstacles = array(j, "obstacles", "");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const std::string op = "obstacles[" + std::to_string(i) + "]";
    ObstacleRecord o;
    o.box = box(at(obstacles[i], "box", op), op + ".box");
    o.inflated = box(at(obstacles[i], "inflated", op), op + ".inflated");
    for (const json& ring : array(obstacles[i], "outline", op)) {
      ImageOutlineData d;
      d.outer = points(at(ring, "outer", op + ".outline"), op + ".outline.outer");
      for (const json& h : array(ring, "holes", op + ".outline")) d.holes.push_back(points(h, op + ".outline.holes"));
      o.outline.push_back(std::move(d));
    }
    o.image_area = number(obstacles[i], "image_area", op);
    o.polygon_area = number(obstacles[i], "polygon_area", op);
    o.max_excess = number(obstacles[i], "max_excess", op);
    const json& dropped = at(obstacles[i], "dropped", op);
    if (!dropped.is_boolean()) throw FieldError{op + ".dropped", "must be true or false"};
    o.dropped = dropped.get<bool>();
    a.obstacles.push_back(std::move(o));
  }
  const json& bodies = at(j, "bodies", "");
  for (const char* key : {"boom_radius", "boom_clearance", "hook_radius", "hook_clearance", "ballast_radius", "ballast_clearance"})
    if (number(bodies, key, "bodies") < 0.0) throw FieldError{std::string("bodies.") + key, "must not be negative"};
  a.bodies.boom_radius = number(bodies, "boom_radius", "bodies");
  a.bodies.boom_clearance = number(bodies, "boom_clearance", "bodies");
  a.bodies.hook_block = boolean(bodies, "hook_block", "bodies");
  a.bodies.hook_radius = number(bodies, "hook_radius", "bodies");
  a.bodies.hook_clearance = number(bodies, "hook_clearance", "bodies");
  a.bodies.ballast_radius = number(bodies, "ballast_radius", "bodies");
  a.bodies.ballast_clearance = number(bodies, "ballast_clearance", "bodies");
  a.body_images = boolean(bodies, "embedded", "bodies");
  const json& body_images = array(j, "body_images", "");
  for (std::size_t i = 0; i < body_images.size(); ++i) {
    const std::string bp = "body_images[" + std::to_string(i) + "]";
    BodyImageRecord r;
    if (!parse_image_family(text(body_images[i], "family", bp), r.family) || r.family == ImageFamily::load)
      throw FieldError{bp + ".family", "must be boom, hook_block or ballast_arm"};
    r.obstacle = text(body_images[i], "obstacle", bp);
    r.grown = box(at(body_images[i], "grown", bp), bp + ".grown");
    r.outline = outline(body_images[i], "outline", bp);
    r.image_area = number(body_images[i], "image_area", bp);
    r.polygon_area = number(body_images[i], "polygon_area", bp);
    r.max_excess = number(body_images[i], "max_excess", bp);
    a.body_images_list.push_back(std::move(r));
  }
  return a;
}

// A signature, when present, is well formed; with a trusted key it must be present and verify
// over the payload with that key (never with the key the file names).
bool check_signature(const json& signature, const std::string& payload, const PublicKey* trusted_key, const std::string& path,
                     std::string& error) {
  Signature value{};
  PublicKey named{};
  if (!signature.is_null()) {
    const bool well_formed = signature.is_object() && signature.size() == 3 && signature.value("algorithm", json()) == "ed25519" &&
                             signature.value("public_key", json()).is_string() && signature.value("value", json()).is_string() &&
                             from_hex(signature["public_key"].get<std::string>(), named.data(), named.size()) &&
                             from_hex(signature["value"].get<std::string>(), value.data(), value.size());
    if (!well_formed) {
      error = path + ": signature: must be {algorithm: ed25519, public_key: 64 hex digits, value: 128 hex digits}";
      return false;
    }
  }
  if (trusted_key == nullptr) return true;
  const std::string trusted_hex = to_hex(trusted_key->data(), trusted_key->size());
  if (signature.is_null()) {
    error = path + ": signature: missing: the artifact is unsigned and a trusted key (" + trusted_hex.substr(0, 16) + "...) is required";
    return false;
  }
  if (named != *trusted_key) {
    error = path + ": signature: made with key " + to_hex(named.data(), named.size()).substr(0, 16) + "..., not with the trusted key " +
            trusted_hex.substr(0, 16) + "...";
    return false;
  }
  if (!verify_signature(payload, value, *trusted_key)) {
    error = path + ": signature: does not verify with the trusted key: the artifact was changed after it was signed";
    return false;
  }
  return true;
}

}  // namespace

std::string serialize_artifact(const Artifact& artifact, const nlohmann::json& other_sections, const SecretKey* signing_key) {
  json j = to_json(artifact);
  // Sections the runtime does not read join the payload (an object section the runtime writes too,
  // "simulation", gains their keys), under the same hash and signature.
  for (const auto& [key, value] : other_sections.items()) {
    if (j.contains(key) && j[key].is_object() && value.is_object()) j[key].update(value);
    else j[key] = value;
  }
  // The payload: the compact dump of every key but payload_hash and signature. The integrity
  // hash covers it, so a corrupted number is caught, not just bad JSON; the signature covers the
  // same bytes, so an edit needs the secret key, not ten lines of code.
  const std::string payload = j.dump();
  if (signing_key != nullptr) {
    const Signature signature = sign_message(payload, *signing_key);
    j["signature"] = {{"algorithm", "ed25519"},
                      {"public_key", to_hex(signing_key->data() + 32, 32)},  // libsodium: seed, then public key
                      {"value", to_hex(signature.data(), signature.size())}};
  }
  j["payload_hash"] = content_hash(payload);
  return j.dump(1) + "\n";
}

bool parse_artifact(const std::string& text_in, const std::string& path, Artifact& out, std::string& error,
                    const PublicKey* trusted_key) {
  // An artifact nests a few levels; a hostile file can nest 10^5 (found by fuzz_artifact_loader),
  // and the hash below serialises recursively: refuse deep documents while parsing.
  constexpr int kMaxDepth = 64;
  bool too_deep = false;
  const json::parser_callback_t depth_check = [&too_deep](int depth, json::parse_event_t, json&) {
    if (depth > kMaxDepth) too_deep = true;
    return depth <= kMaxDepth;
  };
  json j = json::parse(text_in, depth_check, /*allow_exceptions=*/false);
  if (too_deep) {
    error = path + ": not a valid artifact: nested deeper than " + std::to_string(kMaxDepth) + " levels";
    return false;
  }
  if (j.is_discarded()) {
    error = path + ": not a valid artifact: the JSON is malformed or truncated";
    return false;
  }
  try {
    if (!j.is_object() || !j.contains("format") || j["format"] != kFormat) {
      error = path + ": format: not a boomgov artifact (expected \"format\": \"" + kFormat + "\")";
      return false;
    }
    if (!j.contains("schema_version") || !j["schema_version"].is_number_integer()) {
      error = path + ": schema_version: missing or not an integer";
      return false;
    }
    const int version = j["schema_version"].get<int>();
    if (version != kArtifactSchemaVersion) {
      error = path + ": schema_version: " + std::to_string(version) +
              (version > kArtifactSchemaVersion ? " is newer than this runtime supports (" : " is older than this runtime supports (") +
              std::to_string(kArtifactSchemaVersion) + "): recompile the site with this boomgov";
      return false;
    }
    if (!j.contains("payload_hash") || !j["payload_hash"].is_string()) {
      error = path + ": payload_hash: missing";
      return false;
    }
    const std::string stored = j["payload_hash"].get<std::string>();
    j.erase("payload_hash");
    const json signature = j.contains("signature") ? j["signature"] : json();
    j.erase("signature");
    const std::string payload = j.dump();
    if (content_hash(payload) != stored) {
      error = path + ": payload_hash: does not match the content: the artifact is corrupt or was edited";
      return false;
    }
    if (!check_signature(signature, payload, trusted_key, path, error)) return false;
    double governor_period = 0.0;
    Artifact parsed = from_json(j, governor_period);
    parsed.schema_version = version;
    if (const auto problem = validate_artifact(parsed, governor_period)) {
      error = path + ": " + problem->field + ": " + problem->problem;
      return false;
    }
    out = std::move(parsed);  // `out` is left as it was on any refusal
  } catch (const FieldError& e) {
    error = path + ": " + e.field + ": " + e.problem;
    return false;
  } catch (const std::exception& e) {
    error = path + ": not a valid artifact: " + e.what();
    return false;
  }
  return true;
}

bool load_artifact(const std::string& path, Artifact& out, std::string& error, const PublicKey* trusted_key) {
  std::string text;
  if (!read_regular_file(path, "artifact", kMaxArtifactBytes, text, error)) return false;
  return parse_artifact(text, path, out, error, trusted_key);
}

}  // namespace boomgov
