#include "embedding_excess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace boomgov {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kNeighbourLines = 2;     // vertical candidates on lines i-2 .. i+2
constexpr double kInsideCell = 1e-7;   // keep the horizontal probe off the cell's ends [rad]

// Sorted, merged union of the obstacles' theta3 slices at theta4.
std::vector<Interval> union_slice(const std::vector<std::size_t>& obstacles,
                                  const std::vector<ImageGeometry>& images, double theta4) {
  std::vector<Interval> all;
  for (std::size_t o : obstacles) {
    const PitchSet s = pitch_slice(images[o], theta4);
    for (int i = 0; i < s.count; ++i) all.push_back(s.interval[static_cast<std::size_t>(i)]);
  }
  std::sort(all.begin(), all.end(), [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  std::vector<Interval> merged;
  for (const Interval& v : all) {
    if (!merged.empty() && v.lo <= merged.back().hi) merged.back().hi = std::max(merged.back().hi, v.hi);
    else merged.push_back(v);
  }
  return merged;
}

double distance_to(const std::vector<Interval>& set, double x) {
  double d = kInfinity;
  for (const Interval& v : set) d = std::min(d, x < v.lo ? v.lo - x : (x > v.hi ? x - v.hi : 0.0));
  return d;
}

// Distance from theta4 to yaw arcs given in [-pi, pi) + length, periodically.
double yaw_distance(const std::vector<Interval>& arcs, double theta4) {
  double d = kInfinity;
  for (const Interval& arc : arcs) {
    const double mid = 0.5 * (arc.lo + arc.hi);
    const double k0 = std::round((theta4 - mid) / kTwoPi);
    for (double k = k0 - 1; k <= k0 + 1; k += 1.0) {
      const double lo = arc.lo + k * kTwoPi, hi = arc.hi + k * kTwoPi;
      d = std::min(d, theta4 < lo ? lo - theta4 : (theta4 > hi ? theta4 - hi : 0.0));
    }
  }
  return d;
}

// theta3 range of a convex polygon on the line theta4 = y; false if it misses.
bool polygon_slice(const std::vector<Vector2>& vertices, double y, double& lo, double& hi) {
  lo = kInfinity;
  hi = -kInfinity;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vector2& p = vertices[i];
    const Vector2& q = vertices[(i + 1) % vertices.size()];
    if (p.y() == y) {
      lo = std::min(lo, p.x());
      hi = std::max(hi, p.x());
    }
    if ((p.y() < y && y < q.y()) || (q.y() < y && y < p.y())) {
      const double x = p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y());
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  return lo <= hi;
}

}  // namespace

double piece_excess(const std::vector<Vector2>& vertices, const std::vector<Cell>& cells,
                    const std::vector<std::size_t>& obstacles,
                    const std::vector<ImageGeometry>& images, double column_width) {
  if (vertices.empty()) return 0.0;
  const double step = 0.5 * column_width;
  double y_lo = kInfinity, y_hi = -kInfinity;
  for (const Vector2& v : vertices) {
    y_lo = std::min(y_lo, v.y());
    y_hi = std::max(y_hi, v.y());
  }
  const long i0 = static_cast<long>(std::ceil(y_lo / step)), i1 = static_cast<long>(std::floor(y_hi / step));
  if (i1 < i0) return 0.0;
  // Image slices on the lines i0 - 2 .. i1 + 2.
  std::vector<std::vector<Interval>> slices;
  for (long i = i0 - kNeighbourLines; i <= i1 + kNeighbourLines; ++i)
    slices.push_back(union_slice(obstacles, images, static_cast<double>(i) * step));
  auto slice_at = [&](long i) -> const std::vector<Interval>& {
    return slices[static_cast<std::size_t>(i - i0 + kNeighbourLines)];
  };
  std::vector<Cell> sorted = cells;
  std::sort(sorted.begin(), sorted.end(), [](const Cell& a, const Cell& b) { return a.column < b.column; });

  double worst = 0.0;
  std::vector<double> queries;
  for (long i = i0; i <= i1; ++i) {
    const double y = static_cast<double>(i) * step;
    double lo = 0.0, hi = 0.0;
    if (!polygon_slice(vertices, y, lo, hi)) continue;
    const std::vector<Interval>& here = slice_at(i);
    queries = {lo, hi};
    for (std::size_t k = 0; k + 1 < here.size(); ++k) {
      const double u = here[k].hi, v = here[k + 1].lo;
      if (u < hi && v > lo) queries.push_back(std::clamp(0.5 * (u + v), lo, hi));
    }
    // The columns this line belongs to (two on a column edge) and their neighbours: the hull
    // tolerance holds against the cells of neighbouring columns.
    const long column_hi = floor_div(i, 2) + 1, column_lo = ((i % 2 == 0) ? column_hi - 2 : column_hi - 1) - 1;
    const auto first = std::lower_bound(sorted.begin(), sorted.end(), column_lo,
                                        [](const Cell& c, long k) { return c.column < k; });
    // Only the largest estimate matters: a sample stops as soon as it is known not to raise it.
    for (double x : queries) {
      double d = distance_to(here, x);
      for (long m = -kNeighbourLines; m <= kNeighbourLines && d > worst; ++m) {
        if (m == 0) continue;
        d = std::min(d, std::hypot(static_cast<double>(m) * step, distance_to(slice_at(i + m), x)));
      }
      auto probe = [&](std::size_t obstacle, double x_probe) {
        if (d <= worst || std::abs(x_probe - x) >= d) return;
        const double dy = yaw_distance(yaw_slice(images[obstacle], x_probe), y);
        d = std::min(d, std::hypot(x_probe - x, dy));
      };
      for (std::size_t o : obstacles) probe(o, x);
      for (auto c = first; c != sorted.end() && c->column <= column_hi; ++c) {
        const double cell_lo = c->lo + kCellPadding + kInsideCell, cell_hi = c->hi - kCellPadding - kInsideCell;
        probe(c->obstacle, cell_lo <= cell_hi ? std::clamp(x, cell_lo, cell_hi) : 0.5 * (c->lo + c->hi));
      }
      worst = std::max(worst, d);
    }
  }
  return worst;
}

}  // namespace boomgov
