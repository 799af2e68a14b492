// The tangent embedding as a crane engineer checks it: the joint space (theta4 across,
// theta3 up, in degrees) with each obstacle's true image boundary, its convex pieces and their
// edges drawn on as tangent lines, the joint limits and the scenario's points; and the site seen
// from above and from the side with the original and the inflated boxes.
//
// Plain data in (radians and metres); no compiler types.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "boomgov/report/plot.hpp"
#include "boomgov/runtime/safety.hpp"

namespace boomgov::report {

struct EmbeddingFigureObstacle {
  std::string name;
  Box original, inflated;  // crane frame [m]
  // Closed rings of its true image boundary (outer boundaries and holes), (theta3, theta4) [rad].
  std::vector<std::vector<Vector2>> boundary;
  bool dropped = false;  // image empty within the limits: drawn in the site views only
};

struct EmbeddingFigurePiece {
  std::vector<std::string> obstacles;  // drawn in the colour of the first
  std::string family = "load";         // load; boom, hook_block, ballast_arm drawn dashed
  std::vector<Vector2> vertices;       // (theta3, theta4) [rad], counter-clockwise
};

// An obstacle's image for one of the crane's bodies (boom, hook_block, ballast_arm): drawn dotted
// in the obstacle's colour, apart from the load's image.
struct EmbeddingFigureBodyImage {
  std::string family, obstacle;
  std::vector<std::vector<Vector2>> boundary;  // (theta3, theta4) [rad]
};

struct EmbeddingFigurePoint {
  std::string label;   // "start", "reference 1", ...
  Vector2 joint;       // (theta3, theta4) [rad]
};

struct EmbeddingFigureData {
  std::string title;
  double boom_length = 2.0, rope_length = 1.0;  // [m]
  double pitch_min = 0.0, pitch_max = 3.141592653589793;  // [rad]
  std::optional<double> yaw_min, yaw_max;                 // joint limits, when the site has them [rad]
  std::optional<double> ground_z;                         // [m]
  // Ranges shown in the joint space [rad]. Default theta4: the images that meet [-180, 180] deg
  // and the points, plus 10 deg, and room on the right for the legend; default theta3:
  // [0, 180] deg.
  std::optional<std::pair<double, double>> yaw_view, pitch_view;
  std::vector<EmbeddingFigureObstacle> obstacles;
  std::vector<EmbeddingFigurePiece> pieces;
  std::vector<EmbeddingFigureBodyImage> body_images;
  std::vector<EmbeddingFigurePoint> points;  // the first is drawn as the start
};

// The paper's colours (Fig. 3): blue for bricks, red for the wall, black for the mason, matched
// by name (case-insensitive); palette(index) otherwise.
std::string obstacle_color(const std::string& name, std::size_t index);

// theta4 [deg] across, theta3 [deg] up. A run report adds its (theta3, theta4) and v series to it.
Panel joint_space_panel(const EmbeddingFigureData& data);
Panel top_view_panel(const EmbeddingFigureData& data);   // x, y [m], equal aspect
Panel side_view_panel(const EmbeddingFigureData& data);  // x, z [m], equal aspect

// The three panels, stacked.
Figure embedding_figure(const EmbeddingFigureData& data);
std::string render_embedding_svg(const EmbeddingFigureData& data);

}  // namespace boomgov::report
