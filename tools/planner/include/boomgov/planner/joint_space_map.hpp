#pragma once
// The free space a planner searches: applied references v = (theta3, theta4) at which the crane
// at rest satisfies every compiled constraint - the pitch, ground and yaw half-planes and
// outside every convex polygon of the tangent embedding - optionally with a clearance, and
// optionally outside the true joint-space images too. Segments are checked exactly against the
// half-planes and polygons (convex), by sampling against the true images.
//
// No OMPL here: the planner adapts this to its state space, the tests compare it with the
// runtime's ConstraintSet.

#include <vector>

#include "boomgov/runtime/artifact.hpp"

namespace boomgov::planner {

struct JointSpaceOptions {
  double clearance = 0.0;             // required distance from every constraint boundary [rad]
  bool true_images = false;           // also refuse v inside an obstacle's exact image
  double image_step = 0.25 * 3.14159265358979323846 / 180.0;  // sampling of segments for it [rad]
};

struct JointSpaceBounds {
  double theta3_min = 0.0, theta3_max = 0.0, theta4_min = 0.0, theta4_max = 0.0;  // [rad]
};

class JointSpaceMap {
 public:
  JointSpaceMap(const Artifact& artifact, const JointSpaceOptions& options);

  // The box the planner samples: pitch limits, the yaw span of the yaw constraints.
  const JointSpaceBounds& bounds() const { return bounds_; }
  const JointSpaceOptions& options() const { return options_; }

  // Distance from v to the nearest constraint boundary (half-plane or polygon), 0 when v
  // violates one; the true images are not counted.
  double clearance(const Vector2& v) const noexcept;
  bool valid(const Vector2& v) const noexcept;
  // Whether every point of the segment a-b is valid.
  bool segment_valid(const Vector2& a, const Vector2& b) const noexcept;
  // Largest fraction f in [0, 1] such that a + t (b - a) is valid for every t <= f (bisection to
  // 1e-6 of the segment); -1 if a itself is invalid.
  double valid_fraction(const Vector2& a, const Vector2& b) const noexcept;

  struct HalfPlane {
    Vector2 normal = Vector2::Zero();  // unit, pointing out of the admissible side
    double offset = 0.0;               // admissible: normal . v <= offset
  };
  struct Polygon {
    std::vector<Vector2> vertices;  // counter-clockwise
    Vector2 low = Vector2::Zero(), high = Vector2::Zero();  // bounding box
  };
  const std::vector<HalfPlane>& half_planes() const { return half_planes_; }
  const std::vector<Polygon>& polygons() const { return polygons_; }

 private:
  double segment_clearance(const Vector2& a, const Vector2& b) const noexcept;
  bool in_true_image(const Vector2& v) const noexcept;

  JointSpaceOptions options_;
  JointSpaceBounds bounds_;
  std::vector<HalfPlane> half_planes_;
  std::vector<Polygon> polygons_;
  std::vector<Box> inflated_;  // for the true images
  // The bodies' true images: the boom and ballast arm are segments of `length` from the pivot,
  // the hook block a rope of length 0 at the tip (docs/compiler.md s.1b).
  struct BodyBox {
    Box grown;
    double length = 0.0;
    bool segment = true;
  };
  std::vector<BodyBox> body_boxes_;
  double boom_length_ = 0.0, rope_length_ = 0.0;
};

}  // namespace boomgov::planner
