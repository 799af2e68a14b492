#include "boomgov/report/embedding_figure.hpp"
#include "boomgov/runtime/units.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>

namespace boomgov::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTangentExtension = 2.5;
constexpr double kLegendRoom = 0.3;  // of the theta4 span, added on the right of the default view  // [deg] past each vertex: enough to read the line, not to clutter
const char* const kStartColor = "#2ca02c";
const std::array<const char*, 4> kReferenceColors{"#ff7f0e", "#9467bd", "#8c564b", "#e377c2"};
const char* const kLimitColor = "#7f7f7f";

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string color_of(const EmbeddingFigureData& data, const std::string& name) {
  for (std::size_t i = 0; i < data.obstacles.size(); ++i)
    if (data.obstacles[i].name == name) return obstacle_color(name, i);
  return obstacle_color(name, data.obstacles.size());
}

void break_line(Series& s) {
  s.x.push_back(kNaN);
  s.y.push_back(kNaN);
}

// A closed ring of (u, v) points appended to a series, then a break.
void append_ring(Series& s, const std::vector<Vector2>& ring) {
  if (ring.empty()) return;
  for (const Vector2& p : ring) {
    s.x.push_back(p.x());
    s.y.push_back(p.y());
  }
  s.x.push_back(ring.front().x());
  s.y.push_back(ring.front().y());
  break_line(s);
}

// Corners of a (yawed) box's footprint, counter-clockwise.
std::vector<Vector2> footprint(const Box& box) {
  const Vector2 centre = 0.5 * (box.min.head<2>() + box.max.head<2>());
  const Vector2 half = 0.5 * (box.max.head<2>() - box.min.head<2>());
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  std::vector<Vector2> corners;
  for (const Vector2& q : {Vector2(-1, -1), Vector2(1, -1), Vector2(1, 1), Vector2(-1, 1)}) {
    const Vector2 local = q.cwiseProduct(half);
    corners.push_back(centre + Vector2(c * local.x() - s * local.y(), s * local.x() + c * local.y()));
  }
  return corners;
}

// The box seen along +y: its x extent (of the yawed footprint) by its z extent.
std::vector<Vector2> side_outline(const Box& box) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vector2& p : footprint(box)) {
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
  }
  return {{lo, box.min.z()}, {hi, box.min.z()}, {hi, box.max.z()}, {lo, box.max.z()}};
}

// "boom", "hook block", "ballast arm" for the legend.
std::string body_words(const std::string& family) {
  std::string out = family;
  std::replace(out.begin(), out.end(), '_', ' ');
  return out;
}

Polygon filled(const std::string& label, const std::vector<Vector2>& ring, const std::string& color, double opacity) {
  Polygon g;
  g.label = label;
  for (const Vector2& p : ring) {
    g.x.push_back(p.x());
    g.y.push_back(p.y());
  }
  g.style = FillStyle{color, opacity, color, 1.0};
  return g;
}

struct PointStyle {
  std::string color, shape;
};
PointStyle point_style(std::size_t index) {
  if (index == 0) return {kStartColor, "square"};
  return {kReferenceColors[(index - 1) % kReferenceColors.size()], "triangle"};
}

Marker marker(const std::string& label, double x, double y, std::size_t index) {
  const PointStyle st = point_style(index);
  return Marker{label, x, y, st.color, st.shape, 6};
}

// Entries that only explain a line style in the legend.
Series legend_only(const std::string& label, const std::string& dash) {
  Series s;
  s.label = label;
  s.style = LineStyle{kLimitColor, 1.2, dash, 1.0};
  return s;
}

}  // namespace

std::string obstacle_color(const std::string& name, std::size_t index) {
  const std::string n = lower(name);
  if (n.find("brick") != std::string::npos) return "#1f77b4";
  if (n.find("wall") != std::string::npos) return "#d62728";
  if (n.find("mason") != std::string::npos) return "#000000";
  return palette(index);
}

Panel joint_space_panel(const EmbeddingFigureData& data) {
  Panel p;
  p.title = "Joint space: obstacle images and their tangent embedding";
  p.x_label = "\xce\xb8" "4 boom yaw [deg]";
  p.y_label = "\xce\xb8" "3 boom pitch [deg]";
  if (data.yaw_view) {
    p.x_range = std::make_pair(data.yaw_view->first * kDegPerRad, data.yaw_view->second * kDegPerRad);
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto include = [&](double theta4_deg) {
      lo = std::min(lo, theta4_deg);
      hi = std::max(hi, theta4_deg);
    };
    for (const EmbeddingFigurePoint& q : data.points) include(q.joint.y() * kDegPerRad);
    for (const EmbeddingFigureObstacle& o : data.obstacles)
      for (const auto& ring : o.boundary)
        for (const Vector2& v : ring)
          if (std::abs(v.y() * kDegPerRad) <= 180.0) include(v.y() * kDegPerRad);
    if (!(lo <= hi)) lo = -180.0, hi = 180.0;
    lo = std::max(lo - 10.0, -360.0);
    hi = std::min(hi + 10.0, 360.0);
    p.x_range = std::make_pair(lo, hi + kLegendRoom * (hi - lo));  // the legend sits top right
  }
  p.y_range = data.pitch_view ? std::make_pair(data.pitch_view->first * kDegPerRad, data.pitch_view->second * kDegPerRad)
                              : std::make_pair(0.0, 180.0);

  // Pieces, lightly filled, then their edges as tangent lines (one series per obstacle).
  std::vector<std::string> labelled;
  std::vector<Series> tangents(data.obstacles.size());
  for (const EmbeddingFigurePiece& piece : data.pieces) {
    if (piece.vertices.size() < 3 || piece.obstacles.empty()) continue;
    const std::string& owner = piece.obstacles.front();
    const std::string color = color_of(data, owner);
    std::vector<Vector2> ring;
    for (const Vector2& v : piece.vertices) ring.emplace_back(v.y() * kDegPerRad, v.x() * kDegPerRad);
    if (piece.family != "load") {
      // A body's pieces: faint fill, dashed outline, no tangent lines (they would hide the load's).
      const std::string key = owner + " " + piece.family;
      const bool first = std::find(labelled.begin(), labelled.end(), key) == labelled.end();
      if (first) labelled.push_back(key);
      Polygon g = filled("", ring, color, 0.05);
      g.style.stroke_width = 0.0;
      p.polygons.push_back(std::move(g));
      Series outline;
      outline.label = first ? owner + " " + body_words(piece.family) + " pieces" : "";
      outline.style = LineStyle{color, 0.9, "5 3", 0.9};
      append_ring(outline, ring);
      p.series.push_back(std::move(outline));
      continue;
    }
    const bool first = std::find(labelled.begin(), labelled.end(), owner) == labelled.end();
    if (first) labelled.push_back(owner);
    Polygon g = filled(first ? owner + " pieces" : "", ring, color, 0.10);
    g.style.stroke_width = 0.6;
    p.polygons.push_back(std::move(g));
    std::size_t k = data.obstacles.size();
    for (std::size_t i = 0; i < data.obstacles.size(); ++i)
      if (data.obstacles[i].name == owner) k = i;
    if (k == data.obstacles.size()) continue;
    Series& t = tangents[k];
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vector2 a = ring[i], b = ring[(i + 1) % ring.size()];
      const double length = (b - a).norm();
      if (!(length > 0.0)) continue;
      const Vector2 d = (b - a) / length;
      const Vector2 a0 = a - kTangentExtension * d, b1 = b + kTangentExtension * d;
      t.x.insert(t.x.end(), {a0.x(), b1.x(), kNaN});
      t.y.insert(t.y.end(), {a0.y(), b1.y(), kNaN});
    }
  }
  for (std::size_t i = 0; i < data.obstacles.size(); ++i) {
    tangents[i].style = LineStyle{obstacle_color(data.obstacles[i].name, i), 0.7, "", 0.55};
    p.series.push_back(std::move(tangents[i]));
  }
  // True image boundaries, drawn densely (every vertex of the outline).
  for (std::size_t i = 0; i < data.obstacles.size(); ++i) {
    const EmbeddingFigureObstacle& o = data.obstacles[i];
    if (o.dropped) continue;
    Series s;
    s.label = o.name + " image";
    s.style = LineStyle{obstacle_color(o.name, i), 1.8, "", 1.0};
    for (const auto& ring : o.boundary) {
      std::vector<Vector2> r;
      for (const Vector2& v : ring) r.emplace_back(v.y() * kDegPerRad, v.x() * kDegPerRad);
      append_ring(s, r);
    }
    p.series.push_back(std::move(s));
  }
  for (const EmbeddingFigureBodyImage& b : data.body_images) {
    Series s;
    s.label = b.obstacle + " " + body_words(b.family) + " image";
    s.style = LineStyle{color_of(data, b.obstacle), 1.6, "1.5 2.5", 1.0};
    for (const auto& ring : b.boundary) {
      std::vector<Vector2> r;
      for (const Vector2& v : ring) r.emplace_back(v.y() * kDegPerRad, v.x() * kDegPerRad);
      append_ring(s, r);
    }
    p.series.push_back(std::move(s));
  }
  const LineStyle limit{kLimitColor, 1.2, "6 4", 1.0};
  p.hlines.push_back({data.pitch_min * kDegPerRad, limit, "joint limits"});
  p.hlines.push_back({data.pitch_max * kDegPerRad, limit, "joint limits"});
  if (data.yaw_min) p.vlines.push_back({*data.yaw_min * kDegPerRad, limit, "joint limits"});
  if (data.yaw_max) p.vlines.push_back({*data.yaw_max * kDegPerRad, limit, "joint limits"});
  for (std::size_t i = 0; i < data.points.size(); ++i)
    p.markers.push_back(marker(data.points[i].label, data.points[i].joint.y() * kDegPerRad, data.points[i].joint.x() * kDegPerRad, i));
  return p;
}

Panel top_view_panel(const EmbeddingFigureData& data) {
  Panel p;
  p.title = "Site from above (boxes; dashed: inflated by the swing margin)";
  p.x_label = "x [m]";
  p.y_label = "y [m]";
  p.equal_aspect = true;
  for (std::size_t i = 0; i < data.obstacles.size(); ++i) {
    const EmbeddingFigureObstacle& o = data.obstacles[i];
    const std::string color = obstacle_color(o.name, i);
    p.polygons.push_back(filled(o.name, footprint(o.original), color, 0.30));
    Series inflated;
    inflated.style = LineStyle{color, 1.0, "5 3", 0.9};
    append_ring(inflated, footprint(o.inflated));
    p.series.push_back(std::move(inflated));
  }
  Series reach;
  reach.label = "boom reach L";
  reach.style = LineStyle{kLimitColor, 1.0, "2 3", 1.0};
  for (int k = 0; k <= 360; ++k) {
    const double a = k * std::numbers::pi / 180.0;
    reach.x.push_back(data.boom_length * std::cos(a));
    reach.y.push_back(data.boom_length * std::sin(a));
  }
  p.series.push_back(std::move(reach));
  p.series.push_back(legend_only("inflated box", "5 3"));
  p.markers.push_back(Marker{"pivot", 0.0, 0.0, "#444444", "cross", 5});
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const double rho = data.boom_length * std::sin(data.points[i].joint.x()), yaw = data.points[i].joint.y();
    p.markers.push_back(marker(data.points[i].label, rho * std::cos(yaw), rho * std::sin(yaw), i));
  }
  return p;
}

Panel side_view_panel(const EmbeddingFigureData& data) {
  Panel p;
  p.title = "Site from the side, looking along +y (boom and rope at the scenario points)";
  p.x_label = "x [m]";
  p.y_label = "z [m]";
  p.equal_aspect = true;
  for (std::size_t i = 0; i < data.obstacles.size(); ++i) {
    const EmbeddingFigureObstacle& o = data.obstacles[i];
    const std::string color = obstacle_color(o.name, i);
    p.polygons.push_back(filled(o.name, side_outline(o.original), color, 0.30));
    Series inflated;
    inflated.style = LineStyle{color, 1.0, "5 3", 0.9};
    append_ring(inflated, side_outline(o.inflated));
    p.series.push_back(std::move(inflated));
  }
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const double theta3 = data.points[i].joint.x(), yaw = data.points[i].joint.y();
    const double tip_x = data.boom_length * std::sin(theta3) * std::cos(yaw), tip_z = data.boom_length * std::cos(theta3);
    Series crane;
    crane.style = LineStyle{point_style(i).color, 1.2, "", 0.8};
    crane.x = {0.0, tip_x, tip_x};
    crane.y = {0.0, tip_z, tip_z - data.rope_length};
    p.series.push_back(std::move(crane));
    p.markers.push_back(marker(data.points[i].label, tip_x, tip_z - data.rope_length, i));
  }
  p.series.push_back(legend_only("inflated box", "5 3"));
  if (data.ground_z) p.hlines.push_back({*data.ground_z, LineStyle{"#8c6d31", 1.5, "", 1.0}, "ground"});
  p.markers.push_back(Marker{"pivot", 0.0, 0.0, "#444444", "cross", 5});
  return p;
}

Figure embedding_figure(const EmbeddingFigureData& data) {
  Figure f;
  f.title = data.title.empty() ? "Tangent embedding" : data.title;
  f.columns = 1;
  f.panel_width = 1000;
  f.panel_height = 500;
  f.panels = {joint_space_panel(data), top_view_panel(data), side_view_panel(data)};
  return f;
}

std::string render_embedding_svg(const EmbeddingFigureData& data) { return render_svg(embedding_figure(data)); }

}  // namespace boomgov::report
