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

double hull_excess(const std::vector<Vector2>& hull, std::vector<Cell> cells, double column_width) {
  if (hull.empty() || cells.empty()) return kInfinity;
  std::sort(cells.begin(), cells.end(), [](const Cell& p, const Cell& q) {
    return p.column != q.column ? p.column < q.column : p.lo < q.lo;
  });
  const long c0 = cells.front().column, c1 = cells.back().column;
  const std::size_t edges = static_cast<std::size_t>(c1 - c0 + 2);
  std::vector<double> slice_lo(edges, kInfinity), slice_hi(edges, -kInfinity);
  auto edge_of = [&](double y) {
    const long j = std::lround(y / column_width) - c0;
    return static_cast<std::size_t>(std::clamp<long>(j, 0, static_cast<long>(edges) - 1));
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
  double excess = 0.0;
  std::size_t i = 0;
  for (long k = c0; k <= c1; ++k) {
    const std::size_t j = static_cast<std::size_t>(k - c0);
    const double lo = std::min(slice_lo[j], slice_lo[j + 1]);
    const double hi = std::max(slice_hi[j], slice_hi[j + 1]);
    if (lo > hi) continue;  // the hull does not reach this column
    if (i >= cells.size() || cells[i].column != k) return kInfinity;
    // Union of the column's cells, bottom to top; the hull's slice over the whole column lies
    // in [lo, hi].
    double bottom = cells[i].lo, top = cells[i].hi;
    excess = std::max(excess, bottom - lo);
    for (++i; i < cells.size() && cells[i].column == k; ++i) {
      if (cells[i].lo > top) {
        const double u = std::max(top, lo), v = std::min(cells[i].lo, hi);
        if (u < v) {
          const double mid = std::clamp(0.5 * (top + cells[i].lo), u, v);
          excess = std::max(excess, std::min(mid - top, cells[i].lo - mid));
        }
      }
      top = std::max(top, cells[i].hi);
    }
    excess = std::max(excess, hi - top);
  }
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
