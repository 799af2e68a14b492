// The only CGAL in here is the 2D convex hull with the Epick kernel.
#include "convex_runs.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <queue>
#include <array>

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

namespace {

// The cells' theta3 extent per column, and what hull_excess compares against.
class CellEnvelope {
 public:
  CellEnvelope(const std::vector<Cell>& cells, double column_width)
      : w_(column_width), c0_(cells.front().column), c1_(cells.back().column),
        bottom_(static_cast<std::size_t>(c1_ - c0_ + 1), kInfinity),
        top_(static_cast<std::size_t>(c1_ - c0_ + 1), -kInfinity) {
    for (const Cell& c : cells) {
      const std::size_t t = static_cast<std::size_t>(c.column - c0_);
      bottom_[t] = std::min(bottom_[t], c.lo);
      top_[t] = std::max(top_[t], c.hi);
    }
  }
  long first_column() const { return c0_; }
  long last_column() const { return c1_; }
  // Column edge index of y (theta4 = j w) when y lies on one, up to rounding.
  bool on_edge(double y, long& j) const {
    const double r = y / w_;
    j = std::lround(r);
    return std::abs(r - static_cast<double>(j)) <= kEdgeSnap;
  }
  long column_of(double y) const { return static_cast<long>(std::floor(y / w_)); }
  bool covers_y(double y) const {
    const double r = y / w_;
    return r >= static_cast<double>(c0_) - kEdgeSnap && r <= static_cast<double>(c1_ + 1) + kEdgeSnap;
  }
  double edge_y(long j) const { return static_cast<double>(j) * w_; }
  // Allowed theta3 range (before the tolerance) on column edge j, and inside column k.
  Interval at_edge(long j) const { return over(j - 1, j); }
  Interval inside(long k) const { return over(k - 1, k + 1); }
  // The distance by which x stands outside an allowed range (+inf for an empty range).
  static double outside(const Interval& allowed, double x) {
    if (allowed.lo > allowed.hi) return kInfinity;
    return std::max({0.0, x - allowed.hi, allowed.lo - x});
  }

 private:
  static constexpr double kEdgeSnap = 1e-7;  // of a column width
  Interval over(long k0, long k1) const {
    Interval r{kInfinity, -kInfinity};
    for (long k = std::max(k0, c0_); k <= std::min(k1, c1_); ++k) {
      const std::size_t t = static_cast<std::size_t>(k - c0_);
      if (bottom_[t] > top_[t]) return {kInfinity, -kInfinity};  // a hole in the cover
      r.lo = std::min(r.lo, bottom_[t]);
      r.hi = std::max(r.hi, top_[t]);
    }
    return r;
  }
  double w_;
  long c0_, c1_;
  std::vector<double> bottom_, top_;
};

// Largest excess of the segment p -> q (endpoints excluded) at the column edges it crosses.
double segment_excess(const CellEnvelope& env, const Vector2& p, const Vector2& q) {
  if (p.y() == q.y()) return 0.0;
  const Vector2& a = p.y() < q.y() ? p : q;
  const Vector2& b = p.y() < q.y() ? q : p;
  // Outside the cells' columns altogether (an extension that runs off): nothing covers it.
  if (!env.covers_y(a.y()) || !env.covers_y(b.y())) return kInfinity;
  long ja = 0, jb = 0;
  if (!env.on_edge(a.y(), ja)) ja = env.column_of(a.y());
  if (!env.on_edge(b.y(), jb)) jb = env.column_of(b.y()) + 1;
  double excess = 0.0;
  for (long j = ja + 1; j < jb; ++j) {
    const double y = env.edge_y(j);
    excess = std::max(excess, CellEnvelope::outside(env.at_edge(j), a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y())));
  }
  return excess;
}

double vertex_excess(const CellEnvelope& env, const Vector2& v) {
  long j = 0;
  if (env.on_edge(v.y(), j)) return CellEnvelope::outside(env.at_edge(j), v.x());
  return CellEnvelope::outside(env.inside(env.column_of(v.y())), v.x());
}

}  // namespace

double hull_excess(const std::vector<Vector2>& hull, const std::vector<Cell>& cells, double column_width) {
  if (hull.empty() || cells.empty()) return kInfinity;
  const CellEnvelope env(cells, column_width);
  const long c0 = env.first_column(), c1 = env.last_column();
  const std::size_t columns = static_cast<std::size_t>(c1 - c0 + 1);
  // The polygon's theta3 slice on each column edge, and the extremes of its vertices inside
  // each column.
  std::vector<Interval> edge(columns + 1, {kInfinity, -kInfinity}), inner(columns, {kInfinity, -kInfinity});
  auto widen = [](Interval& r, double x) {
    r.lo = std::min(r.lo, x);
    r.hi = std::max(r.hi, x);
  };
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2& p = hull[i];
    const Vector2& q = hull[(i + 1) % hull.size()];
    long j = 0;
    if (env.on_edge(p.y(), j)) {
      if (j < c0 || j > c1 + 1) return kInfinity;
      widen(edge[static_cast<std::size_t>(j - c0)], p.x());
    } else {
      const long k = env.column_of(p.y());
      if (k < c0 || k > c1) return kInfinity;
      widen(inner[static_cast<std::size_t>(k - c0)], p.x());
    }
    if (p.y() == q.y()) continue;
    const Vector2& a = p.y() < q.y() ? p : q;
    const Vector2& b = p.y() < q.y() ? q : p;
    long ja = 0, jb = 0;
    if (!env.on_edge(a.y(), ja)) ja = env.column_of(a.y());
    if (!env.on_edge(b.y(), jb)) jb = env.column_of(b.y()) + 1;
    for (long e = ja + 1; e < jb; ++e) {
      if (e < c0 || e > c1 + 1) return kInfinity;
      const double y = env.edge_y(e);
      widen(edge[static_cast<std::size_t>(e - c0)], a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
  }
  double excess = 0.0;
  for (std::size_t j = 0; j <= columns; ++j) {
    if (edge[j].lo > edge[j].hi) continue;
    const Interval allowed = env.at_edge(c0 + static_cast<long>(j));
    excess = std::max({excess, CellEnvelope::outside(allowed, edge[j].lo), CellEnvelope::outside(allowed, edge[j].hi)});
  }
  for (std::size_t t = 0; t < columns; ++t) {
    if (inner[t].lo > inner[t].hi) continue;
    const Interval allowed = env.inside(c0 + static_cast<long>(t));
    excess = std::max({excess, CellEnvelope::outside(allowed, inner[t].lo), CellEnvelope::outside(allowed, inner[t].hi)});
  }
  if (excess == kInfinity) return excess;
  // Gaps between the cells of one column (merged obstacles), against the polygon's slice over
  // the whole column: its slices on the column's edges and its vertices inside it bound it.
  double top = -kInfinity;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i == 0 || cells[i].column != cells[i - 1].column) {
      top = cells[i].hi;
      continue;
    }
    const double next = cells[i].lo;
    if (next > top) {
      const std::size_t t = static_cast<std::size_t>(cells[i].column - c0);
      const double lo = std::min({edge[t].lo, edge[t + 1].lo, inner[t].lo});
      const double hi = std::max({edge[t].hi, edge[t + 1].hi, inner[t].hi});
      const double u = std::max(top, lo), v = std::min(next, hi);
      if (u < v) {
        const double mid = std::clamp(0.5 * (top + next), u, v);
        excess = std::max(excess, std::min(mid - top, next - mid));
      }
    }
    top = std::max(top, cells[i].hi);
  }
  return excess;
}

std::vector<Vector2> simplify_outward(const std::vector<Vector2>& polygon, const std::vector<Cell>& cells,
                                      double column_width, double tolerance) {
  const std::size_t n = polygon.size();
  if (n <= 3 || cells.empty()) return polygon;
  const CellEnvelope env(cells, column_width);
  std::vector<Vector2> v = polygon;
  std::vector<std::size_t> next(n), prev(n);
  std::vector<unsigned> version(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    next[i] = (i + 1) % n;
    prev[i] = (i + n - 1) % n;
  }
  std::size_t alive = n;
  // Removing edge (a, b) = (i, next[i]): the edges before and after, extended, meet at q.
  struct Candidate {
    double height;
    std::size_t i;
    std::array<unsigned, 4> versions;
    std::array<std::size_t, 4> ids;
    bool operator>(const Candidate& o) const { return height > o.height; }
  };
  auto meet = [&](std::size_t i, Vector2& q) {
    const std::size_t p0 = prev[i], a = i, b = next[i], b1 = next[b];
    const Vector2 d1 = v[a] - v[p0], d2 = v[b1] - v[b];
    const double denominator = d1.x() * d2.y() - d1.y() * d2.x();
    if (!(denominator > 0.0)) return false;  // the neighbours diverge: the edge must stay
    const Vector2 ab = v[b] - v[a];
    const double t = (ab.x() * d2.y() - ab.y() * d2.x()) / denominator;
    if (!(t >= 0.0)) return false;
    q = v[a] + t * d1;
    return std::isfinite(q.x()) && std::isfinite(q.y());
  };
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> queue;
  auto push = [&](std::size_t i) {
    Vector2 q;
    if (!meet(i, q)) return;
    const Vector2 a = v[i], b = v[next[i]];
    const double length = (b - a).norm();
    if (!(length > 0.0)) return;
    const double height = std::abs((b - a).x() * (q - a).y() - (b - a).y() * (q - a).x()) / length;
    const std::array<std::size_t, 4> ids{prev[i], i, next[i], next[next[i]]};
    queue.push({height, i, {version[ids[0]], version[ids[1]], version[ids[2]], version[ids[3]]}, ids});
  };
  for (std::size_t i = 0; i < n; ++i) push(i);
  std::vector<char> removed(n, 0);
  while (!queue.empty() && alive > 3) {
    const Candidate c = queue.top();
    queue.pop();
    bool stale = false;
    for (int k = 0; k < 4; ++k)
      stale = stale || removed[c.ids[static_cast<std::size_t>(k)]] ||
              version[c.ids[static_cast<std::size_t>(k)]] != c.versions[static_cast<std::size_t>(k)];
    if (stale || next[c.i] != c.ids[2] || prev[c.i] != c.ids[0]) continue;
    Vector2 q;
    if (!meet(c.i, q)) continue;
    const std::size_t a = c.i, b = next[a];
    if (std::max({vertex_excess(env, q), segment_excess(env, v[a], q), segment_excess(env, q, v[b])}) > tolerance)
      continue;
    // q takes a's place; b goes.
    v[a] = q;
    ++version[a];
    removed[b] = 1;
    next[a] = next[b];
    prev[next[b]] = a;
    --alive;
    ++version[prev[a]];
    ++version[next[a]];
    for (std::size_t i : {prev[prev[a]], prev[a], a, next[a]}) push(i);
  }
  std::vector<Vector2> out;
  std::size_t start = 0;
  while (removed[start]) ++start;
  std::size_t i = start;
  do {
    out.push_back(v[i]);
    i = next[i];
  } while (i != start);
  // Exact predicates restore strict convexity where rounding left a vertex on a line.
  return convex_hull(out);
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
