#pragma once
// Private to the compiler: the Boolean operations of the tangent embedding, done by CGAL with
// the exact kernel (Epeck; inexact constructions give wrong Boolean results, CGAL issues 4349,
// 6164). Plain data at the seam.

#include <vector>

#include "boomgov/compiler/tangent_embedding.hpp"

namespace boomgov {

// Union of simple polygons (either orientation; degenerate ones are skipped) as polygons with
// holes (outer counter-clockwise, holes clockwise).
std::vector<ImageOutline> polygon_union(const std::vector<std::vector<Vector2>>& polygons);

// Area of the union of simple polygons.
double union_area(const std::vector<std::vector<Vector2>>& polygons);

// Signed area (positive counter-clockwise).
double signed_area(const std::vector<Vector2>& polygon);

}  // namespace boomgov
