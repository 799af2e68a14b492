#include "image_outline.hpp"

#include <array>
#include <cmath>

#include "image_columns.hpp"

namespace boomgov {
namespace {

struct Strip {
  std::vector<double> y, lo, hi;
};

// Douglas-Peucker on one side x(y) of a strip over lines [first, last]: marks the lines to keep
// so that the chord between kept lines is within kOutlineDeviation of every line between.
void thin(const std::vector<double>& y, const std::vector<double>& x, std::size_t first, std::size_t last,
          std::vector<char>& keep) {
  if (last <= first + 1) return;
  double worst = 0.0;
  std::size_t at = first;
  for (std::size_t i = first + 1; i < last; ++i) {
    const double chord = x[first] + (x[last] - x[first]) * (y[i] - y[first]) / (y[last] - y[first]);
    const double d = std::abs(x[i] - chord);
    if (d > worst) {
      worst = d;
      at = i;
    }
  }
  if (worst <= kOutlineDeviation) return;
  keep[at] = 1;
  thin(y, x, first, at, keep);
  thin(y, x, at, last, keep);
}

// Counter-clockwise (x = theta3, y = theta4): along the bottom, up the right (hi) side, back
// along the top and down the left (lo) side. A zero-width line inside splits the strip so that
// every polygon stays simple.
void emit(const Strip& strip, std::vector<std::vector<Vector2>>& out) {
  std::size_t begin = 0;
  const std::size_t n = strip.y.size();
  std::vector<char> keep_lo(n, 0), keep_hi(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (strip.hi[i] - strip.lo[i] < 4.0 * kOutlineDeviation) keep_lo[i] = keep_hi[i] = 1;
  while (begin + 1 < n) {
    std::size_t end = begin + 1;
    while (end + 1 < n && strip.lo[end] < strip.hi[end]) ++end;
    keep_lo[begin] = keep_hi[begin] = keep_lo[end] = keep_hi[end] = 1;
    // Thin between lines that must stay.
    for (auto* side : {&keep_lo, &keep_hi}) {
      const std::vector<double>& x = side == &keep_lo ? strip.lo : strip.hi;
      std::size_t anchor = begin;
      for (std::size_t i = begin + 1; i <= end; ++i) {
        if (!(*side)[i]) continue;
        thin(strip.y, x, anchor, i, *side);
        anchor = i;
      }
    }
    std::vector<Vector2> polygon;
    for (std::size_t i = begin; i <= end; ++i)
      if (keep_hi[i]) polygon.emplace_back(strip.hi[i], strip.y[i]);
    for (std::size_t i = end + 1; i-- > begin;)
      if (keep_lo[i]) polygon.emplace_back(strip.lo[i], strip.y[i]);
    out.push_back(std::move(polygon));
    begin = end;
  }
}

// One-to-one continuation between two slices: link[i] = j, or -1.
bool one_to_one(const PitchSet& from, const PitchSet& to, std::array<int, 2>& link) {
  std::array<int, 2> from_count{0, 0}, to_count{0, 0};
  link = {-1, -1};
  for (int i = 0; i < from.count; ++i)
    for (int j = 0; j < to.count; ++j)
      if (overlaps(from.interval[i].lo, from.interval[i].hi, to.interval[j].lo, to.interval[j].hi)) {
        ++from_count[static_cast<std::size_t>(i)];
        ++to_count[static_cast<std::size_t>(j)];
        link[static_cast<std::size_t>(i)] = j;
      }
  if (from.count != to.count) return false;
  for (int i = 0; i < from.count; ++i) {
    const int j = link[static_cast<std::size_t>(i)];
    if (from_count[static_cast<std::size_t>(i)] != 1 || to_count[static_cast<std::size_t>(j)] != 1) return false;
  }
  return true;
}

void add_trapezoids(const PitchSet& from, double y0, const PitchSet& to, double y1,
                    std::vector<std::vector<Vector2>>& out) {
  for (int i = 0; i < from.count; ++i)
    for (int j = 0; j < to.count; ++j) {
      const Interval& a = from.interval[i];
      const Interval& b = to.interval[j];
      if (!overlaps(a.lo, a.hi, b.lo, b.hi)) continue;
      out.push_back({{a.lo, y0}, {a.hi, y0}, {b.hi, y1}, {b.lo, y1}});
    }
}

}  // namespace

std::vector<std::vector<Vector2>> image_strips(const ImageGeometry& image, long first_column,
                                               long last_column, double column_width) {
  std::vector<std::vector<Vector2>> out;
  std::vector<Strip> open;
  auto start_strips = [&](const PitchSet& set, double y) {
    open.clear();
    for (int i = 0; i < set.count; ++i)
      open.push_back({{y}, {set.interval[i].lo}, {set.interval[i].hi}});
  };
  double y_prev = static_cast<double>(first_column) * column_width;
  PitchSet prev = pitch_slice(image, y_prev);
  start_strips(prev, y_prev);
  for (long j = first_column + 1; j <= last_column + 1; ++j) {
    const double y = static_cast<double>(j) * column_width;
    const PitchSet next = pitch_slice(image, y);
    std::array<int, 2> link{};
    if (one_to_one(prev, next, link)) {
      for (int i = 0; i < prev.count; ++i) {
        Strip& strip = open[static_cast<std::size_t>(i)];
        const Interval& v = next.interval[link[static_cast<std::size_t>(i)]];
        strip.y.push_back(y);
        strip.lo.push_back(v.lo);
        strip.hi.push_back(v.hi);
      }
      // Keep the strips in the order of the next slice's intervals.
      if (prev.count == 2 && link[0] == 1) std::swap(open[0], open[1]);
    } else {
      for (const Strip& strip : open) emit(strip, out);
      PitchSet from = prev;
      for (int step = 1; step <= kOutlineRefinement; ++step) {
        const double ys = step == kOutlineRefinement
                              ? y
                              : y_prev + (y - y_prev) * static_cast<double>(step) / kOutlineRefinement;
        const PitchSet to = step == kOutlineRefinement ? next : pitch_slice(image, ys);
        add_trapezoids(from, y_prev + (y - y_prev) * static_cast<double>(step - 1) / kOutlineRefinement,
                       to, ys, out);
        from = to;
      }
      start_strips(next, y);
    }
    prev = next;
    y_prev = y;
  }
  for (const Strip& strip : open) emit(strip, out);
  return out;
}

}  // namespace boomgov
