// boomgov::report low-level SVG writer.
//
// SvgWriter appends SVG elements to an in-memory document and produces a
// standalone SVG 1.1 string (xmlns set, viewBox set, white background).
// Every piece of text and every attribute value is XML-escaped; every number
// is printed with a fixed small number of digits and never as "-0", "nan" or
// "inf".  It knows nothing about plots: boomgov/report/plot.hpp builds charts
// on top of it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace boomgov::report {

// A CSS colour ("#1f77b4", "steelblue", "rgb(1,2,3)").
struct Color {
  std::string css;
};

// A point in SVG user units (pixels; y grows downwards).
struct Point {
  double x = 0.0;
  double y = 0.0;
};

// Escapes & < > " ' for use in XML text and attribute values, and drops
// characters that XML 1.0 forbids (control characters other than tab, LF, CR).
std::string xml_escape(std::string_view text);

// A number with `significant_digits` significant digits (1..17, "%g" style):
// trailing zeros removed, exponent written compactly ("1.5e6", "2e-7"),
// "-0" printed as "0", and non-finite values printed as "0" (callers are
// expected to filter those out before, this only guarantees valid output).
std::string format_number(double value, int significant_digits = 4);

// A coordinate in user units: at most two decimals, trailing zeros removed,
// never "-0"; non-finite values print as "0", magnitudes clamped to 1e9.
std::string format_coord(double value);

// Stroke attributes.  An empty colour means "none".  `dash` is an SVG
// dash array such as "4 3" (anything other than digits, '.', ',' and spaces
// is rejected and the line is drawn solid).
struct StrokeAttrs {
  std::string color = "#000000";
  double width = 1.0;
  std::string dash;
  double opacity = 1.0;
};

// Fill attributes.  An empty colour means "none".
struct FillAttrs {
  std::string color = "none";
  double opacity = 1.0;
};

enum class TextAnchor { start, middle, end };

// Vertical placement of text relative to y (implemented with dy, which every
// renderer supports): baseline on y, centred on y, or hanging below y.
enum class TextBaseline { alphabetic, middle, hanging };

struct TextAttrs {
  double size = 11.0;  // font size in user units
  TextAnchor anchor = TextAnchor::start;
  TextBaseline baseline = TextBaseline::alphabetic;
  double rotate_deg = 0.0;  // rotation about (x, y), degrees, clockwise
  std::string color = "#222222";
  bool bold = false;
  double opacity = 1.0;
};

class SvgWriter {
 public:
  // A document of width x height user units; viewBox="0 0 width height".
  SvgWriter(double width, double height);

  double width() const { return width_; }
  double height() const { return height_; }

  // Font family for the whole document (default: a sans-serif stack).
  void set_font_family(std::string family) { font_family_ = std::move(family); }
  // Background colour painted under everything (default white; "" for none).
  void set_background(std::string color) { background_ = std::move(color); }

  // Defines <clipPath id="id"><rect .../></clipPath> in <defs>.
  void add_clip_rect(const std::string& id, double x, double y, double w, double h);

  // Opens <g> (optionally clipped by a clip path defined with add_clip_rect,
  // optionally with a class); end_group closes the innermost open group.
  void begin_group(const std::string& clip_id = {}, const std::string& css_class = {});
  void end_group();
  std::size_t open_groups() const { return depth_; }

  void line(double x1, double y1, double x2, double y2, const StrokeAttrs& stroke);
  void polyline(const std::vector<Point>& points, const StrokeAttrs& stroke);
  void polygon(const std::vector<Point>& points, const FillAttrs& fill,
               const std::optional<StrokeAttrs>& stroke = std::nullopt);
  void rect(double x, double y, double w, double h, const FillAttrs& fill,
            const std::optional<StrokeAttrs>& stroke = std::nullopt, double corner_radius = 0.0);
  void circle(double cx, double cy, double r, const FillAttrs& fill,
              const std::optional<StrokeAttrs>& stroke = std::nullopt);
  void text(double x, double y, std::string_view content, const TextAttrs& attrs);

  // The complete document (groups still open are closed in the output).
  std::string str() const;

 private:
  static void append_stroke(std::string& out, const StrokeAttrs& stroke);
  static void append_fill(std::string& out, const FillAttrs& fill);

  double width_;
  double height_;
  std::string font_family_ = "'DejaVu Sans', 'Liberation Sans', Arial, Helvetica, sans-serif";
  std::string background_ = "#ffffff";
  std::string defs_;
  std::string body_;
  std::size_t depth_ = 0;
};

}  // namespace boomgov::report
