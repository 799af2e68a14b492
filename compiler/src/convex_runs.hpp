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

// How far (theta3) a convex polygon over cells stands outside them, measured where it cannot
// mislead on a steep image boundary: at each column edge, the polygon's slice against the union
// of the two cells that share that edge (a staircase of cells has its hull's chord through the
// outer corners); at a vertex inside column k, against the cells of columns k-1..k+1; inside a
// column, gaps between its cells (merged obstacles) against the polygon's whole slice over the
// column. +inf where the polygon spans a column without cells. Cells sorted by column and lo.
//
// Between those points the polygon's slice ends are linear, so a polygon point in column k is
// within `excess` (theta3) of the cells of columns k-1..k+1, whose union is an interval on a
// chain, and a cell point is within one column (theta4) of the image: the piece stands at most
// sqrt(excess^2 + (2 w)^2) outside the image.
double hull_excess(const std::vector<Vector2>& hull, const std::vector<Cell>& cells, double column_width);

// Fewer vertices, growing only outward: an edge goes when its two neighbours, extended, meet
// with the result still within `tolerance` of the cells (as hull_excess measures it); the least
// outward step first. Returns a counter-clockwise convex polygon containing the input.
std::vector<Vector2> simplify_outward(const std::vector<Vector2>& polygon, const std::vector<Cell>& cells,
                                      double column_width, double tolerance);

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
