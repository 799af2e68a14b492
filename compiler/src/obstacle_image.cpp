#include "boomgov/compiler/obstacle_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace boomgov {
namespace {

constexpr double kPi = std::numbers::pi;
// Relative guard on radii and acos arguments before the ill-conditioned asin / acos near 1:
// a rounding error of 1e-16 there moves the angle by up to 1.5e-8 rad.
constexpr double kRoundingGuard = 1e-12;

// Point in the rectangle's own axes, relative to its centre.
Vector2 to_local(const ImageGeometry& g, const Vector2& world) {
  const Vector2 d = world - g.centre;
  return {g.cos_yaw * d.x() + g.sin_yaw * d.y(), -g.sin_yaw * d.x() + g.cos_yaw * d.y()};
}
Vector2 to_world(const ImageGeometry& g, const Vector2& local) {
  return g.centre + Vector2(g.cos_yaw * local.x() - g.sin_yaw * local.y(),
                            g.sin_yaw * local.x() + g.cos_yaw * local.y());
}
bool inside_local(const ImageGeometry& g, const Vector2& local) {
  return std::abs(local.x()) <= g.half.x() && std::abs(local.y()) <= g.half.y();
}

// theta3 window of the rope's z condition L c3 >= zmin and L c3 - l <= zmax; `guard` widens it.
bool z_window(double L, double l, double zmin, double zmax, double guard, double& lo, double& hi) {
  const double c_max = (zmax + l) / L + guard;  // cos(theta3) <= c_max
  const double c_min = zmin / L - guard;        // cos(theta3) >= c_min
  if (c_min > 1.0 || c_max < -1.0 || c_min > c_max) return false;
  lo = std::acos(std::min(1.0, c_max));
  hi = std::acos(std::max(-1.0, c_min));
  return lo <= hi;
}

double segment_distance_to_origin(const Vector2& p, const Vector2& q) {
  const Vector2 d = q - p;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp(-p.dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p + t * d).norm();
}

// Sutherland-Hodgman clip of a convex polygon by f(p) >= 0, f linear through the origin.
template <class F>
int clip(const Vector2* in, int n, Vector2* out, F f) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Vector2& p = in[i];
    const Vector2& q = in[(i + 1) % n];
    const double fp = f(p), fq = f(q);
    if (fp >= 0.0) out[m++] = p;
    if ((fp >= 0.0) != (fq >= 0.0)) out[m++] = p + (fp / (fp - fq)) * (q - p);
  }
  return m;
}

// The segment s u, s in [0, length], against the box: slab clipping in the box's axes.
bool segment_meets(const ImageGeometry& g, double theta3, double theta4) {
  const double horizontal = std::sin(theta3);
  const Vector2 origin = to_local(g, Vector2::Zero());
  const Vector2 u(horizontal * std::cos(theta4), horizontal * std::sin(theta4));
  const Vector2 d(g.cos_yaw * u.x() + g.sin_yaw * u.y(), -g.sin_yaw * u.x() + g.cos_yaw * u.y());
  double s_lo = 0.0, s_hi = g.boom_length;
  auto slab = [&](double o, double dir, double lo, double hi) {
    if (dir == 0.0) {
      if (o < lo || o > hi) s_lo = 1.0, s_hi = 0.0;
      return;
    }
    const double t1 = (lo - o) / dir, t2 = (hi - o) / dir;
    s_lo = std::max(s_lo, std::min(t1, t2));
    s_hi = std::min(s_hi, std::max(t1, t2));
  };
  slab(origin.x(), d.x(), -g.half.x(), g.half.x());
  slab(origin.y(), d.y(), -g.half.y(), g.half.y());
  slab(0.0, std::cos(theta3), g.zmin, g.zmax);
  return s_lo <= s_hi;
}

// segment_pitch_set with the rectangle [radii] x [zmin, zmax] and the length grown by `guard`
// (relative): the rounding of the sqrt and atan2 below stays well inside that growth.
PitchSet segment_pitches(double length, Interval radii, double zmin, double zmax, double window_lo,
                         double window_hi, double guard) {
  PitchSet set;
  const double g = guard * length;
  radii.lo = std::max(0.0, radii.lo * (1.0 - guard) - g);
  radii.hi = radii.hi * (1.0 + guard) + g;
  zmin -= g + guard * std::abs(zmin);
  zmax += g + guard * std::abs(zmax);
  const double L = length * (1.0 + guard), L2 = L * L;
  if (radii.hi < radii.lo || zmax < zmin || window_lo > window_hi) return set;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto add = [&](double rho, double z) {
    const double angle = std::atan2(rho, z);
    lo = std::min(lo, angle);
    hi = std::max(hi, angle);
  };
  for (const double rho : {radii.lo, radii.hi})
    for (const double z : {zmin, zmax})
      if (rho * rho + z * z <= L2) add(rho, z);
  for (const double rho : {radii.lo, radii.hi}) {
    if (rho > L) continue;
    const double z = std::sqrt(L2 - rho * rho);
    for (const double zc : {z, -z})
      if (zmin <= zc && zc <= zmax) add(rho, zc);
  }
  for (const double z : {zmin, zmax}) {
    if (std::abs(z) > L) continue;
    const double rho = std::sqrt(L2 - z * z);
    if (radii.lo <= rho && rho <= radii.hi) add(rho, z);
  }
  lo = std::max(lo, window_lo);
  hi = std::min(hi, window_hi);
  if (lo <= hi) set.interval[set.count++] = {lo, hi};
  return set;
}

// Yaw arcs of the segment image at one pitch: the azimuths whose radial run [rho_a, rho_b] (the
// part of the segment inside the z slab) meets the rectangle. Membership changes only where an
// end of that run crosses the rectangle's boundary or at a corner's azimuth: test between those.
std::vector<Interval> segment_yaw_slice(const ImageGeometry& g, double theta3) {
  std::vector<Interval> arcs;
  if (g.window_empty || theta3 < g.window_lo || theta3 > g.window_hi) return arcs;
  const double c = std::cos(theta3), sn = std::sin(theta3), L = g.boom_length;
  double s_lo = 0.0, s_hi = L;
  if (c > 0.0) s_lo = std::max(s_lo, g.zmin / c), s_hi = std::min(s_hi, g.zmax / c);
  else if (c < 0.0) s_lo = std::max(s_lo, g.zmax / c), s_hi = std::min(s_hi, g.zmin / c);
  else if (g.zmin > 0.0 || g.zmax < 0.0) return arcs;
  if (s_lo > s_hi) return arcs;
  const double rho_a = s_lo * sn, rho_b = s_hi * sn;
  const Vector2 origin = to_local(g, Vector2::Zero());
  if (!(rho_b > 0.0)) {
    if (inside_local(g, origin)) arcs.push_back({-kPi, kPi});
    return arcs;
  }
  const double box_yaw = std::atan2(g.sin_yaw, g.cos_yaw);
  std::vector<double> cuts;
  for (const double rho : {rho_a, rho_b}) {
    if (!(rho > 0.0)) continue;
    for (int sign = -1; sign <= 1; sign += 2) {
      const double cx = (sign * g.half.x() - origin.x()) / rho;
      if (std::abs(cx) <= 1.0) cuts.push_back(std::acos(cx) + box_yaw), cuts.push_back(-std::acos(cx) + box_yaw);
      const double sy = (sign * g.half.y() - origin.y()) / rho;
      if (std::abs(sy) <= 1.0) cuts.push_back(std::asin(sy) + box_yaw), cuts.push_back(kPi - std::asin(sy) + box_yaw);
    }
  }
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2) {
      const Vector2 corner = to_world(g, Vector2(sx * g.half.x(), sy * g.half.y()));
      cuts.push_back(std::atan2(corner.y(), corner.x()));
    }
  for (double& t : cuts) t -= 2.0 * kPi * std::floor(t / (2.0 * kPi));
  std::sort(cuts.begin(), cuts.end());
  auto member = [&](double t) {
    Interval radii;
    return ray_radii(g, t, radii) && radii.lo <= rho_b && radii.hi >= rho_a;
  };
  std::vector<Interval> world;
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    const double t0 = cuts[i], t1 = i + 1 < cuts.size() ? cuts[i + 1] : cuts[0] + 2.0 * kPi;
    if (!(t1 > t0) || !member(0.5 * (t0 + t1))) continue;
    if (!world.empty() && world.back().hi == t0) world.back().hi = t1;
    else world.push_back({t0, t1});
  }
  if (world.size() >= 2 && world.back().hi == world.front().lo + 2.0 * kPi) {
    world.front().lo = world.back().lo - 2.0 * kPi;
    world.pop_back();
  }
  for (const Interval& arc : world) {
    if (arc.hi - arc.lo >= 2.0 * kPi) {
      arcs.push_back({-kPi, kPi});
      continue;
    }
    double lo = std::remainder(arc.lo, 2.0 * kPi);
    if (lo >= kPi) lo -= 2.0 * kPi;
    arcs.push_back({lo, lo + (arc.hi - arc.lo)});
  }
  return arcs;
}

}  // namespace

bool segment_image_contains(double length, const Box& grown, double theta3, double theta4) {
  return segment_meets(segment_image_geometry(length, 0.0, kPi, grown), theta3, theta4);
}

Box reflect_through_pivot(const Box& box) {
  Box r = box;
  r.min = -box.max;
  r.max = -box.min;
  return r;
}

ImageGeometry segment_image_geometry(double length, double pitch_min, double pitch_max, const Box& grown) {
  ImageGeometry g = image_geometry(length, 0.0, pitch_min, pitch_max, grown);
  g.body = ImageBody::segment;
  g.window_empty = true;
  g.padded_window_lo = 1.0;
  g.padded_window_hi = 0.0;
  if (signed_distance(grown, Vector3::Zero()) > length * (1.0 + kRoundingGuard)) return g;
  // A point p of the box within `length`: cos theta3 = p_z / |p|, so theta3 <= acos(zmin / length)
  // when zmin > 0 and theta3 >= acos(zmax / length) when zmax < 0.
  auto window = [&](double guard, double& lo, double& hi) {
    lo = g.zmax < 0.0 ? std::acos(std::max(-1.0, std::min(1.0, g.zmax / length + guard))) : 0.0;
    hi = g.zmin > 0.0 ? std::acos(std::min(1.0, std::max(-1.0, g.zmin / length - guard))) : kPi;
    lo = std::max(lo, pitch_min);
    hi = std::min(hi, pitch_max);
  };
  window(0.0, g.window_lo, g.window_hi);
  g.window_empty = g.window_lo > g.window_hi;
  window(kRoundingGuard, g.padded_window_lo, g.padded_window_hi);
  return g;
}

bool geometry_contains(const ImageGeometry& image, double theta3, double theta4) {
  if (image.body == ImageBody::segment) return segment_meets(image, theta3, theta4);
  const double tip_z = image.boom_length * std::cos(theta3);
  if (tip_z < image.zmin || tip_z - image.rope_length > image.zmax) return false;
  const double rho = image.boom_length * std::sin(theta3);
  return inside_local(image, to_local(image, rho * Vector2(std::cos(theta4), std::sin(theta4))));
}

PitchSet segment_pitch_set(double length, const Interval& radii, double zmin, double zmax, double window_lo,
                           double window_hi) {
  return segment_pitches(length, radii, zmin, zmax, window_lo, window_hi, 0.0);
}

bool image_contains(double boom_length, double rope_length, const Box& inflated, double theta3,
                    double theta4) {
  const double tip_z = boom_length * std::cos(theta3);
  if (tip_z < inflated.min.z() || tip_z - rope_length > inflated.max.z()) return false;
  const double rho = boom_length * std::sin(theta3);
  const Vector3 tip(rho * std::cos(theta4), rho * std::sin(theta4), 0.5 * (inflated.min.z() + inflated.max.z()));
  return signed_distance(inflated, tip) <= 0.0;
}

ImageGeometry image_geometry(double boom_length, double rope_length, double pitch_min,
                             double pitch_max, const Box& inflated) {
  ImageGeometry g;
  g.boom_length = boom_length;
  g.rope_length = rope_length;
  g.centre = 0.5 * (inflated.min.head<2>() + inflated.max.head<2>());
  g.half = 0.5 * (inflated.max.head<2>() - inflated.min.head<2>());
  g.cos_yaw = std::cos(inflated.yaw);
  g.sin_yaw = std::sin(inflated.yaw);
  const double zmin = inflated.min.z(), zmax = inflated.max.z();
  g.zmin = zmin;
  g.zmax = zmax;
  double lo = 0.0, hi = 0.0;
  g.window_empty = true;
  if (z_window(boom_length, rope_length, zmin, zmax, 0.0, lo, hi)) {
    g.window_lo = std::max(lo, pitch_min);
    g.window_hi = std::min(hi, pitch_max);
    g.window_empty = g.window_lo > g.window_hi;
  }
  if (z_window(boom_length, rope_length, zmin, zmax, kRoundingGuard, lo, hi)) {
    g.padded_window_lo = std::max(lo, pitch_min);
    g.padded_window_hi = std::min(hi, pitch_max);
  } else {
    g.padded_window_lo = 1.0;
    g.padded_window_hi = 0.0;
  }
  return g;
}

bool covers_vertical_axis(const ImageGeometry& image) {
  return inside_local(image, to_local(image, Vector2::Zero()));
}

Interval azimuth_interval(const ImageGeometry& image) {
  const double centre_azimuth = std::atan2(image.centre.y(), image.centre.x());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int sx = -1; sx <= 1; sx += 2) {
    for (int sy = -1; sy <= 1; sy += 2) {
      const Vector2 corner = to_world(image, Vector2(sx * image.half.x(), sy * image.half.y()));
      const double d = std::remainder(std::atan2(corner.y(), corner.x()) - centre_azimuth, 2.0 * kPi);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  }
  return {centre_azimuth + lo, centre_azimuth + hi};
}

bool ray_radii(const ImageGeometry& image, double theta4, Interval& radii) {
  const Vector2 origin = to_local(image, Vector2::Zero());
  const double c = std::cos(theta4), s = std::sin(theta4);
  const Vector2 direction(image.cos_yaw * c + image.sin_yaw * s, -image.sin_yaw * c + image.cos_yaw * s);
  double r_in = 0.0, r_out = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    const double o = origin(axis), d = direction(axis), h = image.half(axis);
    if (d == 0.0) {
      if (std::abs(o) > h) return false;
      continue;
    }
    const double t1 = (-h - o) / d, t2 = (h - o) / d;
    r_in = std::max(r_in, std::min(t1, t2));
    r_out = std::min(r_out, std::max(t1, t2));
  }
  if (r_in > r_out) return false;
  radii = {r_in, r_out};
  return true;
}

bool wedge_radii(const ImageGeometry& image, double a, double b, Interval& radii) {
  Vector2 polygon[8], clipped[8];
  int n = 0;
  polygon[n++] = to_world(image, Vector2(-image.half.x(), -image.half.y()));
  polygon[n++] = to_world(image, Vector2(image.half.x(), -image.half.y()));
  polygon[n++] = to_world(image, Vector2(image.half.x(), image.half.y()));
  polygon[n++] = to_world(image, Vector2(-image.half.x(), image.half.y()));
  const Vector2 da(std::cos(a), std::sin(a)), db(std::cos(b), std::sin(b));
  // Counter-clockwise of ray a and clockwise of ray b.
  n = clip(polygon, n, clipped, [&](const Vector2& p) { return da.x() * p.y() - da.y() * p.x(); });
  if (n == 0) return false;
  n = clip(clipped, n, polygon, [&](const Vector2& p) { return p.x() * db.y() - p.y() * db.x(); });
  if (n == 0) return false;
  double hi = 0.0, lo = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    hi = std::max(hi, polygon[i].norm());
    lo = std::min(lo, segment_distance_to_origin(polygon[i], polygon[(i + 1) % n]));
  }
  if (covers_vertical_axis(image)) lo = 0.0;
  radii = {lo, hi};
  return true;
}

PitchSet pitch_set(double boom_length, const Interval& radii, double window_lo, double window_hi) {
  PitchSet set;
  if (radii.lo > boom_length || radii.hi < radii.lo || window_lo > window_hi) return set;
  const double alpha = std::asin(std::clamp(radii.lo / boom_length, 0.0, 1.0));
  Interval candidates[2];
  int n = 0;
  if (radii.hi >= boom_length) {
    candidates[n++] = {alpha, kPi - alpha};
  } else {
    const double beta = std::asin(std::max(radii.hi, 0.0) / boom_length);
    candidates[n++] = {alpha, beta};
    candidates[n++] = {kPi - beta, kPi - alpha};
  }
  for (int i = 0; i < n; ++i) {
    const Interval clipped{std::max(candidates[i].lo, window_lo), std::min(candidates[i].hi, window_hi)};
    if (clipped.lo <= clipped.hi) set.interval[set.count++] = clipped;
  }
  return set;
}

PitchSet pitch_slice(const ImageGeometry& image, double theta4) {
  Interval radii;
  if (image.window_empty || !ray_radii(image, theta4, radii)) return {};
  if (image.body == ImageBody::segment)
    return segment_pitch_set(image.boom_length, radii, image.zmin, image.zmax, image.window_lo, image.window_hi);
  return pitch_set(image.boom_length, radii, image.window_lo, image.window_hi);
}

PitchSet column_cell(const ImageGeometry& image, double a, double b) {
  Interval radii;
  if (!wedge_radii(image, a, b, radii)) return {};
  if (image.body == ImageBody::segment) {
    PitchSet set = segment_pitches(image.boom_length, radii, image.zmin, image.zmax, image.padded_window_lo,
                                   image.padded_window_hi, kRoundingGuard);
    for (int i = 0; i < set.count; ++i) set.interval[i].lo -= kCellPadding, set.interval[i].hi += kCellPadding;
    return set;
  }
  const double guard = kRoundingGuard * image.boom_length;
  radii.lo = std::max(0.0, radii.lo * (1.0 - kRoundingGuard) - guard);
  radii.hi = radii.hi * (1.0 + kRoundingGuard) + guard;
  PitchSet set = pitch_set(image.boom_length, radii, image.padded_window_lo, image.padded_window_hi);
  for (int i = 0; i < set.count; ++i) {
    set.interval[i].lo -= kCellPadding;
    set.interval[i].hi += kCellPadding;
  }
  if (set.count == 2 && set.interval[0].hi >= set.interval[1].lo) {
    set.interval[0].hi = set.interval[1].hi;
    set.count = 1;
  }
  return set;
}

std::vector<Interval> yaw_slice(const ImageGeometry& image, double theta3) {
  if (image.body == ImageBody::segment) return segment_yaw_slice(image, theta3);
  std::vector<Interval> arcs;
  if (image.window_empty || theta3 < image.window_lo || theta3 > image.window_hi) return arcs;
  const double rho = image.boom_length * std::sin(theta3);
  const Vector2 origin = to_local(image, Vector2::Zero());
  // Azimuth in the rectangle's axes: t = theta4 - box yaw.
  const double box_yaw = std::atan2(image.sin_yaw, image.cos_yaw);
  auto inside = [&](double t) {
    return inside_local(image, origin + rho * Vector2(std::cos(t), std::sin(t)));
  };
  if (!(rho > 0.0)) {
    if (inside_local(image, origin)) arcs.push_back({-kPi, kPi});
    return arcs;
  }
  double crossings[8];
  int n = 0;
  for (int sign = -1; sign <= 1; sign += 2) {
    const double cx = (sign * image.half.x() - origin.x()) / rho;
    if (std::abs(cx) <= 1.0) {
      crossings[n++] = std::acos(cx);
      crossings[n++] = -std::acos(cx);
    }
    const double sy = (sign * image.half.y() - origin.y()) / rho;
    if (std::abs(sy) <= 1.0) {
      crossings[n++] = std::asin(sy);
      crossings[n++] = kPi - std::asin(sy);
    }
  }
  for (int i = 0; i < n; ++i) crossings[i] = crossings[i] - 2.0 * kPi * std::floor(crossings[i] / (2.0 * kPi));
  std::sort(crossings, crossings + n);
  if (n == 0) {
    if (inside(0.0)) arcs.push_back({-kPi, kPi});
    return arcs;
  }
  // Arcs between consecutive crossings (cyclically) whose midpoint lies inside.
  std::vector<Interval> local;
  for (int i = 0; i < n; ++i) {
    const double t0 = crossings[i];
    const double t1 = i + 1 < n ? crossings[i + 1] : crossings[0] + 2.0 * kPi;
    if (t1 - t0 <= 0.0) continue;
    if (inside(0.5 * (t0 + t1))) {
      if (!local.empty() && local.back().hi == t0) local.back().hi = t1;
      else local.push_back({t0, t1});
    }
  }
  if (local.size() >= 2 && local.back().hi == local.front().lo + 2.0 * kPi) {
    local.front().lo = local.back().lo - 2.0 * kPi;
    local.pop_back();
  }
  if (local.empty()) {
    // Only tangencies: single points on the boundary.
    for (int i = 0; i < n; ++i)
      if (inside(crossings[i])) local.push_back({crossings[i], crossings[i]});
  }
  for (const Interval& arc : local) {
    const double length = arc.hi - arc.lo;
    if (length >= 2.0 * kPi) {
      arcs.push_back({-kPi, kPi});
      continue;
    }
    double lo = std::remainder(arc.lo + box_yaw, 2.0 * kPi);
    if (lo >= kPi) lo -= 2.0 * kPi;
    arcs.push_back({lo, lo + length});
  }
  return arcs;
}

}  // namespace boomgov
