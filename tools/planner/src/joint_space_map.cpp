#include "boomgov/planner/joint_space_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "boomgov/compiler/obstacle_image.hpp"

namespace boomgov::planner {
namespace {

double cross(const Vector2& a, const Vector2& b) { return a(0) * b(1) - a(1) * b(0); }

double point_segment_distance(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 d = b - a;
  const double n = d.squaredNorm();
  const double f = n > 0.0 ? std::clamp((p - a).dot(d) / n, 0.0, 1.0) : 0.0;
  return (a + f * d - p).norm();
}

// Whether the closed segments p-q and a-b meet.
bool segments_meet(const Vector2& p, const Vector2& q, const Vector2& a, const Vector2& b) {
  const double d1 = cross(q - p, a - p), d2 = cross(q - p, b - p);
  const double d3 = cross(b - a, p - a), d4 = cross(b - a, q - a);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return point_segment_distance(a, p, q) == 0.0 || point_segment_distance(b, p, q) == 0.0 ||
         point_segment_distance(p, a, b) == 0.0 || point_segment_distance(q, a, b) == 0.0;
}

bool inside_convex(const JointSpaceMap::Polygon& poly, const Vector2& v) {
  const std::size_t n = poly.vertices.size();
  for (std::size_t i = 0; i < n; ++i)
    if (cross(poly.vertices[(i + 1) % n] - poly.vertices[i], v - poly.vertices[i]) < 0.0) return false;
  return true;
}

// Distance between the segment a-b and a convex polygon, 0 when they meet.
double segment_polygon_distance(const JointSpaceMap::Polygon& poly, const Vector2& a, const Vector2& b) {
  if (inside_convex(poly, a) || inside_convex(poly, b)) return 0.0;
  const std::size_t n = poly.vertices.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2& p = poly.vertices[i];
    const Vector2& q = poly.vertices[(i + 1) % n];
    if (segments_meet(a, b, p, q)) return 0.0;
    best = std::min({best, point_segment_distance(a, p, q), point_segment_distance(b, p, q),
                     point_segment_distance(p, a, b), point_segment_distance(q, a, b)});
  }
  return best;
}

}  // namespace

JointSpaceMap::JointSpaceMap(const Artifact& artifact, const JointSpaceOptions& options) : options_(options) {
  boom_length_ = artifact.crane.boom_length;
  rope_length_ = artifact.crane.rope_length;
  bounds_ = {artifact.limits.theta3_min, artifact.limits.theta3_max, -2.0 * std::numbers::pi, 2.0 * std::numbers::pi};
  // At rest (swing and rates zero) a constraint beta^T x <= d acts on v through beta's theta3,
  // theta4 entries only (state order: theta1, theta2, theta3, theta4, rates).
  for (const LinearConstraint& c : artifact.constraints) {
    const Vector2 beta_v(c.beta(2), c.beta(3));
    const double norm = beta_v.norm();
    if (norm <= 0.0) continue;
    half_planes_.push_back({beta_v / norm, c.d / norm});
    if (c.kind == ConstraintKind::yaw_min) bounds_.theta4_min = -c.d;
    if (c.kind == ConstraintKind::yaw_max) bounds_.theta4_max = c.d;
  }
  for (const PolygonConstraint& p : artifact.polygons) {
    Polygon poly;
    poly.vertices = p.vertices;
    poly.low = poly.high = p.vertices.front();
    for (const Vector2& v : p.vertices) {
      poly.low = poly.low.cwiseMin(v);
      poly.high = poly.high.cwiseMax(v);
    }
    polygons_.push_back(std::move(poly));
  }
  for (const ObstacleRecord& o : artifact.obstacles)
    if (!o.dropped) inflated_.push_back(o.inflated);
  for (const BodyImageRecord& b : artifact.body_images_list)
    body_boxes_.push_back({b.grown, b.family == ImageFamily::ballast_arm ? artifact.crane.ballast_length : boom_length_,
                           b.family != ImageFamily::hook_block});
}

double JointSpaceMap::clearance(const Vector2& v) const noexcept { return segment_clearance(v, v); }

double JointSpaceMap::segment_clearance(const Vector2& a, const Vector2& b) const noexcept {
  double best = std::numeric_limits<double>::infinity();
  // A half-plane is convex: the segment's worst point is an end point.
  for (const HalfPlane& h : half_planes_)
    best = std::min(best, std::max(std::min(h.offset - h.normal.dot(a), h.offset - h.normal.dot(b)), 0.0));
  const Vector2 low = a.cwiseMin(b), high = a.cwiseMax(b);
  for (const Polygon& poly : polygons_) {
    // Farther than `best` along an axis already: cannot lower it.
    if ((poly.low - high).maxCoeff() >= best || (low - poly.high).maxCoeff() >= best) continue;
    best = std::min(best, segment_polygon_distance(poly, a, b));
    if (best <= 0.0) return 0.0;
  }
  return best;
}

bool JointSpaceMap::in_true_image(const Vector2& v) const noexcept {
  for (const Box& box : inflated_)
    if (image_contains(boom_length_, rope_length_, box, v(0), v(1))) return true;
  for (const BodyBox& b : body_boxes_)
    if (b.segment ? segment_image_contains(b.length, b.grown, v(0), v(1)) : image_contains(b.length, 0.0, b.grown, v(0), v(1)))
      return true;
  return false;
}

bool JointSpaceMap::valid(const Vector2& v) const noexcept {
  if (!v.allFinite() || v(0) < bounds_.theta3_min || v(0) > bounds_.theta3_max || v(1) < bounds_.theta4_min ||
      v(1) > bounds_.theta4_max)
    return false;
  const double c = clearance(v);
  if (c <= 0.0 || c < options_.clearance) return false;
  return !options_.true_images || !in_true_image(v);
}

bool JointSpaceMap::segment_valid(const Vector2& a, const Vector2& b) const noexcept {
  if (!valid(a) || !valid(b)) return false;
  const double c = segment_clearance(a, b);
  if (c <= 0.0 || c < options_.clearance) return false;
  if (options_.true_images) {
    const int steps = static_cast<int>(std::ceil((b - a).norm() / options_.image_step));
    for (int i = 1; i < steps; ++i)
      if (in_true_image(a + (static_cast<double>(i) / steps) * (b - a))) return false;
  }
  return true;
}

double JointSpaceMap::valid_fraction(const Vector2& a, const Vector2& b) const noexcept {
  if (!valid(a)) return -1.0;
  if (segment_valid(a, b)) return 1.0;
  double lo = 0.0, hi = 1.0;
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    if (segment_valid(a, a + mid * (b - a))) lo = mid;
    else hi = mid;
  }
  return lo;
}

}  // namespace boomgov::planner
