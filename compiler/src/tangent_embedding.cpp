#include "boomgov/compiler/tangent_embedding.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "boomgov/compiler/obstacle_image.hpp"
#include "convex_runs.hpp"
#include "embedding_booleans.hpp"
#include "embedding_excess.hpp"
#include "image_columns.hpp"
#include "image_outline.hpp"

namespace boomgov {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kColumnsPerTolerance = 8.0;

struct WorkPiece {
  std::vector<std::size_t> obstacles;  // sorted
  int yaw_copy = 0;
  std::vector<Vector2> hull;
  std::vector<Cell> cells;  // what the hull was built on: its tolerance is measured against them
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  bool alive = true;
};

void set_bounds(WorkPiece& piece) {
  piece.x_lo = piece.y_lo = std::numeric_limits<double>::infinity();
  piece.x_hi = piece.y_hi = -piece.x_lo;
  for (const Vector2& v : piece.hull) {
    piece.x_lo = std::min(piece.x_lo, v.x());
    piece.x_hi = std::max(piece.x_hi, v.x());
    piece.y_lo = std::min(piece.y_lo, v.y());
    piece.y_hi = std::max(piece.y_hi, v.y());
  }
}

// The image copies of an obstacle: its columns in the base copy and the 2 pi shifts to emit.
struct ObstacleColumns {
  ImageGeometry geometry;
  long first_column = 0, last_column = -1;
  std::vector<int> copies;
};

void validate(const EmbeddingSettings& s) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(s.boom_length) || !(std::isfinite(s.rope_length) && s.rope_length >= 0.0) || !positive(s.tolerance))
    throw std::invalid_argument("embed_obstacles: boom length and tolerance must be > 0, rope length >= 0");
  if (!(s.pitch_min >= 0.0 && s.pitch_min <= s.pitch_max && s.pitch_max <= std::numbers::pi))
    throw std::invalid_argument("embed_obstacles: need 0 <= pitch_min <= pitch_max <= pi");
  if (!(std::isfinite(s.yaw_span_min) && std::isfinite(s.yaw_span_max) && s.yaw_span_min < s.yaw_span_max))
    throw std::invalid_argument("embed_obstacles: need a finite yaw span with min < max");
}

// Separating-axis test in doubles: false only if an edge of one counter-clockwise convex
// polygon separates it from the other (with a rounding margin, so touching counts as meeting).
// It only proposes a merge, which the tolerance check then decides, so it needs no exact
// arithmetic: CGAL's exact do_intersect cost 0.2 ms a pair, half the 100-box compile.
bool polygons_meet(const std::vector<Vector2>& a, const std::vector<Vector2>& b) {
  for (const auto* p : {&a, &b}) {
    const auto& poly = *p;
    const auto& other = p == &a ? b : a;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vector2 edge = poly[(i + 1) % poly.size()] - poly[i];
      const Vector2 normal(edge.y(), -edge.x());  // outward
      const double limit = normal.dot(poly[i]) + 1e-12 * normal.norm();
      if (std::all_of(other.begin(), other.end(), [&](const Vector2& v) { return normal.dot(v) > limit; }))
        return false;
    }
  }
  return true;
}

bool by_column(const Cell& a, const Cell& b) { return a.column != b.column ? a.column < b.column : a.lo < b.lo; }

// Greedy merge of overlapping pieces of different obstacles whose common hull still stands at
// most `tolerance` outside their cells: fewer pieces, each listing every obstacle it covers.
// After the first pass only pairs with a piece that changed are tried again.
void merge_overlapping(std::vector<WorkPiece>& pieces, double column_width, double tolerance) {
  std::vector<char> dirty(pieces.size(), 1), next_dirty(pieces.size(), 0);
  std::vector<Vector2> points;
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < pieces.size(); ++i)
      if (pieces[i].alive) order.push_back(i);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return pieces[a].y_lo < pieces[b].y_lo; });
    std::fill(next_dirty.begin(), next_dirty.end(), 0);
    for (std::size_t oi = 0; oi < order.size(); ++oi) {
      const std::size_t pi = order[oi];
      WorkPiece& p = pieces[pi];
      if (!p.alive) continue;
      for (std::size_t oj = oi + 1; oj < order.size() && pieces[order[oj]].y_lo <= p.y_hi; ++oj) {
        const std::size_t qi = order[oj];
        WorkPiece& q = pieces[qi];
        if (!q.alive || !(dirty[pi] || dirty[qi] || next_dirty[pi] || next_dirty[qi])) continue;
        if (q.obstacles == p.obstacles || q.x_lo > p.x_hi || p.x_lo > q.x_hi) continue;
        if (!polygons_meet(p.hull, q.hull)) continue;
        points = p.hull;
        points.insert(points.end(), q.hull.begin(), q.hull.end());
        std::vector<Vector2> hull = convex_hull(points);
        std::vector<Cell> cells;
        cells.reserve(p.cells.size() + q.cells.size());
        std::merge(p.cells.begin(), p.cells.end(), q.cells.begin(), q.cells.end(), std::back_inserter(cells), by_column);
        if (hull_excess(hull, cells, column_width) > tolerance) continue;
        p.hull = simplify_outward(hull, cells, column_width, tolerance);
        p.cells = std::move(cells);
        std::vector<std::size_t> obstacles;
        std::set_union(p.obstacles.begin(), p.obstacles.end(), q.obstacles.begin(), q.obstacles.end(),
                       std::back_inserter(obstacles));
        p.obstacles = std::move(obstacles);
        set_bounds(p);
        q.alive = false;
        next_dirty[pi] = 1;
        changed = true;
      }
    }
    dirty.swap(next_dirty);
  }
}

std::vector<Vector2> shifted(const std::vector<Vector2>& polygon, double dy) {
  std::vector<Vector2> out = polygon;
  for (Vector2& v : out) v.y() += dy;
  return out;
}

}  // namespace

double embedding_column_width(double tolerance) {
  // A piece stands at most sqrt(tolerance^2 + (2 w)^2) outside the image (convex_runs.hpp):
  // w = tolerance / 8 keeps that within 3 % of the tolerance. A whole number of columns per turn
  // makes the 2 pi copies shift by whole columns.
  const double columns = std::ceil(kTwoPi / (tolerance / kColumnsPerTolerance));
  return kTwoPi / columns;
}

bool convex_piece_contains(const std::vector<Vector2>& vertices, const Vector2& point) {
  if (vertices.size() < 3) return false;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vector2& p = vertices[i];
    const Vector2& q = vertices[(i + 1) % vertices.size()];
    const Vector2 edge = q - p;
    const Vector2 normal = Vector2(edge.y(), -edge.x()).normalized();  // outward for CCW
    if (normal.dot(point) > normal.dot(p)) return false;
  }
  return true;
}

TangentEmbedding embed_obstacles(const EmbeddingSettings& settings, const std::vector<Box>& inflated_boxes,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  validate(settings);
  TangentEmbedding result;
  const double w = embedding_column_width(settings.tolerance);
  const long columns_per_turn = std::lround(kTwoPi / w);
  result.column_width = w;
  const std::size_t n = inflated_boxes.size();
  const std::size_t total = 2 * n + 1;
  std::size_t done = 0;
  auto advance = [&] {
    ++done;
    if (progress) progress(done, total);
  };

  std::vector<ImageGeometry> geometries;
  std::vector<ObstacleColumns> columns(n);
  std::vector<WorkPiece> pieces;
  result.images.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ObstacleImage& image = result.images[i];
    image.name = inflated_boxes[i].name;
    image.inflated = inflated_boxes[i];
    ObstacleColumns& c = columns[i];
    c.geometry = settings.body == ImageBody::segment
                     ? segment_image_geometry(settings.boom_length, settings.pitch_min, settings.pitch_max, inflated_boxes[i])
                     : image_geometry(settings.boom_length, settings.rope_length, settings.pitch_min,
                                      settings.pitch_max, inflated_boxes[i]);
    geometries.push_back(c.geometry);
    image.dropped = true;
    if (!c.geometry.window_empty) {
      const bool band = covers_vertical_axis(c.geometry);
      if (band) {
        c.first_column = static_cast<long>(std::floor(settings.yaw_span_min / w));
        c.last_column = static_cast<long>(std::ceil(settings.yaw_span_max / w)) - 1;
      } else {
        const Interval azimuths = azimuth_interval(c.geometry);
        c.first_column = static_cast<long>(std::floor(azimuths.lo / w));
        c.last_column = static_cast<long>(std::ceil(azimuths.hi / w)) - 1;
      }
      std::vector<WorkPiece> base;
      long used_lo = c.last_column + 1, used_hi = c.first_column - 1;
      for (const Chain& chain : cell_chains(c.geometry, c.first_column, c.last_column, w, i)) {
        used_lo = std::min(used_lo, chain.front().column);
        used_hi = std::max(used_hi, chain.back().column);
        for (Run& run : split_into_runs(chain, w, settings.tolerance)) {
          WorkPiece piece;
          piece.obstacles = {i};
          piece.cells.assign(chain.begin() + static_cast<long>(run.first),
                             chain.begin() + static_cast<long>(run.first + run.count));
          piece.hull = simplify_outward(run.hull, piece.cells, w, settings.tolerance);
          base.push_back(std::move(piece));
        }
      }
      if (band) {
        c.copies = {0};
      } else if (!base.empty()) {
        const double y_lo = static_cast<double>(used_lo) * w, y_hi = static_cast<double>(used_hi + 1) * w;
        const int k_lo = static_cast<int>(std::ceil((settings.yaw_span_min - y_hi) / kTwoPi));
        const int k_hi = static_cast<int>(std::floor((settings.yaw_span_max - y_lo) / kTwoPi));
        for (int k = k_lo; k <= k_hi; ++k) c.copies.push_back(k);
      }
      for (int k : c.copies) {
        for (const WorkPiece& b : base) {
          WorkPiece piece = b;
          piece.yaw_copy = k;
          if (k != 0) {
            // Re-hull the shifted vertices: rounding in the shift must not leave a collinear vertex.
            piece.hull = convex_hull(shifted(b.hull, k * kTwoPi));
            for (Cell& cell : piece.cells) cell.column += k * columns_per_turn;
          }
          set_bounds(piece);
          pieces.push_back(std::move(piece));
        }
      }
      image.dropped = c.copies.empty() || base.empty();
    }
    advance();
  }

  merge_overlapping(pieces, w, settings.tolerance);
  advance();

  std::vector<double> excess(pieces.size(), 0.0);
  for (std::size_t p = 0; p < pieces.size(); ++p)
    if (pieces[p].alive) excess[p] = piece_excess(pieces[p].hull, pieces[p].cells, pieces[p].obstacles, geometries, w);

  for (std::size_t i = 0; i < n; ++i) {
    ObstacleImage& image = result.images[i];
    const ObstacleColumns& c = columns[i];
    if (!image.dropped) {
      double copy_area = 0.0;
      const std::vector<ImageOutline> base =
          polygon_union(image_strips(c.geometry, c.first_column, c.last_column, w));
      for (const ImageOutline& part : base) {
        copy_area += signed_area(part.outer);
        for (const auto& hole : part.holes) copy_area += signed_area(hole);
      }
      for (int k : c.copies) {
        for (const ImageOutline& part : base) {
          ImageOutline moved{shifted(part.outer, k * kTwoPi), {}};
          for (const auto& hole : part.holes) moved.holes.push_back(shifted(hole, k * kTwoPi));
          image.outline.push_back(std::move(moved));
        }
      }
      image.image_area = copy_area * static_cast<double>(c.copies.size());
      std::vector<std::vector<Vector2>> own;
      for (std::size_t p = 0; p < pieces.size(); ++p) {
        if (!pieces[p].alive) continue;
        if (!std::binary_search(pieces[p].obstacles.begin(), pieces[p].obstacles.end(), i)) continue;
        own.push_back(pieces[p].hull);
        image.max_excess = std::max(image.max_excess, excess[p]);
      }
      image.piece_count = own.size();
      image.polygon_area = union_area(own);
    }
    advance();
  }

  std::vector<std::size_t> order;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    if (pieces[p].alive) order.push_back(p);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const WorkPiece& pa = pieces[a];
    const WorkPiece& pb = pieces[b];
    if (pa.obstacles.front() != pb.obstacles.front()) return pa.obstacles.front() < pb.obstacles.front();
    if (pa.yaw_copy != pb.yaw_copy) return pa.yaw_copy < pb.yaw_copy;
    return pa.y_lo < pb.y_lo;
  });
  for (std::size_t p : order) {
    ConvexPiece out;
    for (std::size_t o : pieces[p].obstacles) out.obstacles.push_back(inflated_boxes[o].name);
    out.yaw_copy = pieces[p].yaw_copy;
    out.vertices = pieces[p].hull;
    result.pieces.push_back(std::move(out));
  }
  return result;
}

}  // namespace boomgov
