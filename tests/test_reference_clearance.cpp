// reference_clearance (boomgov/runtime/reference_clearance.hpp): the distance in the plane of
// v = (theta3, theta4) from a reference to the nearest constraint, on an artifact built here
// whose distances follow from the geometry: half-planes with and without a (theta3, theta4) part,
// one of them not normalised, and a unit square written as compile_site writes a polygon.
#include <gtest/gtest.h>

#include <limits>

#include "boomgov/runtime/reference_clearance.hpp"

namespace boomgov {
namespace {

LinearConstraint half_plane(ConstraintKind kind, int index, double sign, double d) {
  LinearConstraint c;
  c.kind = kind;
  c.beta(index) = sign;
  c.d = d;
  return c;
}

// The square [2, 3] x [0, 1], counter-clockwise; edge i keeps v outside across v_i -> v_i+1:
// beta = -outward normal, d = beta^T v_i (compile_site.cpp, add_polygon).
void add_square(Artifact& a) {
  PolygonConstraint p;
  p.obstacles = {"wall"};
  p.vertices = {Vector2(2, 0), Vector2(3, 0), Vector2(3, 1), Vector2(2, 1)};
  for (std::size_t i = 0; i < 4; ++i) {
    const Vector2 t = p.vertices[(i + 1) % 4] - p.vertices[i];
    const Vector2 beta_v = -Vector2(t(1), -t(0)).normalized();
    LinearConstraint c;
    c.beta(2) = beta_v(0), c.beta(3) = beta_v(1);
    c.d = beta_v.dot(p.vertices[i]);
    p.edges.push_back(static_cast<int>(a.edges.size()));
    a.edges.push_back(c);
  }
  a.polygons.push_back(p);
}

Artifact test_artifact() {
  Artifact a;
  a.constraints.push_back(half_plane(ConstraintKind::swing, 0, 1.0, 0.01));     // no v part: never the nearest
  a.constraints.push_back(half_plane(ConstraintKind::pitch_max, 2, 1.0, 5.0));  // theta3 <= 5
  a.constraints.push_back(half_plane(ConstraintKind::yaw_min, 3, -1.0, 0.5));   // theta4 >= -0.5
  LinearConstraint scaled = half_plane(ConstraintKind::yaw_max, 3, 2.0, 3.0);   // 2 theta4 <= 3: theta4 <= 1.5
  a.constraints.push_back(scaled);
  add_square(a);
  return a;
}

TEST(ReferenceClearance, IsTheNearestSignedDistanceInThePlaneOfV) {
  const Artifact a = test_artifact();
  ReferenceClearance c = reference_clearance(a, Vector2(0.5, -0.3));
  EXPECT_DOUBLE_EQ(c.distance, 0.2);  // theta4 >= -0.5
  EXPECT_EQ(c.nearest, 2);
  c = reference_clearance(a, Vector2(0.5, 1.2));
  EXPECT_DOUBLE_EQ(c.distance, 0.3);  // (3 - 2 * 1.2) / 2: a beta that is not a unit vector
  EXPECT_EQ(c.nearest, 3);
  c = reference_clearance(a, Vector2(1.6, 0.5));
  EXPECT_DOUBLE_EQ(c.distance, 0.4);  // left of the square: its polygon, numbered after the 4 constraints
  EXPECT_EQ(c.nearest, 4);
}

TEST(ReferenceClearance, IsNegativeOutsideTheAdmissibleSet) {
  const Artifact a = test_artifact();
  ReferenceClearance c = reference_clearance(a, Vector2(2.25, 0.5));  // inside the square, 0.25 from its left edge
  EXPECT_DOUBLE_EQ(c.distance, -0.25);
  EXPECT_EQ(c.nearest, 4);
  c = reference_clearance(a, Vector2(5.5, 0.5));  // beyond pitch_max
  EXPECT_DOUBLE_EQ(c.distance, -0.5);
  EXPECT_EQ(c.nearest, 1);
}

TEST(ReferenceClearance, TheFirstOfEqualDistancesAndNoneWithoutABound) {
  Artifact a = test_artifact();
  EXPECT_EQ(reference_clearance(a, Vector2(0.5, 0.5)).nearest, 2);  // yaw_min and yaw_max both 1.0 away
  a.constraints.resize(1);  // the swing bound only: nothing bounds v
  a.edges.clear(), a.polygons.clear();
  const ReferenceClearance none = reference_clearance(a, Vector2(0.5, 0.5));
  EXPECT_EQ(none.distance, std::numeric_limits<double>::infinity());
  EXPECT_EQ(none.nearest, -1);
}

}  // namespace
}  // namespace boomgov
