#include "boomgov/verify/verify.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace boomgov::verify {
namespace {

// A box in its own frame: centre, half sizes, yaw as cos/sin; plus its axis-aligned extent for
// cheap lower bounds. Its own distance code (not runtime's signed_distance): independent.
struct Solid {
  Vector3 centre, half, lo, hi;
  double c = 1.0, s = 0.0;
};

Solid solid(const Box& b) {
  Solid k;
  k.centre = 0.5 * (b.min + b.max);
  k.half = 0.5 * (b.max - b.min);
  k.c = std::cos(b.yaw);
  k.s = std::sin(b.yaw);
  const Vector3 reach(std::abs(k.c) * k.half(0) + std::abs(k.s) * k.half(1), std::abs(k.s) * k.half(0) + std::abs(k.c) * k.half(1),
                      k.half(2));
  k.lo = k.centre - reach;
  k.hi = k.centre + reach;
  return k;
}

// Signed Euclidean distance, negative inside (depth to the nearest face).
double distance(const Solid& k, const Vector3& p) {
  const Vector3 d = p - k.centre;
  const double u = std::abs(k.c * d(0) + k.s * d(1)) - k.half(0);
  const double v = std::abs(-k.s * d(0) + k.c * d(1)) - k.half(1);
  const double w = std::abs(d(2)) - k.half(2);
  const double ou = std::max(u, 0.0), ov = std::max(v, 0.0), ow = std::max(w, 0.0);
  const double outside = std::sqrt(ou * ou + ov * ov + ow * ow);
  return outside > 0.0 ? outside : std::max({u, v, w});
}

// Lower bound of the distance from anything inside [a, b] to the box, from the extents.
double extent_gap(const Solid& k, const Vector3& a, const Vector3& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({k.lo(i) - b(i), a(i) - k.hi(i), 0.0});
    sum += gap * gap;
  }
  return std::sqrt(sum);
}

// The signed distance to a convex set is convex along a segment: golden-section search for its
// minimum, 40 steps (0.618^40 ~ 4e-9 of the rope's length), ends included.
double segment_distance(const Solid& k, const Vector3& a, const Vector3& b, Vector3& nearest) {
  constexpr double g = 0.6180339887498949;
  auto f = [&](double t) { return distance(k, a + t * (b - a)); };
  double lo = 0.0, hi = 1.0, x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 40; ++i) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = f(x2);
    }
  }
  double best_t = 0.5 * (lo + hi), best = f(best_t);
  for (const double t : {0.0, 1.0})
    if (const double v = f(t); v < best) best = v, best_t = t;
  nearest = a + best_t * (b - a);
  return best;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
std::string point(const Vector3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", p(0), p(1), p(2));
  return buf;
}

// Buckets over (x, y) of an obstacle's parts, so that a sample visits only the parts near it
// (an octree's voxels merge into thousands of boxes). Small obstacles are scanned linearly.
struct PartIndex {
  Vector3 lo, hi;  // of all parts
  double cell = 0.25;
  int nx = 0, ny = 0;
  std::vector<std::vector<std::size_t>> buckets;
  std::vector<std::size_t> stamp;  // last query that visited each part
  std::size_t query = 0;

  explicit PartIndex(const std::vector<Solid>& parts) : stamp(parts.size(), 0) {
    lo = Vector3::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const Solid& k : parts) lo = lo.cwiseMin(k.lo), hi = hi.cwiseMax(k.hi);
    if (parts.size() < 32) return;
    nx = std::min(512, static_cast<int>((hi(0) - lo(0)) / cell) + 1);
    ny = std::min(512, static_cast<int>((hi(1) - lo(1)) / cell) + 1);
    buckets.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const auto [x0, x1, y0, y1] = range(parts[i].lo, parts[i].hi);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) buckets[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)].push_back(i);
    }
  }
  std::array<int, 4> range(const Vector3& a, const Vector3& b) const {
    auto clamp_cell = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
    return {clamp_cell((a(0) - lo(0)) / cell, nx), clamp_cell((b(0) - lo(0)) / cell, nx), clamp_cell((a(1) - lo(1)) / cell, ny),
            clamp_cell((b(1) - lo(1)) / cell, ny)};
  }
  // Calls f(part) once for every part whose extent may come within `reach` of [a, b].
  template <class F>
  void near(const Vector3& a, const Vector3& b, double reach, std::size_t count, F&& f) {
    if (buckets.empty() || !std::isfinite(reach)) {
      for (std::size_t i = 0; i < count; ++i) f(i);
      return;
    }
    const Vector3 qa = a - Vector3::Constant(reach), qb = b + Vector3::Constant(reach);
    if ((qb.array() < lo.array()).any() || (qa.array() > hi.array()).any()) return;
    ++query;
    const auto [x0, x1, y0, y1] = range(qa, qb);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (const std::size_t i : buckets[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)])
          if (stamp[i] != query) stamp[i] = query, f(i);
  }
};

}  // namespace

Vector3 tip_position(const CraneGeometry& crane, const Vector4& q) {
  const Vector3 radial(std::cos(q(3)), std::sin(q(3)), 0.0);
  return crane.boom_length * (std::sin(q(2)) * radial + std::cos(q(2)) * Vector3::UnitZ());
}

Vector3 load_point(const CraneGeometry& crane, const Vector4& q) {
  const Vector3 radial(std::cos(q(3)), std::sin(q(3)), 0.0), tangential(-std::sin(q(3)), std::cos(q(3)), 0.0);
  const double hang = std::sqrt(std::max(0.0, 1.0 - q(0) * q(0) - q(1) * q(1)));
  return tip_position(crane, q) + crane.rope_length * (q(0) * radial + q(1) * tangential - hang * Vector3::UnitZ());
}

Vector3 ballast_end(const CraneGeometry& crane, const Vector4& q) {
  return -(crane.ballast_length / crane.boom_length) * tip_position(crane, q);
}

Sweep sweep_bound(const CraneGeometry& crane, const Vector4& a, const Vector4& b) {
  const double L = crane.boom_length, l = crane.rope_length;
  const Vector4 d = (b - a).cwiseAbs();
  const double s1 = std::max(a(0) * a(0), b(0) * b(0)), s2 = std::max(a(1) * a(1), b(1) * b(1));
  const double hang = 1.0 - s1 - s2 > 0.0 ? std::sqrt(1.0 - s1 - s2) : 0.0;
  Sweep s;
  s.load = L * d(2) + (L + l) * d(3) + (hang > 0.0 ? l / hang * (d(0) + d(1)) : kNever);
  if (!std::isfinite(s.load)) s.load = kNever;
  s.rope = std::max(s.load, L * (d(2) + d(3)));
  return s;
}

Report verify_trajectory(const report::TrajectoryTable& trajectory, const std::string& trajectory_name,
                         const CraneGeometry& crane, const Geometry& geometry) {
  Report r;
  r.trajectory = trajectory_name;
  r.geometry = geometry.source;
  r.samples = trajectory.rows.size();
  if (r.samples == 0) return r;
  r.start = trajectory.rows.front().time;
  r.end = trajectory.rows.back().time;
  std::vector<std::vector<Solid>> solids;
  for (const Obstacle& o : geometry.obstacles) {
    solids.emplace_back();
    for (const Box& b : o.parts) solids.back().push_back(solid(b));
    r.clearances.emplace_back().name = o.name;
  }
  if (geometry.ground_z) r.clearances.emplace_back().name = "ground";
  std::vector<PartIndex> indices;
  for (const std::vector<Solid>& parts : solids) indices.emplace_back(parts);
  if (trajectory.has_recorded_load) r.max_recorded_deviation = 0.0;
  r.torque_max = crane.torque_max;
  if (trajectory.has_torque) {
    r.peak_torque = Vector2::Zero();
    for (const report::TrajectoryRow& row : trajectory.rows) {
      r.peak_torque = r.peak_torque.cwiseMax(row.u.cwiseAbs());
      // At the limit to rounding: the actuator saturated, the loop asked for at least that much.
      bool at_limit = false;
      for (int i = 0; i < 2; ++i)
        at_limit = at_limit || (std::isfinite(crane.torque_max(i)) && std::abs(row.u(i)) >= crane.torque_max(i) * (1.0 - 1e-9));
      r.samples_at_torque_limit += at_limit;
    }
  }
  // Sweep bounds of the intervals; a sample's clearance is needed up to the larger of its two.
  const std::size_t n = trajectory.rows.size();
  std::vector<Sweep> sweeps(n > 0 ? n - 1 : 0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    sweeps[i] = sweep_bound(crane, trajectory.rows[i].q, trajectory.rows[i + 1].q);
    r.max_load_sweep = std::max(r.max_load_sweep, sweeps[i].load);
  }
  std::vector<double> sample_load(n), sample_rope(n);  // clearance to everything, capped at `need`
  Vector3 previous_load = Vector3::Zero();
  for (std::size_t i = 0; i < trajectory.rows.size(); ++i) {
    const report::TrajectoryRow& row = trajectory.rows[i];
    // Up to the larger sweep of its two intervals, plus 1 cm so that a crane at rest (S = 0)
    // is covered by its positive clearance.
    double need = kBetweenSamplesMargin;
    if (i > 0) need = std::max(need, sweeps[i - 1].rope + kBetweenSamplesMargin);
    if (i + 1 < n) need = std::max(need, sweeps[i].rope + kBetweenSamplesMargin);
    double& here_load = sample_load[i];
    double& here_rope = sample_rope[i];
    here_load = here_rope = need;
    const Vector3 tip = tip_position(crane, row.q), load = load_point(crane, row.q);
    if (i > 0) r.max_load_step = std::max(r.max_load_step, (load - previous_load).norm());
    previous_load = load;
    if (trajectory.has_recorded_load) r.max_recorded_deviation = std::max(r.max_recorded_deviation, (load - row.recorded_load).norm());
    const Vector3 seg_lo = tip.cwiseMin(load), seg_hi = tip.cwiseMax(load);
    // Deepest intrusion at this sample, if any.
    double worst = 0.0;
    Intrusion here;
    auto note = [&](double clearance, const std::string& name, const char* part, const Vector3& at) {
      if (clearance < worst) worst = clearance, here = Intrusion{row.time, i, name, part, at, -clearance};
    };
    for (std::size_t o = 0; o < solids.size(); ++o) {
      Clearance& c = r.clearances[o];
      // Only parts that could intrude or lower this obstacle's minima matter.
      const double reach = std::max({std::max(c.load, 0.0) + crane.load_radius, std::max(c.rope, 0.0), need + crane.load_radius});
      indices[o].near(seg_lo, seg_hi, reach, solids[o].size(), [&](std::size_t part) {
        const Solid& k = solids[o][part];
        // Skip a part that can neither intrude, nor lower this obstacle's minimum, nor come
        // within this sample's needed clearance.
        const double bound_load = extent_gap(k, load, load) - crane.load_radius;
        if (bound_load < 0.0 || bound_load < c.load || bound_load < here_load) {
          const double d = distance(k, load) - crane.load_radius;
          if (d < c.load) c.load = d, c.load_time = row.time, c.load_at = load;
          here_load = std::min(here_load, d);
          note(d, c.name, "load", load);
        }
        const double gap_rope = extent_gap(k, seg_lo, seg_hi);
        if (gap_rope <= 0.0 || gap_rope < c.rope || gap_rope < here_rope) {
          Vector3 nearest;
          const double d = segment_distance(k, tip, load, nearest);
          if (d < c.rope) c.rope = d, c.rope_time = row.time, c.rope_at = nearest;
          here_rope = std::min(here_rope, d);
          note(d, c.name, "rope", nearest);
        }
      });
    }
    // The crane's bodies: boom and ballast arm (capsules from the pivot), hook block (a ball at the tip).
    struct Body {
      const char* part;
      Vector3 a, b;
      double radius;
      BodyClearance Clearance::*field;
    };
    const Vector3 pivot = Vector3::Zero(), ballast = ballast_end(crane, row.q);
    const Body bodies[3] = {{"boom", pivot, tip, crane.boom_radius, &Clearance::boom},
                            {"ballast arm", pivot, ballast, crane.ballast_radius, &Clearance::ballast_arm},
                            {"hook block", tip, tip, crane.hook_radius, &Clearance::hook_block}};
    const int body_count = crane.hook_radius > 0.0 ? 3 : 2;
    for (int bi = 0; bi < body_count; ++bi) {
      const Body& body = bodies[bi];
      const Vector3 lo = body.a.cwiseMin(body.b), hi = body.a.cwiseMax(body.b);
      for (std::size_t o = 0; o < solids.size(); ++o) {
        BodyClearance& c = r.clearances[o].*body.field;
        indices[o].near(lo, hi, std::max(c.value, 0.0) + body.radius, solids[o].size(), [&](std::size_t part) {
          const Solid& k = solids[o][part];
          const double gap = extent_gap(k, lo, hi) - body.radius;
          if (!(gap <= 0.0 || gap < c.value)) return;
          Vector3 nearest;
          const double d = segment_distance(k, body.a, body.b, nearest) - body.radius;
          if (d < c.value) c = {d, row.time, nearest};
          note(d, r.clearances[o].name, body.part, nearest);
        });
      }
      if (geometry.ground_z) {
        BodyClearance& c = r.clearances.back().*body.field;
        const Vector3 low = body.a(2) < body.b(2) ? body.a : body.b;
        const double d = low(2) - body.radius - *geometry.ground_z;
        if (d < c.value) c = {d, row.time, low};
        note(d, "ground", body.part, low);
      }
    }
    if (geometry.ground_z) {
      Clearance& c = r.clearances.back();
      // The load is the rope's lowest point whenever it hangs below the tip; take both ends.
      const double d_load = load(2) - crane.load_radius - *geometry.ground_z;
      if (d_load < c.load) c.load = d_load, c.load_time = row.time, c.load_at = load;
      here_load = std::min(here_load, d_load);
      note(d_load, "ground", "load", load);
      const Vector3 low = tip(2) < load(2) ? tip : load;
      const double d_rope = low(2) - *geometry.ground_z;
      if (d_rope < c.rope) c.rope = d_rope, c.rope_time = row.time, c.rope_at = low;
      here_rope = std::min(here_rope, d_rope);
      note(d_rope, "ground", "rope", low);
    }
    if (worst < 0.0) {
      ++r.intruding_samples;
      if (!r.first_intrusion) r.first_intrusion = here;
    }
  }
  // Between samples: c >= (c_a + c_b - S) / 2 (verify.hpp, Sweep).
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (const bool rope : {false, true}) {
      const double ca = rope ? sample_rope[i] : sample_load[i], cb = rope ? sample_rope[i + 1] : sample_load[i + 1];
      const double s = rope ? sweeps[i].rope : sweeps[i].load;
      if (ca < 0.0 || cb < 0.0) continue;  // an intrusion at a sample, reported as such
      const double between = 0.5 * (ca + cb - s);
      r.min_between_clearance = std::min(r.min_between_clearance, between);
      if (between > 0.0) continue;
      ++r.uncovered_intervals;
      if (!r.first_gap)
        r.first_gap = Gap{trajectory.rows[i].time, trajectory.rows[i + 1].time, i, rope ? "rope" : "load", s, ca, cb};
      break;
    }
  }
  return r;
}

static nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string report_json(const Report& r) {
  auto vec = [](const Vector3& p) { return nlohmann::json::array({p(0), p(1), p(2)}); };
  nlohmann::json j;
  j["format"] = "boomgov-verify/1";
  j["trajectory"] = r.trajectory;
  j["geometry"] = r.geometry;
  j["clear"] = r.clear();
  j["samples"] = r.samples;
  j["start"] = r.start;
  j["end"] = r.end;
  j["max_load_step"] = r.max_load_step;
  j["max_recorded_load_deviation"] = r.max_recorded_deviation < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.max_recorded_deviation);
  j["intruding_samples"] = r.intruding_samples;
  j["certified"] = r.certified();
  j["max_load_sweep"] = finite_or_null(r.max_load_sweep);
  j["min_clearance_between_samples"] = finite_or_null(r.min_between_clearance);
  j["uncovered_intervals"] = r.uncovered_intervals;
  j["recorded_load_mismatch"] = r.recorded_mismatch();
  auto limit = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["torque"] = {{"peak", r.peak_torque(0) < 0 ? nlohmann::json(nullptr) : nlohmann::json({{"u3", r.peak_torque(0)}, {"u4", r.peak_torque(1)}})},
                 {"limit", {{"u3", limit(r.torque_max(0))}, {"u4", limit(r.torque_max(1))}}},
                 {"samples_at_limit", r.samples_at_torque_limit}};
  if (r.first_gap) {
    const Gap& g = *r.first_gap;
    j["first_uncovered_interval"] = {{"start", g.start}, {"end", g.end}, {"sample", g.row}, {"part", g.part},
                                     {"sweep", finite_or_null(g.sweep)}, {"clearance_start", g.clearance_start},
                                     {"clearance_end", g.clearance_end}};
  } else {
    j["first_uncovered_interval"] = nullptr;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const Clearance& c : r.clearances) {
    nlohmann::json e;
    e["name"] = c.name;
    e["load_clearance"] = c.load;
    e["load_time"] = c.load_time;
    e["load_at"] = vec(c.load_at);
    e["rope_clearance"] = c.rope;
    e["rope_time"] = c.rope_time;
    e["rope_at"] = vec(c.rope_at);
    auto body = [&](const char* key, const BodyClearance& b) {
      e[std::string(key) + "_clearance"] = std::isfinite(b.value) ? nlohmann::json(b.value) : nlohmann::json(nullptr);
      e[std::string(key) + "_time"] = b.time;
      e[std::string(key) + "_at"] = vec(b.at);
    };
    body("boom", c.boom);
    body("ballast_arm", c.ballast_arm);
    if (std::isfinite(c.hook_block.value)) body("hook_block", c.hook_block);
    list.push_back(e);
  }
  j["obstacles"] = list;
  if (r.first_intrusion) {
    const Intrusion& i = *r.first_intrusion;
    j["first_intrusion"] = {{"time", i.time}, {"sample", i.row}, {"obstacle", i.obstacle}, {"part", i.part},
                            {"point", vec(i.point)}, {"depth", i.depth}};
  } else {
    j["first_intrusion"] = nullptr;
  }
  return j.dump(2) + "\n";
}

// "; boom 0.412 m (to mast at t = 3.20 s), ballast arm ..." : every run reports its bodies.
static std::string body_summary(const Report& r) {
  std::string out;
  for (const auto& [label, field] : {std::pair{"boom", &Clearance::boom}, std::pair{"ballast arm", &Clearance::ballast_arm},
                                     std::pair{"hook block", &Clearance::hook_block}}) {
    const Clearance* nearest = nullptr;
    for (const Clearance& c : r.clearances)
      if (std::isfinite((c.*field).value) && (nearest == nullptr || (c.*field).value < (nearest->*field).value)) nearest = &c;
    if (nearest == nullptr) continue;
    out += std::string(out.empty() ? "; " : ", ") + label + " " + fixed((nearest->*field).value, 3) + " m (to " + nearest->name +
           " at t = " + fixed((nearest->*field).time, 2) + " s)";
  }
  return out;
}

std::string summary_line(const Report& r) {
  std::string head = "verify " + r.trajectory + " against " + r.geometry + ": " + std::to_string(r.samples) + " samples, " +
                     fixed(r.start, 2) + "-" + fixed(r.end, 2) + " s: ";
  if (r.peak_torque(0) >= 0.0 && r.torque_max.array().isFinite().any()) {
    auto one = [&](int i) {
      return fixed(r.peak_torque(i), 1) + (std::isfinite(r.torque_max(i)) ? " (limit " + fixed(r.torque_max(i), 1) + ")" : std::string());
    };
    head += "peak |u3| " + one(0) + ", |u4| " + one(1) + " N m" +
            (r.samples_at_torque_limit > 0 ? ", AT THE LIMIT in " + std::to_string(r.samples_at_torque_limit) + " samples" : std::string()) + "; ";
  }
  if (r.first_intrusion) {
    const Intrusion& i = *r.first_intrusion;
    return head + "INTRUSION: first at t = " + fixed(i.time, 3) + " s, the " + i.part + " " + fixed(i.depth, 3) + " m inside " +
           i.obstacle + " at " + point(i.point) + " (" + std::to_string(r.intruding_samples) + " samples intrude)" + body_summary(r);
  }
  if (r.recorded_mismatch())
    return head + "NOT CERTIFIED: the angles put the load " + fixed(r.max_recorded_deviation, 3) +
           " m from the CSV's recorded load_x/y/z (tolerance " + fixed(kRecordedLoadTolerance, 3) + " m): the file contradicts itself";
  if (r.first_gap) {
    const Gap& g = *r.first_gap;
    return head + "NOT CERTIFIED: the samples at t = " + fixed(g.start, 3) + " and " + fixed(g.end, 3) + " s are too far apart: the " +
           g.part + " may sweep " + (std::isfinite(g.sweep) ? fixed(g.sweep, 3) + " m" : std::string("without bound")) +
           " between them, more than their clearances " + fixed(g.clearance_start, 3) + " + " + fixed(g.clearance_end, 3) + " m cover (" +
           std::to_string(r.uncovered_intervals) + " such intervals; record more often)";
  }
  const Clearance* nearest = nullptr;
  bool rope = false;
  for (const Clearance& c : r.clearances) {
    if (nearest == nullptr || c.load < std::min(nearest->load, nearest->rope)) nearest = &c, rope = false;
    if (c.rope < std::min(nearest->load, nearest->rope)) nearest = &c, rope = true;
  }
  if (nearest == nullptr) return head + "clear (no obstacle)";
  return head + "clear, min clearance " + fixed(rope ? nearest->rope : nearest->load, 3) + " m (" + (rope ? "rope" : "load") +
         " to " + nearest->name + " at t = " + fixed(rope ? nearest->rope_time : nearest->load_time, 2) + " s)" + body_summary(r);
}

}  // namespace boomgov::verify
