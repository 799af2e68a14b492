#pragma once
// Private to the compiler: how far a convex piece stands outside the image it covers, measured.

#include <cstddef>
#include <vector>

#include "boomgov/compiler/obstacle_image.hpp"
#include "image_columns.hpp"

namespace boomgov {

// Largest distance in the (theta3, theta4) plane from the piece's boundary, and from the middle
// of any image hole the piece spans, to the union of the images of `obstacles` (indices into
// `images`). Sampled on theta4 lines every w / 2; at each sample the distance is an upper
// estimate: the nearest of the image points found on the neighbouring lines (vertically) and on
// the theta3 lines through the sample and through the nearest point of the cells of its column
// and the two next to it (horizontally). That last probe makes the estimate at most
// sqrt(e^2 + (2 w)^2), e the hull's excess over its cells (convex_runs.hpp).
double piece_excess(const std::vector<Vector2>& vertices, const std::vector<Cell>& cells,
                    const std::vector<std::size_t>& obstacles,
                    const std::vector<ImageGeometry>& images, double column_width);

}  // namespace boomgov
