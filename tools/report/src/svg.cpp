#include "boomgov/report/svg.hpp"
#include "boomgov/report/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace boomgov::report {

namespace {

// True when the formatted number is a (possibly signed) zero: "-0", "-0.00".
bool is_signed_zero_text(const std::string& s) {
  if (s.empty() || s[0] != '-') return false;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i] == 'e' || s[i] == 'E') break;
    if (s[i] != '0' && s[i] != '.') return false;
  }
  return true;
}


// Keeps only a plain SVG dash array (digits, '.', ',', spaces).
std::string sanitize_dash(const std::string& dash) {
  bool has_digit = false;
  for (char c : dash) {
    if (c >= '0' && c <= '9') {
      has_digit = true;
    } else if (c != '.' && c != ',' && c != ' ') {
      return {};
    }
  }
  return has_digit ? dash : std::string{};
}

double clamp01(double v) {
  if (!std::isfinite(v)) return 1.0;
  return std::clamp(v, 0.0, 1.0);
}

std::string color_or_none(const std::string& color) {
  return color.empty() ? std::string("none") : xml_escape(color);
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') break;  // not allowed in XML 1.0
        out += ch;
    }
  }
  return out;
}

std::string format_number(double value, int significant_digits) {
  if (!std::isfinite(value)) return "0";
  const int digits = std::clamp(significant_digits, 1, 17);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  std::string s = compact_exponent(buf);
  if (is_signed_zero_text(s)) s.erase(0, 1);
  return s;
}

std::string format_coord(double value) {
  if (!std::isfinite(value)) return "0";
  value = std::clamp(value, -1e9, 1e9);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", value);
  std::string s = buf;
  if (const auto dot = s.find('.'); dot != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (is_signed_zero_text(s)) s.erase(0, 1);
  return s;
}

SvgWriter::SvgWriter(double width, double height)
    : width_(std::isfinite(width) && width > 0 ? width : 1.0),
      height_(std::isfinite(height) && height > 0 ? height : 1.0) {}

void SvgWriter::append_stroke(std::string& out, const StrokeAttrs& stroke) {
  out += " stroke=\"" + color_or_none(stroke.color) + "\"";
  if (stroke.color.empty()) return;
  const double w = std::isfinite(stroke.width) && stroke.width >= 0 ? stroke.width : 1.0;
  out += " stroke-width=\"" + format_number(w, 3) + "\"";
  if (const auto dash = sanitize_dash(stroke.dash); !dash.empty()) {
    out += " stroke-dasharray=\"" + dash + "\"";
  }
  if (const double o = clamp01(stroke.opacity); o < 1.0) {
    out += " stroke-opacity=\"" + format_number(o, 3) + "\"";
  }
}

void SvgWriter::append_fill(std::string& out, const FillAttrs& fill) {
  out += " fill=\"" + color_or_none(fill.color) + "\"";
  if (fill.color.empty()) return;
  if (const double o = clamp01(fill.opacity); o < 1.0) {
    out += " fill-opacity=\"" + format_number(o, 3) + "\"";
  }
}

void SvgWriter::add_clip_rect(const std::string& id, double x, double y, double w, double h) {
  defs_ += "<clipPath id=\"" + xml_escape(id) + "\"><rect x=\"" + format_coord(x) + "\" y=\"" +
           format_coord(y) + "\" width=\"" + format_coord(std::max(0.0, w)) + "\" height=\"" +
           format_coord(std::max(0.0, h)) + "\"/></clipPath>\n";
}

void SvgWriter::begin_group(const std::string& clip_id, const std::string& css_class) {
  body_ += "<g";
  if (!css_class.empty()) body_ += " class=\"" + xml_escape(css_class) + "\"";
  if (!clip_id.empty()) body_ += " clip-path=\"url(#" + xml_escape(clip_id) + ")\"";
  body_ += ">\n";
  ++depth_;
}

void SvgWriter::end_group() {
  if (depth_ == 0) return;
  body_ += "</g>\n";
  --depth_;
}

void SvgWriter::line(double x1, double y1, double x2, double y2, const StrokeAttrs& stroke) {
  body_ += "<line x1=\"" + format_coord(x1) + "\" y1=\"" + format_coord(y1) + "\" x2=\"" +
           format_coord(x2) + "\" y2=\"" + format_coord(y2) + "\"";
  append_stroke(body_, stroke);
  body_ += "/>\n";
}

void SvgWriter::polyline(const std::vector<Point>& points, const StrokeAttrs& stroke) {
  if (points.size() < 2) return;
  body_ += "<polyline points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i) body_ += ' ';
    body_ += format_coord(points[i].x);
    body_ += ',';
    body_ += format_coord(points[i].y);
  }
  body_ += "\" fill=\"none\" stroke-linejoin=\"round\"";
  append_stroke(body_, stroke);
  body_ += "/>\n";
}

void SvgWriter::polygon(const std::vector<Point>& points, const FillAttrs& fill,
                        const std::optional<StrokeAttrs>& stroke) {
  if (points.size() < 3) return;
  body_ += "<polygon points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i) body_ += ' ';
    body_ += format_coord(points[i].x);
    body_ += ',';
    body_ += format_coord(points[i].y);
  }
  body_ += "\"";
  append_fill(body_, fill);
  if (stroke) {
    body_ += " stroke-linejoin=\"round\"";
    append_stroke(body_, *stroke);
  }
  body_ += "/>\n";
}

void SvgWriter::rect(double x, double y, double w, double h, const FillAttrs& fill,
                     const std::optional<StrokeAttrs>& stroke, double corner_radius) {
  body_ += "<rect x=\"" + format_coord(x) + "\" y=\"" + format_coord(y) + "\" width=\"" +
           format_coord(std::max(0.0, w)) + "\" height=\"" + format_coord(std::max(0.0, h)) + "\"";
  if (corner_radius > 0 && std::isfinite(corner_radius)) {
    body_ += " rx=\"" + format_coord(corner_radius) + "\"";
  }
  append_fill(body_, fill);
  if (stroke) append_stroke(body_, *stroke);
  body_ += "/>\n";
}

void SvgWriter::circle(double cx, double cy, double r, const FillAttrs& fill,
                       const std::optional<StrokeAttrs>& stroke) {
  body_ += "<circle cx=\"" + format_coord(cx) + "\" cy=\"" + format_coord(cy) + "\" r=\"" +
           format_coord(std::max(0.0, r)) + "\"";
  append_fill(body_, fill);
  if (stroke) append_stroke(body_, *stroke);
  body_ += "/>\n";
}

void SvgWriter::text(double x, double y, std::string_view content, const TextAttrs& attrs) {
  body_ += "<text x=\"" + format_coord(x) + "\" y=\"" + format_coord(y) + "\"";
  switch (attrs.baseline) {
    case TextBaseline::alphabetic: break;
    case TextBaseline::middle: body_ += " dy=\"0.35em\""; break;
    case TextBaseline::hanging: body_ += " dy=\"0.75em\""; break;
  }
  const double size = std::isfinite(attrs.size) && attrs.size > 0 ? attrs.size : 11.0;
  body_ += " font-size=\"" + format_number(size, 3) + "\"";
  switch (attrs.anchor) {
    case TextAnchor::start: break;
    case TextAnchor::middle: body_ += " text-anchor=\"middle\""; break;
    case TextAnchor::end: body_ += " text-anchor=\"end\""; break;
  }
  if (attrs.bold) body_ += " font-weight=\"bold\"";
  body_ += " fill=\"" + color_or_none(attrs.color) + "\"";
  if (const double o = clamp01(attrs.opacity); o < 1.0) {
    body_ += " fill-opacity=\"" + format_number(o, 3) + "\"";
  }
  if (attrs.rotate_deg != 0.0 && std::isfinite(attrs.rotate_deg)) {
    body_ += " transform=\"rotate(" + format_number(attrs.rotate_deg, 4) + " " + format_coord(x) +
             " " + format_coord(y) + ")\"";
  }
  body_ += ">";
  body_ += xml_escape(content);
  body_ += "</text>\n";
}

std::string SvgWriter::str() const {
  std::string out;
  out.reserve(body_.size() + defs_.size() + 512);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + format_coord(width_) +
         "\" height=\"" + format_coord(height_) + "\" viewBox=\"0 0 " + format_coord(width_) + " " +
         format_coord(height_) + "\"";
  if (!font_family_.empty()) out += " font-family=\"" + xml_escape(font_family_) + "\"";
  out += ">\n";
  if (!defs_.empty()) out += "<defs>\n" + defs_ + "</defs>\n";
  if (!background_.empty()) {
    out += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"" + xml_escape(background_) +
           "\"/>\n";
  }
  out += body_;
  for (std::size_t i = 0; i < depth_; ++i) out += "</g>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace boomgov::report
