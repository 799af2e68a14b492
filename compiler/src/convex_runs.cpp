// The only CGAL in here is the 2D convex hull with the Epick kernel.
#include "convex_runs.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

namespace boomgov {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_2;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

std::vector<Vector2> convex_hull(const std::vector<Vector2>& points) {
  std::vector<Point> in, out;
  in.reserve(points.size());
  for (const Vector2& p : points) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
  std::vector<Vector2> hull;
  hull.reserve(out.size());
  for (const Point& p : out) hull.emplace_back(p.x(), p.y());
  return hull;
}

void append_corners(const Cell& cell, double column_width, std::vector<Vector2>& points) {
  const double a = static_cast<double>(cell.column) * column_width;
  const double b = static_cast<double>(cell.column + 1) * column_width;
  points.emplace_back(cell.lo, a);
  points.emplace_back(cell.hi, a);
  points.emplace_back(cell.hi, b);
  points.emplace_back(cell.lo, b);
}

double hull_excess(const std::vector<Vector2>& hull, const std::vector<Cell>& cells, double column_width) {
  if (hull.empty() || cells.empty()) return kInfinity;
  const long c0 = cells.front().column, c1 = cells.back().column;
  const std::size_t columns = static_cast<std::size_t>(c1 - c0 + 1);
  // The hull's theta3 slice at each column edge j (theta4 = (c0 + j) w).
  std::vector<double> slice_lo(columns + 1, kInfinity), slice_hi(columns + 1, -kInfinity);
  auto edge_of = [&](double y) {
    const long j = std::lround(y / column_width) - c0;
    return static_cast<std::size_t>(std::clamp<long>(j, 0, static_cast<long>(columns)));
  };
  auto update = [&](std::size_t j, double x) {
    slice_lo[j] = std::min(slice_lo[j], x);
    slice_hi[j] = std::max(slice_hi[j], x);
  };
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2& p = hull[i];
    const Vector2& q = hull[(i + 1) % hull.size()];
    const std::size_t jp = edge_of(p.y()), jq = edge_of(q.y());
    update(jp, p.x());
    for (std::size_t j = std::min(jp, jq) + 1; j < std::max(jp, jq); ++j) {
      const double y = static_cast<double>(c0 + static_cast<long>(j)) * column_width;
      update(j, p.x() + (y - p.y()) * (q.x() - p.x()) / (q.y() - p.y()));
    }
  }
  // Extent of each column's cells, and the gaps between them.
  std::vector<double> bottom(columns, kInfinity), top(columns, -kInfinity);
  double excess = 0.0;
  for (std::size_t i = 0; i < cells.size();) {
    const long k = cells[i].column;
    const std::size_t t = static_cast<std::size_t>(k - c0);
    const double lo = std::min(slice_lo[t], slice_lo[t + 1]), hi = std::max(slice_hi[t], slice_hi[t + 1]);
    bottom[t] = cells[i].lo;
    top[t] = cells[i].hi;
    for (++i; i < cells.size() && cells[i].column == k; ++i) {
      if (cells[i].lo > top[t]) {
        const double u = std::max(top[t], lo), v = std::min(cells[i].lo, hi);
        if (u < v) {
          const double mid = std::clamp(0.5 * (top[t] + cells[i].lo), u, v);
          excess = std::max(excess, std::min(mid - top[t], cells[i].lo - mid));
        }
      }
      top[t] = std::max(top[t], cells[i].hi);
    }
  }
  for (std::size_t j = 0; j <= columns; ++j) {
    if (slice_lo[j] > slice_hi[j]) continue;
    double edge_bottom = kInfinity, edge_top = -kInfinity;
    for (std::size_t t : {j - 1, j}) {  // j - 1 wraps to a huge value for j = 0
      if (t >= columns) continue;
      edge_bottom = std::min(edge_bottom, bottom[t]);
      edge_top = std::max(edge_top, top[t]);
    }
    if (edge_bottom > edge_top) return kInfinity;
    excess = std::max({excess, slice_hi[j] - edge_top, edge_bottom - slice_lo[j]});
  }
  for (std::size_t t = 0; t < columns; ++t)
    if (bottom[t] > top[t] && (slice_lo[t] <= slice_hi[t] || slice_lo[t + 1] <= slice_hi[t + 1])) return kInfinity;
  return excess;
}

std::vector<Run> split_into_runs(const Chain& chain, double column_width, double tolerance) {
  std::vector<Run> runs;
  std::vector<Vector2> points;
  auto hull_of = [&](std::size_t first, std::size_t count) {
    points.clear();
    for (std::size_t i = first; i < first + count; ++i) append_corners(chain[i], column_width, points);
    return convex_hull(points);
  };
  auto fits = [&](std::size_t first, std::size_t count, std::vector<Vector2>& hull) {
    hull = hull_of(first, count);
    const std::vector<Cell> cells(chain.begin() + static_cast<long>(first),
                                  chain.begin() + static_cast<long>(first + count));
    return hull_excess(hull, cells, column_width) <= tolerance;
  };
  const std::size_t n = chain.size();
  std::size_t start = 0;
  while (start < n) {
    const std::size_t left = n - start;
    std::size_t good = 1, bad = left + 1;
    std::vector<Vector2> good_hull = hull_of(start, 1), hull;
    for (std::size_t count = 2;; count *= 2) {
      const std::size_t c = std::min(count, left);
      if (c <= good) break;
      if (fits(start, c, hull)) {
        good = c;
        good_hull = std::move(hull);
      } else {
        bad = c;
        break;
      }
    }
    while (bad - good > 1 && good < left) {
      const std::size_t mid = good + (bad - good) / 2;
      if (fits(start, mid, hull)) {
        good = mid;
        good_hull = std::move(hull);
      } else {
        bad = mid;
      }
    }
    runs.push_back({start, good, std::move(good_hull)});
    start += good;
  }
  return runs;
}

}  // namespace boomgov
