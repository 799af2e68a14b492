// boomgov::report charts: plain data in, a standalone SVG string (or file) out.
//
// A Figure is a grid of Panels; each Panel has axes with "nice" 1-2-5 ticks,
// a title, axis titles, a legend, and draws polygons, polylines, reference
// lines and markers clipped to its plot area.  Also: a tiny HTML page and
// table writer for report.html.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "boomgov/report/svg.hpp"

namespace boomgov::report {

// Line style.  An empty colour means "pick palette(i)" where i is the index
// of the item in its panel's list.  width in pixels; dash an SVG dash array
// ("4 3"), empty for solid.
struct LineStyle {
  std::string color = "#1f77b4";
  double width = 1.5;
  std::string dash;
  double opacity = 1.0;
};

// Fill style of a polygon.  An empty colour means palette(i); an empty stroke
// means no outline.
struct FillStyle {
  std::string color = "#1f77b4";
  double opacity = 0.25;
  std::string stroke = "";
  double stroke_width = 1.0;
};

// A polyline.  A non-finite x or y breaks the line there.
struct Series {
  std::string label;
  std::vector<double> x, y;
  LineStyle style;
};

// A closed, filled polygon (non-finite vertices are skipped).
struct Polygon {
  std::string label;
  std::vector<double> x, y;
  FillStyle style;
};

// A point marker.  shape: circle | square | cross | triangle (anything else
// draws a circle); size is the marker's half-width (radius) in pixels; an
// empty colour means palette(i).
struct Marker {
  std::string label;
  double x = 0.0, y = 0.0;
  std::string color;
  std::string shape = "circle";
  double size = 5;
};

// A horizontal reference line across the panel (e.g. a limit).
struct HLine {
  double y = 0.0;
  LineStyle style;
  std::string label;
};

// A vertical reference line across the panel.
struct VLine {
  double x = 0.0;
  LineStyle style;
  std::string label;
};

struct Panel {
  std::string title, x_label, y_label;
  // Axis ranges; automatic (data range plus 5 % padding) when absent.
  std::optional<std::pair<double, double>> x_range, y_range;
  // Same scale on both axes (maps: top / side views, joint-space embeddings).
  // The ranges are widened about their centres so the plot area is filled.
  bool equal_aspect = false;
  std::vector<Polygon> polygons;
  std::vector<Series> series;
  std::vector<Marker> markers;
  std::vector<HLine> hlines;
  std::vector<VLine> vlines;
  bool legend = true;
};

struct Figure {
  std::string title;
  int columns = 1;
  double panel_width = 640, panel_height = 300;
  std::vector<Panel> panels;
};

// The whole figure as a standalone SVG document.
std::string render_svg(const Figure& figure);

// A default categorical palette (10 colours), palette(i) cycles.
std::string palette(std::size_t index);

// A self-contained HTML page: the title as <h1>, then one <section> per
// (heading, raw HTML content) pair.  Title and headings are escaped, the
// content is inserted as is.
std::string html_page(const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& sections);

// An HTML <table> with one header row; every cell is escaped.  Rows shorter
// than the header are padded with empty cells; numeric cells are right-aligned.
std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows);

// ---- Building blocks, exposed for tests and for callers that need them ----

// Tick positions with a 1-2-5 step: the smallest step m*10^k (m in {1,2,5})
// giving at most max_ticks ticks inside [lo, hi]; labels are formatted with
// just enough decimals for the step (scientific notation for very large or
// very small magnitudes), never "-0".
struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  double step = 0.0;
};
Ticks nice_ticks(double lo, double hi, int max_ticks = 8);

// The automatic range of data values [lo, hi]: 5 % padding on each side; a
// degenerate range (all values equal, or no finite data) gets a non-zero span.
std::pair<double, double> padded_range(double lo, double hi);

// Where a panel lands inside its cell of the figure: the plot area (figure
// pixels), the final data ranges, and the ticks.  The left and right margins
// are at least what the tick labels need, and at least min_left / min_right:
// render_svg passes the largest margins of each grid column so that the plot
// areas of panels stacked in one column line up (shared time axes).
struct PanelLayout {
  double plot_x = 0.0, plot_y = 0.0, plot_width = 0.0, plot_height = 0.0;
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  Ticks x_ticks, y_ticks;
  double to_px_x(double x) const { return plot_x + (x - x_min) / (x_max - x_min) * plot_width; }
  double to_px_y(double y) const { return plot_y + (y_max - y) / (y_max - y_min) * plot_height; }
  double x_scale() const { return plot_width / (x_max - x_min); }   // pixels per x unit
  double y_scale() const { return plot_height / (y_max - y_min); }  // pixels per y unit
};
PanelLayout layout_panel(const Panel& panel, double cell_x, double cell_y, double cell_width,
                         double cell_height, double min_left = 0.0, double min_right = 0.0);

// Min/max decimation of a polyline given in pixels: consecutive points that
// fall in the same pixel column (floor(x)) are replaced by that column's
// minimum-y and maximum-y points (kept in their original order); the first
// and last points are always kept.  At most 2 points per column run, plus 2.
std::vector<Point> decimate_minmax(const std::vector<Point>& points);

}  // namespace boomgov::report
