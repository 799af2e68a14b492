#include "boomgov/compiler/site_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <algorithm>
#include <initializer_list>
#include <string_view>
#include <sstream>
#include <filesystem>

#include "boomgov/compiler/octree.hpp"
#include "boomgov/compiler/tangent_embedding.hpp"
#include "boomgov/runtime/content_hash.hpp"
#include "boomgov/runtime/parameter_ranges.hpp"
#include "boomgov/runtime/predictive_margin.hpp"
#include "boomgov/runtime/units.hpp"
#include "boomgov/runtime/files.hpp"

namespace boomgov {
namespace {

enum class Unit { length, angle, plain };

// Where we are in the file, for messages.
struct Context {
  std::string file;
};

[[noreturn]] void fail(const Context& ctx, const YAML::Node& at, const std::string& field, const std::string& problem) {
  std::ostringstream out;
  out << ctx.file;
  if (at.IsDefined() && at.Mark().line >= 0) out << ':' << at.Mark().line + 1;
  out << ": " << field << ": " << problem;
  throw InputError(out.str());
}

// A YAML mapping whose keys must all be known: an unknown key (a misspelt one) is refused
// before anything is read, so it is reported rather than the required field it hides.
class Mapping {
 public:
  Mapping(const Context& ctx, const YAML::Node& node, std::string path, std::initializer_list<std::string_view> allowed)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) fail(ctx, node, path_.empty() ? "(top level)" : path_, "must be a mapping of fields");
    std::vector<std::string> seen;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) fail(ctx_, kv.first, field(key), "unknown field");
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) fail(ctx_, kv.first, field(key), "given twice");
      seen.push_back(key);
    }
  }
  bool has(const std::string& key) {
    return node_[key].IsDefined() && !node_[key].IsNull();
  }
  YAML::Node get(const std::string& key) {
    return node_[key];
  }
  YAML::Node required(const std::string& key) {
    if (!has(key)) fail(ctx_, node_, field(key), "missing (required)");
    return node_[key];
  }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + '.' + key; }
  const Context& context() const { return ctx_; }

 private:
  const Context& ctx_;
  YAML::Node node_;
  std::string path_;
};

// A number, finite; angles may be written "59 deg" or "1.03 rad" (a bare number is radians).
double number(const Context& ctx, const YAML::Node& node, const std::string& field, Unit unit) {
  if (!node.IsScalar()) fail(ctx, node, field, "must be a number");
  std::string text = node.Scalar();
  double scale = 1.0;
  auto strip_suffix = [&text](const std::string& suffix) {
    if (text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0) {
      text.erase(text.size() - suffix.size());
      while (!text.empty() && text.back() == ' ') text.pop_back();
      return true;
    }
    return false;
  };
  for (const char* special : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "-.inf", "-.Inf", "-.INF", "+.inf"})
    if (text == special) fail(ctx, node, field, "must be finite, got '" + node.Scalar() + "'");
  if (unit == Unit::angle) {
    if (strip_suffix("deg")) scale = std::numbers::pi / 180.0;
    else strip_suffix("rad");
  }
  if (text.find_first_of("xX") != std::string::npos) fail(ctx, node, field, "must be a decimal number, got '" + node.Scalar() + "'");
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  while (used < text.size() && text[used] == ' ') ++used;
  if (used == 0 || used != text.size()) {
    fail(ctx, node, field, unit == Unit::angle ? "must be an angle (a number in rad, or 'N deg'), got '" + node.Scalar() + "'"
                                               : "must be a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) fail(ctx, node, field, "must be finite, got '" + node.Scalar() + "'");
  return value * scale;
}

double field_number(Mapping& m, const std::string& key, Unit unit, double fallback) {
  return m.has(key) ? number(m.context(), m.get(key), m.field(key), unit) : fallback;
}
double positive(Mapping& m, const std::string& key, Unit unit, double fallback, bool required = false) {
  if (required) m.required(key);
  const double v = field_number(m, key, unit, fallback);
  if (!(v > 0.0)) fail(m.context(), m.get(key), m.field(key), "must be positive, got " + std::to_string(v));
  return v;
}
double nonnegative(Mapping& m, const std::string& key, Unit unit, double fallback) {
  const double v = field_number(m, key, unit, fallback);
  if (v < 0.0) fail(m.context(), m.get(key), m.field(key), "must not be negative, got " + std::to_string(v));
  return v;
}

// A number in [lo, hi] (physical plausibility: a value outside breaks the model's numerics
// further down, e.g. the LQR design, which should not be blamed for it).
double within(Mapping& m, const std::string& key, Unit unit, double fallback, double lo, double hi, const char* unit_name,
              bool required = false) {
  if (required) m.required(key);
  const double v = field_number(m, key, unit, fallback);
  if (lo > 0.0 && !(v > 0.0)) fail(m.context(), m.get(key), m.field(key), "must be positive, got " + std::to_string(v));
  if (lo == 0.0 && v < 0.0) fail(m.context(), m.get(key), m.field(key), "must not be negative, got " + std::to_string(v));
  if (!(v >= lo && v <= hi)) {
    char text[160];
    std::snprintf(text, sizeof text, "must lie in [%g, %g] %s, got %g", lo, hi, unit_name, v);
    fail(m.context(), m.get(key), m.field(key), text);
  }
  return v;
}

bool flag(const Context& ctx, const YAML::Node& node, const std::string& field) {
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  if (text == "true") return true;
  if (text == "false") return false;
  fail(ctx, node, field, "must be true or false");
}

std::string text_field(const Context& ctx, const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) fail(ctx, node, field, "must be a string");
  return node.Scalar();
}

std::vector<double> numbers(const Context& ctx, const YAML::Node& node, const std::string& field, Unit unit,
                            std::size_t count) {
  if (!node.IsSequence() || node.size() != count)
    fail(ctx, node, field, "must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(number(ctx, node[i], field + "[" + std::to_string(i) + "]", unit));
  return out;
}

std::pair<double, double> range(Mapping& m, const std::string& key, Unit unit, std::pair<double, double> fallback) {
  if (!m.has(key)) return fallback;
  const auto v = numbers(m.context(), m.get(key), m.field(key), unit, 2);
  if (!(v[1] > v[0])) fail(m.context(), m.get(key), m.field(key), "must be [min, max] with min < max");
  return {v[0], v[1]};
}

CraneParameters read_crane(Mapping& m) {
  CraneParameters c;
  // Positive where the model divides by it; ranges wide enough for any boom crane.
  c.boom_mass = within(m, "boom_mass", Unit::plain, 0, 1e-6, 1e7, "kg", true);
  c.payload_mass = within(m, "payload_mass", Unit::plain, 0, 1e-6, 1e7, "kg", true);
  c.ballast_mass = within(m, "ballast_mass", Unit::plain, c.ballast_mass, 0, 1e7, "kg");
  c.boom_length = within(m, "boom_length", Unit::length, 0, 1e-3, 1e3, "m", true);
  c.rope_length = within(m, "rope_length", Unit::length, 0, 1e-3, 1e3, "m", true);
  c.ballast_length = within(m, "ballast_length", Unit::length, c.ballast_length, 0, 1e3, "m");
  c.gravity = within(m, "gravity", Unit::plain, c.gravity, 0.1, 100, "m/s^2");
  c.inertia_x = within(m, "inertia_x", Unit::plain, c.inertia_x, 0, 1e12, "kg m^2");
  c.inertia_y = within(m, "inertia_y", Unit::plain, c.inertia_y, 1e-9, 1e12, "kg m^2");
  c.inertia_z = within(m, "inertia_z", Unit::plain, c.inertia_z, 0, 1e12, "kg m^2");
  c.ballast_inertia = within(m, "ballast_inertia", Unit::plain, c.ballast_inertia, 0, 1e12, "kg m^2");
  return c;
}

// crane.payload_range [lo, hi] kg around crane.payload_mass, and the load cell's accuracy.
PayloadRange read_payload(Mapping& m, double nominal) {
  PayloadRange p{nominal, nominal, 0.0, false};
  if (m.has("payload_range")) {
    const auto v = numbers(m.context(), m.get("payload_range"), m.field("payload_range"), Unit::plain, 2);
    if (!(v[0] > 0.0 && v[1] >= v[0] && v[1] <= 1e7))
      fail(m.context(), m.get("payload_range"), m.field("payload_range"), "must be [lo, hi] kg with 0 < lo <= hi <= 1e7");
    if (!(nominal >= v[0] && nominal <= v[1]))
      fail(m.context(), m.get("payload_range"), m.field("payload_range"), "must contain crane.payload_mass (the nominal payload)");
    p = {v[0], v[1], 0.05, true};
  }
  p.accuracy = within(m, "payload_accuracy", Unit::plain, p.accuracy, 0.0, 0.5, "(a fraction: 0.05 for +-5 %)");
  return p;
}

PlantModel read_kinematics(const Context& ctx, const YAML::Node& node, const std::string& field) {
  const std::string s = node.IsScalar() ? node.Scalar() : "";
  if (s == "exact") return PlantModel::exact;
  if (s == "paper") return PlantModel::paper;
  fail(ctx, node, field, "must be 'exact' or 'paper'");
}

ControllerDesign read_controller(Mapping m) {
  ControllerDesign d;
  d.design_pitch = field_number(m, "design_pitch", Unit::angle, d.design_pitch);
  if (m.has("weights")) {
    Mapping w(m.context(), m.get("weights"), m.field("weights"), {"state", "input"});
    if (w.has("state")) {
      const auto v = numbers(m.context(), w.get("state"), w.field("state"), Unit::plain, 8);
      for (int i = 0; i < 8; ++i) {
        if (!(v[static_cast<std::size_t>(i)] > 0)) fail(m.context(), w.get("state"), w.field("state"), "weights must be positive");
        d.weights.state(i) = v[static_cast<std::size_t>(i)];
      }
    }
    if (w.has("input")) {
      const auto v = numbers(m.context(), w.get("input"), w.field("input"), Unit::plain, 2);
      for (int i = 0; i < 2; ++i) {
        if (!(v[static_cast<std::size_t>(i)] > 0)) fail(m.context(), w.get("input"), w.field("input"), "weights must be positive");
        d.weights.input(i) = v[static_cast<std::size_t>(i)];
      }
    }
  }
  if (m.has("gain")) {
    const YAML::Node g = m.get("gain");
    if (!g.IsSequence() || g.size() != 2) fail(m.context(), g, m.field("gain"), "must be two rows of 8 numbers (K, 2 x 8)");
    Matrix28 K;
    for (int r = 0; r < 2; ++r) {
      const auto row = numbers(m.context(), g[static_cast<std::size_t>(r)], m.field("gain") + "[" + std::to_string(r) + "]", Unit::plain, 8);
      for (int c = 0; c < 8; ++c) K(r, c) = row[static_cast<std::size_t>(c)];
    }
    d.gain = K;
  }
  if (m.has("gain_schedule")) {
    Mapping s(m.context(), m.get("gain_schedule"), m.field("gain_schedule"), {"enabled", "points", "exclusion"});
    if (s.has("enabled")) d.gain_schedule = flag(m.context(), s.get("enabled"), s.field("enabled"));
    if (s.has("points")) {
      const double points = number(m.context(), s.get("points"), s.field("points"), Unit::plain);
      if (points != std::floor(points) || points < ranges::kSchedulePointsMin || points > ranges::kSchedulePointsMax)
        fail(m.context(), s.get("points"), s.field("points"),
             "must be a whole number between " + std::to_string(ranges::kSchedulePointsMin) + " and " + std::to_string(ranges::kSchedulePointsMax));
      d.schedule_points = static_cast<int>(points);
    }
    d.schedule_exclusion = nonnegative(s, "exclusion", Unit::angle, d.schedule_exclusion);
    if (d.gain_schedule.value_or(false) && d.gain)
      fail(m.context(), m.get("gain"), m.field("gain"), "a fixed gain and gain_schedule.enabled exclude each other");
  }
  if (m.has("integral")) {
    Mapping i(m.context(), m.get("integral"), m.field("integral"), {"enabled", "weights", "limit"});
    const bool enabled = i.has("enabled") && flag(m.context(), i.get("enabled"), i.field("enabled"));
    Vector2 weights = kDefaultIntegralWeights;
    if (i.has("weights")) {
      const auto v = numbers(m.context(), i.get("weights"), i.field("weights"), Unit::plain, 2);
      for (int k = 0; k < 2; ++k) {
        if (!(v[static_cast<std::size_t>(k)] > 0)) fail(m.context(), i.get("weights"), i.field("weights"), "weights must be positive");
        weights(k) = v[static_cast<std::size_t>(k)];
      }
    }
    if (i.has("limit")) {
      d.integral_limit = number(m.context(), i.get("limit"), i.field("limit"), Unit::plain);
      if (!(d.integral_limit > 0.0)) fail(m.context(), i.get("limit"), i.field("limit"), "must be positive [rad s]");
    }
    if (enabled && d.gain)
      fail(m.context(), m.get("gain"), m.field("gain"), "a fixed gain has no integral gain: remove it to let the compiler design K and K_i (controller.integral)");
    if (enabled) d.weights.integral = weights;
  }
  return d;
}

SiteLimits read_limits(Mapping m) {
  SiteLimits l;
  std::tie(l.pitch_min, l.pitch_max) = range(m, "pitch", Unit::angle, {l.pitch_min, l.pitch_max});
  if (l.pitch_min <= ranges::kPitchMin || l.pitch_max >= ranges::kPitchMax)
    fail(m.context(), m.get("pitch"), m.field("pitch"), "must lie inside (0, pi): the boom points up");
  l.swing = positive(m, "swing", Unit::angle, l.swing);
  if (l.swing >= ranges::kSwingMax) fail(m.context(), m.get("swing"), m.field("swing"), "must be below 0.5 rad (the model is a small-swing one)");
  if (m.has("yaw")) {
    const auto [lo, hi] = range(m, "yaw", Unit::angle, {0, 0});
    l.yaw_min = lo;
    l.yaw_max = hi;
  }
  if (m.has("torque")) {
    Mapping t(m.context(), m.get("torque"), m.field("torque"), {"u3", "u4"});
    if (t.has("u3")) l.torque_u3 = positive(t, "u3", Unit::plain, 0);
    if (t.has("u4")) l.torque_u4 = positive(t, "u4", Unit::plain, 0);
  }
  return l;
}

// uncertainty: {wind: {mean, gust} [N], noise: {angle, rate} [rad, rad/s; 'deg' allowed],
// rope_tolerance: a fraction of the rope length}.
DeclaredUncertainty read_uncertainty(Mapping m) {
  DeclaredUncertainty u;
  if (m.has("wind")) {
    Mapping w(m.context(), m.get("wind"), m.field("wind"), {"mean", "gust"});
    u.wind_mean = within(w, "mean", Unit::plain, 0.0, 0.0, 1e6, "N");
    u.wind_gust = within(w, "gust", Unit::plain, 0.0, 0.0, 1e6, "N");
  }
  if (m.has("noise")) {
    Mapping n(m.context(), m.get("noise"), m.field("noise"), {"angle", "rate"});
    u.noise_angle = within(n, "angle", Unit::angle, 0.0, 0.0, 0.1, "rad");
    u.noise_rate = within(n, "rate", Unit::angle, 0.0, 0.0, 10.0, "rad/s");
  }
  u.rope_tolerance = within(m, "rope_tolerance", Unit::plain, 0.0, 0.0, 0.5, "(a fraction of crane.rope_length)");
  return u;
}

Box read_box(const Context& ctx, const YAML::Node& node, const std::string& field) {
  Mapping m(ctx, node, field, {"name", "min", "max", "yaw"});
  Box b;
  const YAML::Node name = m.required("name");
  b.name = name.IsScalar() ? name.Scalar() : "";
  if (b.name.empty()) fail(ctx, name, m.field("name"), "must be a non-empty string");
  const auto lo = numbers(ctx, m.required("min"), m.field("min"), Unit::length, 3);
  const auto hi = numbers(ctx, m.required("max"), m.field("max"), Unit::length, 3);
  for (int i = 0; i < 3; ++i) {
    b.min(i) = lo[static_cast<std::size_t>(i)];
    b.max(i) = hi[static_cast<std::size_t>(i)];
    if (!(b.max(i) > b.min(i)))
      fail(ctx, m.get("max"), m.field("max"), std::string("must exceed min in ") + "xyz"[i] + " (zero-size or inverted box)");
  }
  b.yaw = field_number(m, "yaw", Unit::angle, 0.0);
  return b;
}

// One swing period of the load on the site's rope, 2 pi sqrt(l / g) [s] (2.01 s for 1 m).
double swing_period(const CraneParameters& crane) { return 2.0 * std::numbers::pi * std::sqrt(crane.rope_length / crane.gravity); }

// governor_period: erg.governor_period [s], which becomes the timing's governor_every.
// crane: for the predictive margin's default horizon, one swing period of the site's rope.
ErgParameters read_erg(Mapping m, double& governor_period, const CraneParameters& crane) {
  ErgParameters e;
  e.horizon = swing_period(crane);
  e.k = positive(m, "k", Unit::plain, e.k);
  if (!(e.k <= ranges::kErgGainMax))
    fail(m.context(), m.get("k"), m.field("k"),
         "must be at most " + number_text(ranges::kErgGainMax) + " (safety is shown up to there: docs/erg.md, \"Parameters\")");
  e.eta = positive(m, "eta", Unit::angle, e.eta);
  e.zeta = positive(m, "zeta", Unit::angle, e.zeta);
  e.delta = positive(m, "delta", Unit::angle, e.delta);
  if (!(e.zeta > e.delta)) fail(m.context(), m.get("zeta"), m.field("zeta"), "must exceed delta");
  governor_period = positive(m, "governor_period", Unit::plain, governor_period);
  e.stall_time = positive(m, "stall_time", Unit::plain, e.stall_time);
  e.stall_tolerance = positive(m, "stall_tolerance", Unit::angle, e.stall_tolerance);
  if (m.has("margin")) {
    const YAML::Node node = m.get("margin");
    const std::string kind = node.IsScalar() ? node.Scalar() : "";
    if (kind == "predictive") e.margin = SafetyMarginKind::predictive;
    else if (kind != "lyapunov") fail(m.context(), node, m.field("margin"), "must be 'lyapunov' or 'predictive', got '" + kind + "'");
  }
  e.horizon = positive(m, "horizon", Unit::plain, e.horizon);
  return e;
}

CompilerSettings read_compiler(Mapping m) {
  CompilerSettings c;
  c.tolerance = positive(m, "tolerance", Unit::angle, c.tolerance);
  c.decay_rate = nonnegative(m, "decay_rate", Unit::plain, c.decay_rate);
  c.q_max = positive(m, "q_max", Unit::plain, c.q_max);
  c.stability_margin = positive(m, "stability_margin", Unit::plain, c.stability_margin);
  // The certificate is evaluated on a 0.05 deg grid (loop_certificate.cpp): a margin this small
  // narrows the gap at 90 deg, where no gain can damp the radial swing, below the grid, and 90 deg
  // itself would pass as certified.
  if (c.stability_margin < 0.005)
    fail(m.context(), m.get("stability_margin"), m.field("stability_margin"), "must be at least 0.005 1/s");
  std::tie(c.yaw_span_min, c.yaw_span_max) = range(m, "yaw_span", Unit::angle, {c.yaw_span_min, c.yaw_span_max});
  if (m.has("body_images")) {
    const YAML::Node v = m.get("body_images");
    bool on = true;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, on)) fail(m.context(), v, m.field("body_images"), "must be true or false");
    c.body_images = on;
  }
  if (m.has("lyapunov")) {
    const YAML::Node v = m.get("lyapunov");
    const std::string kind = v.IsScalar() ? v.Scalar() : "";
    if (kind != "pitch_table" && kind != "design_pitch")
      fail(m.context(), v, m.field("lyapunov"), "must be 'pitch_table' or 'design_pitch', got '" + kind + "'");
    c.pitch_table = kind == "pitch_table";
  }
  // Sizes: the embedding has (span / column width) columns of cells per obstacle.
  constexpr double kMaxTurns = 4.0, kMaxColumns = 2e5;
  if (std::max(-c.yaw_span_min, c.yaw_span_max) > kMaxTurns * 2.0 * std::numbers::pi)
    fail(m.context(), m.get("yaw_span"), m.field("yaw_span"), "must lie within [-1440, 1440] deg (four turns each way)");
  const double columns = (c.yaw_span_max - c.yaw_span_min) / embedding_column_width(c.tolerance);
  if (!(columns <= kMaxColumns)) {
    char text[200];
    std::snprintf(text, sizeof text, "%g rad over a yaw span of %.4g rad asks for %.3g image columns (at most %.0f)", c.tolerance,
                  c.yaw_span_max - c.yaw_span_min, columns, kMaxColumns);
    fail(m.context(), m.get("tolerance"), m.field("tolerance"), text);
  }
  return c;
}

// boom: {radius, clearance, hook_block: {radius, clearance}, ballast_arm: {radius, clearance}}
CraneBodies read_bodies(const Context& ctx, Mapping m) {
  CraneBodies b;
  b.boom_radius = nonnegative(m, "radius", Unit::length, 0.0);
  b.boom_clearance = nonnegative(m, "clearance", Unit::length, 0.0);
  b.ballast_radius = b.boom_radius;
  b.ballast_clearance = b.boom_clearance;
  if (m.has("hook_block")) {
    Mapping h(ctx, m.get("hook_block"), m.field("hook_block"), {"radius", "clearance"});
    b.hook_block = true;
    b.hook_radius = positive(h, "radius", Unit::length, 0.0, true);
    b.hook_clearance = nonnegative(h, "clearance", Unit::length, 0.0);
  }
  if (m.has("ballast_arm")) {
    Mapping a(ctx, m.get("ballast_arm"), m.field("ballast_arm"), {"radius", "clearance"});
    b.ballast_radius = nonnegative(a, "radius", Unit::length, b.ballast_radius);
    b.ballast_clearance = nonnegative(a, "clearance", Unit::length, b.ballast_clearance);
  }
  return b;
}

void read_simulation(Mapping m, SimulationSettings& s) {
  LoopTiming& t = s.timing;
  t.plant_step = positive(m, "plant_step", Unit::plain, t.plant_step);
  if (t.plant_step < ranges::kPlantStepMin || t.plant_step > ranges::kPlantStepMax) fail(m.context(), m.get("plant_step"), m.field("plant_step"), "must lie in [1e-6, 0.1] s");
  auto period_in_steps = [&](const std::string& key, int fallback) {
    if (!m.has(key)) return fallback;
    const double period = positive(m, key, Unit::plain, 0);
    const double ratio = period / t.plant_step;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || ratio < 1 || ratio > ranges::kMaxStepsPerPeriod)
      fail(m.context(), m.get(key), m.field(key), "must be a whole multiple of plant_step (at most 1e6 of them)");
    return static_cast<int>(std::lround(ratio));
  };
  t.control_every = period_in_steps("control_period", t.control_every);
  s.record_every = period_in_steps("record_period", s.record_every);
  s.reach_tolerance = positive(m, "reach_tolerance", Unit::angle, s.reach_tolerance);
  s.settle_swing = positive(m, "settle_swing", Unit::angle, s.settle_swing);
  s.settle_hold = nonnegative(m, "settle_hold", Unit::plain, s.settle_hold);
}

Scenario read_scenario(const Context& ctx, const YAML::Node& node, const std::string& field, const SimulationSettings& simulation) {
  Mapping m(ctx, node, field, {"name", "initial_state", "duration", "references", "payload"});
  Scenario s;
  const YAML::Node name = m.required("name");
  s.name = name.IsScalar() ? name.Scalar() : "";
  if (s.name.empty()) fail(ctx, name, m.field("name"), "must be a non-empty string");
  const auto x0 = numbers(ctx, m.required("initial_state"), m.field("initial_state"), Unit::angle, 8);
  for (int i = 0; i < 8; ++i) s.initial_state(i) = x0[static_cast<std::size_t>(i)];
  s.duration = positive(m, "duration", Unit::plain, 0, true);
  if (m.has("payload")) s.payload = within(m, "payload", Unit::plain, 0.0, 1e-6, 1e7, "kg");
  if (const std::string too_long = simulation_size_problem(simulation, s.duration); !too_long.empty())
    fail(ctx, m.get("duration"), m.field("duration"), m.get("duration").Scalar() + " s " + too_long);
  const YAML::Node refs = m.required("references");
  if (!refs.IsSequence() || refs.size() == 0) fail(ctx, refs, m.field("references"), "must be a non-empty list");
  double last_time = 0.0;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    const std::string rf = m.field("references") + "[" + std::to_string(i) + "]";
    Mapping r(ctx, refs[i], rf, {"target", "at", "after_settled"});
    ReferenceCommand c;
    const auto target = numbers(ctx, r.required("target"), r.field("target"), Unit::angle, 2);
    c.target = Vector2(target[0], target[1]);
    const bool timed = r.has("at"), settled = r.has("after_settled");
    if (timed == settled) fail(ctx, refs[i], rf, "needs exactly one of 'at: TIME' or 'after_settled: true'");
    if (timed) {
      c.trigger = ReferenceTrigger::at_time;
      c.time = nonnegative(r, "at", Unit::plain, 0);
      // Two references at one time: the first would be dropped one plant step later.
      if (i > 0 && c.time <= last_time) fail(ctx, r.get("at"), r.field("at"), "reference times must strictly increase");
      if (c.time > s.duration) fail(ctx, r.get("at"), r.field("at"), "lies after the scenario's duration");
      last_time = c.time;
    } else {
      if (!flag(ctx, r.get("after_settled"), r.field("after_settled"))) fail(ctx, r.get("after_settled"), r.field("after_settled"), "must be true");
      if (i == 0) fail(ctx, refs[i], rf, "the first reference needs 'at: TIME'");
      c.trigger = ReferenceTrigger::after_settled;
    }
    s.references.push_back(c);
  }
  return s;
}

SiteScan read_scan(Mapping m, const std::string& site_path) {
  SiteScan scan;
  const YAML::Node file = m.required("file");
  scan.file = file.IsScalar() ? file.Scalar() : "";
  if (scan.file.empty()) fail(m.context(), file, m.field("file"), "must be the path of an OctoMap .bt or .ot file");
  const std::string ext = std::filesystem::path(scan.file).extension().string();
  if (ext != ".bt" && ext != ".ot") fail(m.context(), file, m.field("file"), "must name an OctoMap .bt or .ot file, got '" + scan.file + "'");
  const std::filesystem::path relative(scan.file);
  scan.resolved_path = relative.is_absolute() ? scan.file : (std::filesystem::path(site_path).parent_path() / relative).string();
  if (m.has("unknown")) {
    const YAML::Node u = m.get("unknown");
    const std::string text = u.IsScalar() ? u.Scalar() : "";
    if (text == "occupied") scan.settings.unknown = UnknownSpace::occupied;
    else if (text == "free") scan.settings.unknown = UnknownSpace::free;
    else fail(m.context(), u, m.field("unknown"), "must be 'occupied' or 'free'");
  }
  if (m.has("bounds")) {
    Mapping b(m.context(), m.get("bounds"), m.field("bounds"), {"min", "max"});
    const auto lo = numbers(m.context(), b.required("min"), b.field("min"), Unit::length, 3);
    const auto hi = numbers(m.context(), b.required("max"), b.field("max"), Unit::length, 3);
    ScanBounds bounds;
    for (int i = 0; i < 3; ++i) {
      bounds.min(i) = lo[static_cast<std::size_t>(i)];
      bounds.max(i) = hi[static_cast<std::size_t>(i)];
      if (!(bounds.max(i) > bounds.min(i))) fail(m.context(), b.get("max"), b.field("max"), std::string("must exceed min in ") + "xyz"[i]);
    }
    scan.settings.bounds = bounds;
  }
  if (m.has("max_boxes")) {
    const double v = number(m.context(), m.get("max_boxes"), m.field("max_boxes"), Unit::plain);
    if (v != std::floor(v) || v < 1 || v > 100000) fail(m.context(), m.get("max_boxes"), m.field("max_boxes"), "must be a whole number between 1 and 100000");
    scan.settings.max_boxes = static_cast<std::size_t>(v);
  }
  if (m.has("name")) {
    scan.settings.name = text_field(m.context(), m.get("name"), m.field("name"));
    if (scan.settings.name.empty()) fail(m.context(), m.get("name"), m.field("name"), "must be a non-empty string");
  }
  return scan;
}

}  // namespace

Site parse_site(const std::string& yaml_text, const std::string& path) {
  const Context ctx{path};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    std::ostringstream out;
    out << path << ':' << e.mark.line + 1 << ": malformed YAML: " << e.msg;
    throw InputError(out.str());
  }
  if (!root.IsDefined() || root.IsNull()) throw InputError(path + ": empty site file");
  Site site;
  site.path = path;
  site.content_hash = content_hash(yaml_text);
  try {
    Mapping m(ctx, root, "", {"format", "name", "description", "crane", "design_kinematics", "controller", "limits", "uncertainty", "load_radius", "ground_z", "boom", "obstacles", "scan", "erg", "compiler", "simulation", "scenarios"});
    const YAML::Node format = m.required("format");
    if (!format.IsScalar() || format.Scalar() != "boomgov-site/1")
      fail(ctx, format, "format", "must be 'boomgov-site/1', got '" + (format.IsScalar() ? format.Scalar() : "?") + "'");
    const YAML::Node name = m.required("name");
    site.name = name.IsScalar() ? name.Scalar() : "";
    if (site.name.empty()) fail(ctx, name, "name", "must be a non-empty string");
    if (m.has("description")) site.description = text_field(ctx, m.get("description"), "description");
    Mapping crane(ctx, m.required("crane"), "crane", {"boom_mass", "payload_mass", "payload_range", "payload_accuracy", "ballast_mass", "boom_length", "rope_length", "ballast_length", "gravity", "inertia_x", "inertia_y", "inertia_z", "ballast_inertia"});
    site.crane = read_crane(crane);
    site.payload = read_payload(crane, site.crane.payload_mass);
    if (m.has("design_kinematics")) site.design_kinematics = read_kinematics(ctx, m.get("design_kinematics"), "design_kinematics");
    if (m.has("controller")) site.controller = read_controller(Mapping(ctx, m.get("controller"), "controller", {"design_pitch", "weights", "gain", "gain_schedule", "integral"}));
    if (m.has("limits")) site.limits = read_limits(Mapping(ctx, m.get("limits"), "limits", {"pitch", "swing", "yaw", "torque"}));
    if (site.controller.design_pitch < site.limits.pitch_min || site.controller.design_pitch > site.limits.pitch_max)
      fail(ctx, root["controller"]["design_pitch"], "controller.design_pitch", "must lie inside limits.pitch");
    if (m.has("uncertainty")) site.uncertainty = read_uncertainty(Mapping(ctx, m.get("uncertainty"), "uncertainty", {"wind", "noise", "rope_tolerance"}));
    site.load_radius = nonnegative(m, "load_radius", Unit::length, 0.0);
    if (m.has("boom")) site.bodies = read_bodies(ctx, Mapping(ctx, m.get("boom"), "boom", {"radius", "clearance", "hook_block", "ballast_arm"}));
    if (m.has("ground_z")) site.ground_z = number(ctx, m.get("ground_z"), "ground_z", Unit::length);
    if (m.has("obstacles")) {
      const YAML::Node obstacles = m.get("obstacles");
      if (!obstacles.IsSequence()) fail(ctx, obstacles, "obstacles", "must be a list");
      for (std::size_t i = 0; i < obstacles.size(); ++i) {
        site.obstacles.push_back(read_box(ctx, obstacles[i], "obstacles[" + std::to_string(i) + "]"));
        for (std::size_t j = 0; j < i; ++j)
          if (site.obstacles[j].name == site.obstacles[i].name)
            fail(ctx, obstacles[i]["name"], "obstacles[" + std::to_string(i) + "].name", "duplicate name '" + site.obstacles[i].name + "'");
      }
    }
    if (m.has("scan")) {
      site.scan = read_scan(Mapping(ctx, m.get("scan"), "scan", {"file", "unknown", "bounds", "max_boxes", "name"}), path);
      // The octree's errors name its own file; say which site field pointed there.
      OctreeFile file;
      try {
        file = read_octree_file(site.scan->resolved_path);
        site.scan->result = octree_boxes(file, site.scan->settings);
      } catch (const InputError& e) {
        fail(ctx, m.get("scan")["file"], "scan.file", e.what());
      }
      for (const Box& b : site.scan->result.boxes)
        for (const Box& listed : site.obstacles)
          if (listed.name == b.name)
            fail(ctx, m.get("scan"), "scan.name", "box name '" + b.name + "' is taken by an obstacle (set scan.name)");
      site.obstacles.insert(site.obstacles.end(), site.scan->result.boxes.begin(), site.scan->result.boxes.end());
      // A changed octree makes compiled artifacts stale, as a changed site file does.
      site.content_hash = content_hash(yaml_text + std::string(1, '\0') + file.bytes);
    }
    double governor_period = LoopTiming{}.governor_period();
    site.erg.horizon = swing_period(site.crane);
    if (m.has("erg")) site.erg = read_erg(Mapping(ctx, m.get("erg"), "erg", {"k", "eta", "zeta", "delta", "governor_period", "stall_time", "stall_tolerance", "margin", "horizon"}), governor_period, site.crane);
    if (m.has("compiler")) site.compiler = read_compiler(Mapping(ctx, m.get("compiler"), "compiler", {"tolerance", "decay_rate", "q_max", "stability_margin", "yaw_span", "body_images", "lyapunov"}));
    // The predictive margin's terminal cap is a certificate where P certifies the loop at v only:
    // with erg.margin predictive the Lyapunov sets are the pitch table (docs/erg.md).
    if (site.erg.margin == SafetyMarginKind::predictive) {
      if (root["compiler"] && root["compiler"]["lyapunov"] && !site.compiler.pitch_table)
        fail(ctx, root["compiler"]["lyapunov"], "compiler.lyapunov",
             "must be pitch_table with erg.margin predictive: the prediction's terminal level sets must be certified at every applied pitch");
      site.compiler.pitch_table = true;
    }
    if (m.has("simulation")) read_simulation(Mapping(ctx, m.get("simulation"), "simulation", {"plant_step", "control_period", "record_period", "reach_tolerance", "settle_swing", "settle_hold"}), site.simulation);
    {
      LoopTiming& timing = site.simulation.timing;
      const double ratio = governor_period / timing.plant_step;
      if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || ratio < 1 || ratio > ranges::kMaxStepsPerPeriod)
        fail(ctx, root["erg"], "erg.governor_period", "must be a whole multiple of simulation.plant_step");
      timing.governor_every = static_cast<int>(std::lround(ratio));
      if (timing.governor_every % timing.control_every != 0)
        fail(ctx, root["erg"], "erg.governor_period", "must be a whole multiple of simulation.control_period");
      // The predictive margin's work per step is bounded: horizon / plant_step RK4 steps.
      // Checked with the predictive margin only (the Lyapunov margin predicts one period).
      const double horizon_steps = site.erg.horizon / timing.plant_step;
      const bool given = root["erg"] && root["erg"]["horizon"];
      // At least one swing period: a shorter prediction ends before the swing's first rebound and
      // hands it to the terminal level sets (session 10's red team: 0.5 and 1 s broke the limit).
      if (site.erg.margin == SafetyMarginKind::predictive && site.erg.horizon < swing_period(site.crane) * (1.0 - 1e-12))
        fail(ctx, given ? root["erg"]["horizon"] : root["erg"], "erg.horizon",
             "must be at least one swing period of the rope (" + number_text(swing_period(site.crane)) + " s) with erg.margin predictive, got " +
                 number_text(site.erg.horizon) + " s");
      if (site.erg.margin == SafetyMarginKind::predictive && !(horizon_steps >= 1.0 && horizon_steps <= kMaxHorizonSteps))
        fail(ctx, given ? root["erg"]["horizon"] : root["erg"], "erg.horizon",
             (given ? std::string() : "the default, one swing period (" + number_text(site.erg.horizon) + " s), ") + "must span 1 to " +
                 std::to_string(kMaxHorizonSteps) + " plant steps (simulation.plant_step " + number_text(timing.plant_step) + " s)" +
                 (given ? "" : ": set erg.horizon"));
    }
    const YAML::Node scenarios = m.required("scenarios");
    if (!scenarios.IsSequence() || scenarios.size() == 0) fail(ctx, scenarios, "scenarios", "must be a non-empty list");
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      site.scenarios.push_back(read_scenario(ctx, scenarios[i], "scenarios[" + std::to_string(i) + "]", site.simulation));
      for (std::size_t j = 0; j < i; ++j)
        if (site.scenarios[j].name == site.scenarios[i].name)
          fail(ctx, scenarios[i]["name"], "scenarios[" + std::to_string(i) + "].name", "duplicate name '" + site.scenarios[i].name + "'");
    }
  } catch (const YAML::Exception& e) {
    std::ostringstream out;
    out << path << ':' << e.mark.line + 1 << ": " << e.msg;
    throw InputError(out.str());
  }
  return site;
}

Site load_site(const std::string& path) {
  std::string text, error;
  if (!read_regular_file(path, "site file", kMaxSiteBytes, text, error)) throw InputError(error);
  Site site = parse_site(text, path);
  // An artifact names its site by this path, so that the stale check finds the site from any
  // working directory (a relative path would name another file, or none, elsewhere). Absolute
  // but with its symlinks kept: `current.yaml -> v2.yaml` repointed after compiling must read as
  // stale, which the resolved v1.yaml would hide.
  std::error_code ec;
  site.canonical_path = std::filesystem::absolute(path, ec).lexically_normal().string();
  return site;
}

}  // namespace boomgov
