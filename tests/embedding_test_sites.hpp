#pragma once
// Sites for the tangent-embedding tests: the paper's mason site and seeded random ones.

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/compiler/tangent_embedding.hpp"

namespace boomgov::test {

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

struct EmbeddingSite {
  EmbeddingSettings settings;
  std::vector<Box> original, inflated;
};

// The exact image of a box for the body the settings embed (rope, hook block or segment).
inline ImageGeometry geometry_of(const EmbeddingSettings& s, const Box& box) {
  return s.body == ImageBody::segment ? segment_image_geometry(s.boom_length, s.pitch_min, s.pitch_max, box)
                                      : image_geometry(s.boom_length, s.rope_length, s.pitch_min, s.pitch_max, box);
}
// Membership as the tests define it: the rope's image_contains, the segment's slab test.
inline bool image_member(const EmbeddingSettings& s, const Box& box, const Vector2& v) {
  if (s.body == ImageBody::segment) return segment_image_contains(s.boom_length, box, v.x(), v.y());
  return image_contains(s.boom_length, s.rope_length, box, v.x(), v.y());
}

inline Box make_box(const std::string& name, Vector3 min, Vector3 max, double yaw = 0.0) {
  Box b;
  b.name = name;
  b.min = min;
  b.max = max;
  b.yaw = yaw;
  return b;
}

// L = 2, l = 1, pitch [10, 160] deg, swing limit 5 deg, load radius 0.
inline EmbeddingSite paper_settings_site() {
  EmbeddingSite site;
  site.settings.boom_length = 2.0;
  site.settings.rope_length = 1.0;
  site.settings.pitch_min = deg(10.0);
  site.settings.pitch_max = deg(160.0);
  site.settings.tolerance = deg(0.5);
  return site;
}

inline void add_obstacle(EmbeddingSite& site, const Box& box, double load_radius = 0.0) {
  const SwingMargin margin = swing_margin(site.settings.rope_length, deg(5.0), PlantModel::exact);
  site.original.push_back(box);
  site.inflated.push_back(inflate(box, margin.horizontal + load_radius, load_radius));
}

inline EmbeddingSite mason_site() {
  EmbeddingSite site = paper_settings_site();
  add_obstacle(site, make_box("wall", {0.50, -2.40, -2.20}, {1.20, 2.40, -1.20}));
  add_obstacle(site, make_box("brick", {0.50, -2.10, -1.20}, {0.74, -1.80, -1.05}));
  add_obstacle(site, make_box("mason", {1.30, -1.35, -2.20}, {1.70, -0.95, -0.40}));
  return site;
}

// Boxes of random size, place and yaw around the crane; every fourth straddles azimuth 180 deg;
// with cover_axis, one covers the vertical axis above the pivot and one (wide) below it. No
// inflated box contains the pivot.
inline EmbeddingSite random_site(std::mt19937& engine, int count, bool cover_axis) {
  EmbeddingSite site = paper_settings_site();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(engine); };
  int made = 0;
  if (cover_axis) {
    add_obstacle(site, make_box("axis above", {-0.3, -0.3, 0.5}, {0.3, 0.3, 1.2}, between(-1.0, 1.0)));
    add_obstacle(site, make_box("axis below", {-0.8, -0.7, -2.2}, {0.8, 0.7, -1.6}, between(-1.0, 1.0)));
    made = 2;
  }
  while (made < count) {
    const double azimuth = made % 4 == 3 ? std::numbers::pi + between(-0.05, 0.05) : between(-3.2, 3.2);
    const double radius = between(0.3, 2.8);
    const Vector3 centre(radius * std::cos(azimuth), radius * std::sin(azimuth), between(-2.5, 1.8));
    const Vector3 half(between(0.03, 0.5), between(0.03, 0.5), between(0.03, 0.8));
    Box box = make_box("box " + std::to_string(made), centre - half, centre + half, between(-3.2, 3.2));
    const SwingMargin margin = swing_margin(site.settings.rope_length, deg(5.0), PlantModel::exact);
    if (signed_distance(inflate(box, margin.horizontal, 0.0), Vector3::Zero()) <= 0.0) continue;
    add_obstacle(site, box);
    ++made;
  }
  return site;
}

// The same boxes as one of the crane's bodies sees them (docs/compiler.md s.1b): `body` and
// `length` (the segment's, or the tip's distance for a rope of length `rope`), each box grown by
// `growth` in every axis and, for the ballast arm, reflected through the pivot. A box that the
// growth brings around the pivot is left out (the compiler refuses such a site).
inline EmbeddingSite body_site(const EmbeddingSite& base, ImageBody body, double length, double rope, double growth,
                               bool reflect) {
  EmbeddingSite site;
  site.settings = base.settings;
  site.settings.body = body;
  site.settings.boom_length = length;
  site.settings.rope_length = rope;
  for (const Box& box : base.original) {
    Box grown = inflate(box, growth, growth);
    if (reflect) grown = reflect_through_pivot(grown);
    if (signed_distance(grown, Vector3::Zero()) <= 0.0) continue;
    site.original.push_back(box);
    site.inflated.push_back(grown);
  }
  return site;
}

// sites/tower_mast.yaml's mast beside the paper's crane.
inline EmbeddingSite tower_mast_site() {
  EmbeddingSite site = paper_settings_site();
  add_obstacle(site, make_box("mast", {0.94, 0.50, -2.20}, {1.14, 0.70, 1.80}));
  return site;
}

}  // namespace boomgov::test
