#pragma once
// Private to the compiler: convex hulls of cell runs (CGAL, Epick: hulls only need exact
// predicates) and how far a hull stands outside the cells it covers.

#include <cstddef>
#include <vector>

#include "boomgov/runtime/crane_model.hpp"
#include "image_columns.hpp"

namespace boomgov {

// Extreme points, counter-clockwise (x = theta3, y = theta4); exact orientation predicates, so
// no repeated or collinear vertices.
std::vector<Vector2> convex_hull(const std::vector<Vector2>& points);

// Largest theta3 distance of a point of the hull from the cells in its column (+inf where a
// column the hull spans has none). The hull's vertices lie on column edges, so its slice ends are
// linear inside a column and the column edges bound them.
double hull_excess(const std::vector<Vector2>& hull, std::vector<Cell> cells, double column_width);

// Consecutive cells chain[first, first + count) whose hull stands at most `tolerance` outside
// them.
struct Run {
  std::size_t first = 0, count = 0;
  std::vector<Vector2> hull;
};
// Greedy: each run grows as far as the tolerance allows (doubling, then bisection, which is
// valid because a longer run's hull contains a shorter one's).
std::vector<Run> split_into_runs(const Chain& chain, double column_width, double tolerance);

// The corners of the cells, the points a run's hull is built from.
void append_corners(const Cell& cell, double column_width, std::vector<Vector2>& points);

}  // namespace boomgov
