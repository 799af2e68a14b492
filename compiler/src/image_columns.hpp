#pragma once
// Private to the compiler: an obstacle image cut into yaw columns, each carrying the exact outer
// bound of the image over it (a "cell"), and the cells grouped into connected chains.

#include <cstddef>
#include <vector>

#include "boomgov/compiler/obstacle_image.hpp"

namespace boomgov {

// Column k covers theta4 in [k w, (k + 1) w]; its cell is theta3 in [lo, hi] (padded).
struct Cell {
  long column = 0;
  double lo = 0.0, hi = 0.0;
  std::size_t obstacle = 0;
};
// Consecutive columns, one cell each.
using Chain = std::vector<Cell>;

// Cells of columns first..last. A chain continues from one column to the next while its cell
// overlaps exactly one cell there and that cell overlaps only it; splits, merges and gaps
// (an image with holes, or several components) start new chains.
std::vector<Chain> cell_chains(const ImageGeometry& image, long first_column, long last_column,
                               double column_width, std::size_t obstacle);

inline bool overlaps(double lo1, double hi1, double lo2, double hi2) {
  return lo1 <= hi2 && lo2 <= hi1;
}

// floor(a / b) for b > 0 on integers.
inline long floor_div(long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace boomgov
