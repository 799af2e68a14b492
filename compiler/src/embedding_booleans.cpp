// CGAL Boolean set operations with exact constructions (Epeck).
#include "embedding_booleans.hpp"

#include <iterator>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

namespace boomgov {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<Kernel>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;
using PolygonSet = CGAL::Polygon_set_2<Kernel>;

// A valid CGAL polygon (simple, counter-clockwise, no repeated vertices), or false.
bool to_cgal(const std::vector<Vector2>& vertices, Polygon& polygon) {
  polygon.clear();
  for (const Vector2& v : vertices) {
    const Kernel::Point_2 p(v.x(), v.y());
    if (polygon.size() > 0 && *(polygon.vertices_end() - 1) == p) continue;
    polygon.push_back(p);
  }
  while (polygon.size() > 1 && *polygon.vertices_begin() == *(polygon.vertices_end() - 1))
    polygon.erase(polygon.vertices_end() - 1);
  if (polygon.size() < 3 || !polygon.is_simple()) return false;
  const CGAL::Orientation orientation = polygon.orientation();
  if (orientation == CGAL::COLLINEAR) return false;
  if (orientation == CGAL::CLOCKWISE) polygon.reverse_orientation();
  return true;
}

std::vector<Vector2> from_cgal(const Polygon& polygon) {
  std::vector<Vector2> out;
  out.reserve(polygon.size());
  for (auto v = polygon.vertices_begin(); v != polygon.vertices_end(); ++v)
    out.emplace_back(CGAL::to_double(v->x()), CGAL::to_double(v->y()));
  return out;
}

PolygonSet join_all(const std::vector<std::vector<Vector2>>& polygons) {
  std::vector<Polygon> valid;
  valid.reserve(polygons.size());
  Polygon p;
  for (const auto& vertices : polygons)
    if (to_cgal(vertices, p)) valid.push_back(p);
  PolygonSet set;
  if (!valid.empty()) set.join(valid.begin(), valid.end());
  return set;
}

}  // namespace

std::vector<ImageOutline> polygon_union(const std::vector<std::vector<Vector2>>& polygons) {
  const PolygonSet set = join_all(polygons);
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  std::vector<ImageOutline> out;
  out.reserve(parts.size());
  for (const PolygonWithHoles& part : parts) {
    ImageOutline outline;
    outline.outer = from_cgal(part.outer_boundary());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) outline.holes.push_back(from_cgal(*h));
    out.push_back(std::move(outline));
  }
  return out;
}

double union_area(const std::vector<std::vector<Vector2>>& polygons) {
  const PolygonSet set = join_all(polygons);
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  Kernel::FT area = 0;
  for (const PolygonWithHoles& part : parts) {
    area += part.outer_boundary().area();
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) area += h->area();  // clockwise: negative
  }
  return CGAL::to_double(area);
}

double signed_area(const std::vector<Vector2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2& p = polygon[i];
    const Vector2& q = polygon[(i + 1) % polygon.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice;
}

}  // namespace boomgov
