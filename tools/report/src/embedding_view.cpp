#include "boomgov/report/embedding_view.hpp"
#include "boomgov/runtime/units.hpp"

#include <algorithm>
#include <numbers>

namespace boomgov::report {

EmbeddingFigureData embedding_view(const Artifact& artifact, const std::vector<Scenario>& scenarios) {
  EmbeddingFigureData data;
  data.title = artifact.site_name + " - tangent embedding (" + std::to_string(artifact.polygons.size()) + " convex polygons)";
  data.boom_length = artifact.crane.boom_length;
  data.rope_length = artifact.crane.rope_length;
  data.pitch_min = artifact.limits.theta3_min;
  data.pitch_max = artifact.limits.theta3_max;
  for (const LinearConstraint& c : artifact.constraints) {
    if (c.kind == ConstraintKind::yaw_min) data.yaw_min = -c.d;
    if (c.kind == ConstraintKind::yaw_max) data.yaw_max = c.d;
    if (c.kind == ConstraintKind::ground || c.kind == ConstraintKind::pitch_max) data.pitch_max = std::min(data.pitch_max, c.d);
  }
  if (artifact.limits.ground_z > -1e8) data.ground_z = artifact.limits.ground_z;
  for (const ObstacleRecord& o : artifact.obstacles) {
    EmbeddingFigureObstacle f;
    f.name = o.box.name;
    f.original = o.box;
    f.inflated = o.inflated;
    f.dropped = o.dropped;
    for (const ImageOutlineData& ring : o.outline) {
      f.boundary.push_back(ring.outer);
      for (const auto& hole : ring.holes) f.boundary.push_back(hole);
    }
    data.obstacles.push_back(std::move(f));
  }
  for (const PolygonConstraint& p : artifact.polygons) data.pieces.push_back({p.obstacles, to_string(p.family), p.vertices});
  for (const BodyImageRecord& b : artifact.body_images_list) {
    EmbeddingFigureBodyImage f{to_string(b.family), b.obstacle, {}};
    for (const ImageOutlineData& ring : b.outline) {
      f.boundary.push_back(ring.outer);
      for (const auto& hole : ring.holes) f.boundary.push_back(hole);
    }
    data.body_images.push_back(std::move(f));
  }
  auto add_points = [&](const Scenario& s) {
    const std::string prefix = scenarios.size() > 1 ? s.name + ": " : "";
    data.points.push_back({prefix + "start", Vector2(s.initial_state(2), s.initial_state(3))});
    for (std::size_t r = 0; r < s.references.size(); ++r)
      data.points.push_back({prefix + "reference " + std::to_string(r + 1), s.references[r].target});
  };
  for (const Scenario& s : scenarios) add_points(s);
  return data;
}

std::string joint_space_svg(const Artifact& artifact, const Scenario& scenario, const SimulationResult& result,
                            const std::string& title, const std::vector<JointSpacePath>& paths) {
  EmbeddingFigureData data = embedding_view(artifact, {scenario});
  data.title = title;
  double lo = 1e300, hi = -1e300;
  for (const TrajectorySample& s : result.samples) {
    lo = std::min({lo, s.x(3), s.applied(1)});
    hi = std::max({hi, s.x(3), s.applied(1)});
  }
  for (const JointSpacePath& p : paths)
    for (const Vector2& v : p.points) {
      lo = std::min(lo, v(1));
      hi = std::max(hi, v(1));
    }
  // Room on the right for the legend, which lists every extra path.
  if (lo <= hi) data.yaw_view = std::make_pair(lo - 0.35, hi + 0.35 + (paths.empty() ? 0.0 : 0.9));
  Panel panel = joint_space_panel(data);
  Series state, applied;
  state.label = "(theta4, theta3) of the crane";
  state.style = {"#c71585", 2.0, "", 1.0};  // colours no obstacle uses
  applied.label = "applied reference v";
  applied.style = {"#111111", 1.5, "5 3", 1.0};
  for (const TrajectorySample& s : result.samples) {
    state.x.push_back(s.x(3) * kDegPerRad);
    state.y.push_back(s.x(2) * kDegPerRad);
    applied.x.push_back(s.applied(1) * kDegPerRad);
    applied.y.push_back(s.applied(0) * kDegPerRad);
  }
  for (const JointSpacePath& p : paths) {
    Series s;
    s.label = p.label;
    s.style = {p.color, 2.0, p.dash, 1.0};
    for (const Vector2& v : p.points) {
      s.x.push_back(v(1) * kDegPerRad);
      s.y.push_back(v(0) * kDegPerRad);
    }
    panel.series.push_back(s);
  }
  if (!result.samples.empty()) {
    panel.series.push_back(state);
    panel.series.push_back(applied);
  }
  Figure figure;
  figure.title = title;
  figure.columns = 1;
  figure.panel_width = 1100;
  figure.panel_height = 620;
  figure.panels.push_back(panel);
  return render_svg(figure);
}

}  // namespace boomgov::report
