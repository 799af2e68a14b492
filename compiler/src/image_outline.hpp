#pragma once
// Private to the compiler: the true image of one copy as simple polygons whose union is its
// outline (for the figure and the areas), from the true theta3 extents at the column edges.

#include <vector>

#include "boomgov/compiler/obstacle_image.hpp"

namespace boomgov {

// Strips join the slices at consecutive column edges while they continue one-to-one; a column
// where the slices split, merge, start or end is refined into kOutlineRefinement sub-steps
// joined by trapezoids, so the outline misses at most w / kOutlineRefinement (theta4) at a tip.
inline constexpr int kOutlineRefinement = 16;
// Strip sides are thinned to this theta3 deviation before the union (a 1000-pixel figure shows
// 0.2 deg a pixel); points where a strip is narrower than 4 times it stay, so it stays simple.
inline constexpr double kOutlineDeviation = 5e-5;  // [rad]
std::vector<std::vector<Vector2>> image_strips(const ImageGeometry& image, long first_column,
                                               long last_column, double column_width);

}  // namespace boomgov
