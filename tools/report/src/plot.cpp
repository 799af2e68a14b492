#include "boomgov/report/plot.hpp"
#include "boomgov/report/numbers.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>

namespace boomgov::report {

namespace {

// ---- Look ----------------------------------------------------------------
constexpr double kTickFont = 11.0;
constexpr double kAxisTitleFont = 12.0;
constexpr double kPanelTitleFont = 13.0;
constexpr double kFigureTitleFont = 16.0;
constexpr double kLegendFont = 11.0;
constexpr double kTickLength = 4.0;
constexpr double kFigureTitleHeight = 34.0;
const char* const kTextColor = "#222222";
const char* const kAxisColor = "#555555";
const char* const kGridColor = "#e6e6e6";

// Width of text in a sans-serif font, estimated (about 0.6 em per character,
// generous for digits so that labels never collide).  Counts UTF-8 code points.
double text_width(std::string_view s, double size, bool bold = false) {
  std::size_t n = 0;
  for (char c : s) {
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  }
  return static_cast<double>(n) * size * (bold ? 0.64 : 0.6);
}

// Cuts text (at code point boundaries) so that it fits max_width, adding "…".
std::string fit_text(const std::string& s, double size, double max_width, bool bold = false) {
  if (text_width(s, size, bold) <= max_width) return s;
  std::vector<std::size_t> starts;  // byte offsets of code points
  for (std::size_t i = 0; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) starts.push_back(i);
  }
  const double per_char = size * (bold ? 0.64 : 0.6);
  const auto keep = static_cast<std::size_t>(std::max(0.0, std::floor(max_width / per_char) - 1.0));
  if (keep >= starts.size()) return s;
  return s.substr(0, starts[keep]) + "\xE2\x80\xA6";  // U+2026
}

bool finite(double v) { return std::isfinite(v); }

// ---- Number formatting for tick labels -------------------------------------
std::string strip_negative_zero(std::string s) {
  if (s.empty() || s[0] != '-') return s;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i] == 'e') break;
    if (s[i] != '0' && s[i] != '.') return s;
  }
  return s.substr(1);
}


// Label for a tick value on an axis with step `step` (= m * 10^k) whose
// largest magnitude is `magnitude`.
std::string format_tick(double value, double step, double magnitude) {
  if (!finite(value)) return "";
  if (std::fabs(value) < step * 1e-9) value = 0.0;
  const int k = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  char buf[64];
  if (magnitude >= 1e6 || magnitude < 1e-3) {
    // Scientific, each value with just the mantissa digits the step needs
    // ("5e-6", "1e-5", "1.5e-5").
    if (value == 0.0) return "0";
    const int e = static_cast<int>(std::floor(std::log10(std::fabs(value)) + 1e-9));
    const int decimals = std::clamp(e - k, 0, 8);
    std::snprintf(buf, sizeof buf, "%.*e", decimals, value);
    std::string label = compact_exponent(buf);
    const auto epos = label.find('e');
    std::string mantissa = label.substr(0, epos);
    if (mantissa.find('.') != std::string::npos) {  // "1.0e-5" -> "1e-5"
      while (mantissa.back() == '0') mantissa.pop_back();
      if (mantissa.back() == '.') mantissa.pop_back();
    }
    return strip_negative_zero(mantissa + (epos == std::string::npos ? "" : label.substr(epos)));
  }
  const int decimals = std::clamp(-k, 0, 12);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return strip_negative_zero(buf);
}

// ---- Geometry --------------------------------------------------------------
struct Rect {
  double x0, y0, x1, y1;
  Rect expanded(double m) const { return {x0 - m, y0 - m, x1 + m, y1 + m}; }
  bool contains(const Point& p) const { return p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1; }
};

// Liang-Barsky: the parameter interval [t0, t1] of segment a-b inside r.
bool clip_segment(const Point& a, const Point& b, const Rect& r, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const std::array<double, 4> p{-dx, dx, -dy, dy};
  const std::array<double, 4> q{a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0.0) {
        if (t > t1) return false;
        t0 = std::max(t0, t);
      } else {
        if (t < t0) return false;
        t1 = std::min(t1, t);
      }
    }
  }
  return true;
}

Point lerp(const Point& a, const Point& b, double t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
}

// The pieces of a polyline inside r.
std::vector<std::vector<Point>> clip_polyline(const std::vector<Point>& pts, const Rect& r) {
  std::vector<std::vector<Point>> runs;
  bool open = false;  // the last run ends at pts[i] (unclipped)
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    double t0 = 0.0, t1 = 1.0;
    if (!clip_segment(pts[i], pts[i + 1], r, t0, t1)) {
      open = false;
      continue;
    }
    const Point b = t1 >= 1.0 ? pts[i + 1] : lerp(pts[i], pts[i + 1], t1);
    if (open && t0 <= 0.0) {
      runs.back().push_back(b);
    } else {
      runs.push_back({t0 <= 0.0 ? pts[i] : lerp(pts[i], pts[i + 1], t0), b});
    }
    open = t1 >= 1.0;
  }
  return runs;
}

// Sutherland-Hodgman clipping of a polygon against a rectangle.
std::vector<Point> clip_polygon(std::vector<Point> poly, const Rect& r) {
  auto clip_edge = [](const std::vector<Point>& in, auto inside, auto intersect) {
    std::vector<Point> out;
    if (in.empty()) return out;
    out.reserve(in.size() + 4);
    Point prev = in.back();
    bool prev_in = inside(prev);
    for (const Point& cur : in) {
      const bool cur_in = inside(cur);
      if (cur_in != prev_in) out.push_back(intersect(prev, cur));
      if (cur_in) out.push_back(cur);
      prev = cur;
      prev_in = cur_in;
    }
    return out;
  };
  auto at_x = [](double x) {
    return [x](const Point& a, const Point& b) {
      return lerp(a, b, (x - a.x) / (b.x - a.x));
    };
  };
  auto at_y = [](double y) {
    return [y](const Point& a, const Point& b) {
      return lerp(a, b, (y - a.y) / (b.y - a.y));
    };
  };
  poly = clip_edge(poly, [&](const Point& p) { return p.x >= r.x0; }, at_x(r.x0));
  poly = clip_edge(poly, [&](const Point& p) { return p.x <= r.x1; }, at_x(r.x1));
  poly = clip_edge(poly, [&](const Point& p) { return p.y >= r.y0; }, at_y(r.y0));
  poly = clip_edge(poly, [&](const Point& p) { return p.y <= r.y1; }, at_y(r.y1));
  return poly;
}

// ---- Styles ------------------------------------------------------------------
StrokeAttrs stroke_of(const LineStyle& s, std::size_t index) {
  StrokeAttrs a;
  a.color = s.color.empty() ? palette(index) : s.color;
  a.width = finite(s.width) && s.width >= 0 ? s.width : 1.5;
  a.dash = s.dash;
  a.opacity = s.opacity;
  return a;
}

FillAttrs fill_of(const FillStyle& s, std::size_t index) {
  return FillAttrs{s.color.empty() ? palette(index) : s.color, s.opacity};
}

std::optional<StrokeAttrs> outline_of(const FillStyle& s) {
  if (s.stroke.empty()) return std::nullopt;
  StrokeAttrs a;
  a.color = s.stroke;
  a.width = finite(s.stroke_width) && s.stroke_width >= 0 ? s.stroke_width : 1.0;
  return a;
}

void draw_marker(SvgWriter& w, double cx, double cy, const std::string& shape, double size,
                 const std::string& color) {
  const double s = finite(size) && size > 0 ? std::min(size, 50.0) : 5.0;
  const StrokeAttrs halo{"#ffffff", 1.0, "", 1.0};
  const FillAttrs fill{color, 1.0};
  if (shape == "square") {
    w.rect(cx - s * 0.9, cy - s * 0.9, s * 1.8, s * 1.8, fill, halo);
  } else if (shape == "triangle") {
    w.polygon({{cx, cy - s * 1.15}, {cx + s, cy + s * 0.6}, {cx - s, cy + s * 0.6}}, fill, halo);
  } else if (shape == "cross") {
    const StrokeAttrs st{color, std::max(1.5, s / 2.5), "", 1.0};
    w.line(cx - s, cy - s, cx + s, cy + s, st);
    w.line(cx - s, cy + s, cx + s, cy - s, st);
  } else {
    w.circle(cx, cy, s, fill, halo);
  }
}

// ---- Data bounds ---------------------------------------------------------------
struct Bounds {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!finite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

void data_bounds(const Panel& p, Bounds& bx, Bounds& by) {
  auto add_xy = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    const std::size_t n = std::min(xs.size(), ys.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (finite(xs[i]) && finite(ys[i])) {
        bx.add(xs[i]);
        by.add(ys[i]);
      }
    }
  };
  for (const auto& s : p.series) add_xy(s.x, s.y);
  for (const auto& g : p.polygons) add_xy(g.x, g.y);
  for (const auto& m : p.markers) {
    if (finite(m.x) && finite(m.y)) {
      bx.add(m.x);
      by.add(m.y);
    }
  }
  for (const auto& h : p.hlines) by.add(h.y);
  for (const auto& v : p.vlines) bx.add(v.x);
}

std::pair<double, double> axis_range(const std::optional<std::pair<double, double>>& given,
                                     const Bounds& data) {
  if (given && finite(given->first) && finite(given->second) && given->first != given->second) {
    return std::minmax(given->first, given->second);
  }
  if (given && finite(given->first) && given->first == given->second) {
    return padded_range(given->first, given->second);  // degenerate: widen, but keep it centred
  }
  if (data.empty()) return {0.0, 1.0};
  return padded_range(data.lo, data.hi);
}

double max_label_width(const Ticks& t, double size) {
  double w = 0.0;
  for (const auto& l : t.labels) w = std::max(w, text_width(l, size));
  return w;
}

// ---- Legend ------------------------------------------------------------------
struct LegendEntry {
  enum class Kind { line, fill, marker } kind;
  std::string label;
  StrokeAttrs stroke;                 // line
  FillAttrs fill;                     // fill, marker
  std::optional<StrokeAttrs> outline; // fill
  std::string shape;                  // marker
  double size = 5.0;                  // marker
};

std::vector<LegendEntry> legend_entries(const Panel& p) {
  std::vector<LegendEntry> out;
  auto add = [&](LegendEntry e) {
    if (e.label.empty()) return;
    for (const auto& o : out) {
      const std::string& oc = o.kind == LegendEntry::Kind::line ? o.stroke.color : o.fill.color;
      const std::string& ec = e.kind == LegendEntry::Kind::line ? e.stroke.color : e.fill.color;
      if (o.kind == e.kind && o.label == e.label && oc == ec) return;  // one entry per label
    }
    out.push_back(std::move(e));
  };
  for (std::size_t i = 0; i < p.series.size(); ++i) {
    LegendEntry e{LegendEntry::Kind::line, p.series[i].label, stroke_of(p.series[i].style, i), {}, {}, {}, 5.0};
    add(std::move(e));
  }
  for (std::size_t i = 0; i < p.hlines.size(); ++i) {
    add({LegendEntry::Kind::line, p.hlines[i].label, stroke_of(p.hlines[i].style, i), {}, {}, {}, 5.0});
  }
  for (std::size_t i = 0; i < p.vlines.size(); ++i) {
    add({LegendEntry::Kind::line, p.vlines[i].label, stroke_of(p.vlines[i].style, i), {}, {}, {}, 5.0});
  }
  for (std::size_t i = 0; i < p.polygons.size(); ++i) {
    const auto& g = p.polygons[i];
    add({LegendEntry::Kind::fill, g.label, {}, fill_of(g.style, i), outline_of(g.style), {}, 5.0});
  }
  for (std::size_t i = 0; i < p.markers.size(); ++i) {
    const auto& m = p.markers[i];
    add({LegendEntry::Kind::marker, m.label, {}, FillAttrs{m.color.empty() ? palette(i) : m.color, 1.0},
         {}, m.shape, m.size});
  }
  return out;
}

void draw_legend(SvgWriter& w, const Panel& p, const PanelLayout& L) {
  std::vector<LegendEntry> entries = legend_entries(p);
  if (entries.empty()) return;
  constexpr double row_h = 16.0, pad = 6.0, swatch_w = 22.0, gap = 6.0, inset = 8.0;
  const double max_rows_d = std::floor((L.plot_height - 2 * inset - 2 * pad + 4) / row_h);
  const std::size_t max_rows = max_rows_d < 1 ? 0 : static_cast<std::size_t>(max_rows_d);
  if (max_rows == 0) return;
  std::size_t hidden = 0;
  if (entries.size() > max_rows) {
    hidden = entries.size() - (max_rows - 1);
    entries.resize(max_rows - 1);
  }
  const double max_text = std::max(40.0, L.plot_width * 0.55 - 2 * pad - swatch_w - gap);
  std::vector<std::string> labels;
  double text_w = 0.0;
  for (const auto& e : entries) {
    labels.push_back(fit_text(e.label, kLegendFont, max_text));
    text_w = std::max(text_w, text_width(labels.back(), kLegendFont));
  }
  std::string more;
  if (hidden > 0) {
    more = "+" + std::to_string(hidden) + " more";
    text_w = std::max(text_w, text_width(more, kLegendFont));
  }
  const std::size_t rows = entries.size() + (hidden > 0 ? 1 : 0);
  const double box_w = pad + swatch_w + gap + text_w + pad;
  const double box_h = 2 * (pad - 2) + static_cast<double>(rows) * row_h;
  const double bx = L.plot_x + L.plot_width - inset - box_w;
  const double by = L.plot_y + inset;

  w.begin_group({}, "legend");
  w.rect(bx, by, box_w, box_h, FillAttrs{"#ffffff", 0.85}, StrokeAttrs{"#bbbbbb", 0.8, "", 1.0}, 3.0);
  TextAttrs ta;
  ta.size = kLegendFont;
  ta.baseline = TextBaseline::middle;
  ta.color = kTextColor;
  for (std::size_t i = 0; i < rows; ++i) {
    const double cy = by + (pad - 2) + row_h * (static_cast<double>(i) + 0.5);
    const double sx = bx + pad;
    if (i == entries.size()) {
      ta.color = "#666666";
      w.text(sx + swatch_w + gap, cy, more, ta);
      break;
    }
    const auto& e = entries[i];
    switch (e.kind) {
      case LegendEntry::Kind::line: {
        StrokeAttrs st = e.stroke;
        st.width = std::clamp(st.width, 1.0, 3.0);
        w.line(sx, cy, sx + swatch_w, cy, st);
        break;
      }
      case LegendEntry::Kind::fill: {
        FillAttrs f = e.fill;
        f.opacity = std::max(finite(f.opacity) ? f.opacity : 1.0, 0.3);
        StrokeAttrs st = e.outline ? *e.outline : StrokeAttrs{e.fill.color, 1.0, "", 0.9};
        st.width = std::clamp(st.width, 0.5, 2.0);
        w.rect(sx + 2, cy - 5, swatch_w - 4, 10, f, st);
        break;
      }
      case LegendEntry::Kind::marker:
        draw_marker(w, sx + swatch_w / 2, cy, e.shape, std::min(e.size, 5.0), e.fill.color);
        break;
    }
    w.text(sx + swatch_w + gap, cy, labels[i], ta);
  }
  w.end_group();
}

// ---- One panel ----------------------------------------------------------------
void draw_panel(SvgWriter& w, const Panel& p, std::size_t index, double cx, double cy, double cw,
                double ch, double min_left, double min_right) {
  const PanelLayout L = layout_panel(p, cx, cy, cw, ch, min_left, min_right);
  const Rect plot{L.plot_x, L.plot_y, L.plot_x + L.plot_width, L.plot_y + L.plot_height};
  w.begin_group({}, "panel");

  // Grid.
  const StrokeAttrs grid{kGridColor, 0.7, "", 1.0};
  for (double v : L.x_ticks.values) {
    const double x = L.to_px_x(v);
    w.line(x, plot.y0, x, plot.y1, grid);
  }
  for (double v : L.y_ticks.values) {
    const double y = L.to_px_y(v);
    w.line(plot.x0, y, plot.x1, y, grid);
  }

  // Data, clipped to the plot area.
  const std::string clip_id = "plot-clip-" + std::to_string(index);
  w.add_clip_rect(clip_id, plot.x0, plot.y0, L.plot_width, L.plot_height);
  w.begin_group(clip_id, "data");

  for (std::size_t i = 0; i < p.polygons.size(); ++i) {
    const Polygon& g = p.polygons[i];
    const std::size_t n = std::min(g.x.size(), g.y.size());
    std::vector<Point> pts;
    pts.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (!finite(g.x[k]) || !finite(g.y[k])) continue;
      const Point q{L.to_px_x(g.x[k]), L.to_px_y(g.y[k])};
      if (!finite(q.x) || !finite(q.y)) continue;
      if (!pts.empty() && pts.back().x == q.x && pts.back().y == q.y) continue;
      pts.push_back(q);
    }
    const auto outline = outline_of(g.style);
    const double m = 2.0 + (outline ? outline->width : 0.0);
    pts = clip_polygon(std::move(pts), plot.expanded(m));
    if (pts.size() >= 3) w.polygon(pts, fill_of(g.style, i), outline);
  }

  for (std::size_t i = 0; i < p.series.size(); ++i) {
    const Series& s = p.series[i];
    const StrokeAttrs st = stroke_of(s.style, i);
    const Rect box = plot.expanded(2.0 + 2.0 * st.width);
    const std::size_t n = std::min(s.x.size(), s.y.size());
    std::vector<Point> run;
    auto flush = [&]() {
      if (run.size() == 1) {
        if (box.contains(run[0])) w.circle(run[0].x, run[0].y, std::max(0.75, st.width), FillAttrs{st.color, st.opacity});
      } else if (run.size() >= 2) {
        for (const auto& piece : clip_polyline(decimate_minmax(run), box)) w.polyline(piece, st);
      }
      run.clear();
    };
    for (std::size_t k = 0; k < n; ++k) {
      const Point q{L.to_px_x(s.x[k]), L.to_px_y(s.y[k])};
      if (!finite(s.x[k]) || !finite(s.y[k]) || !finite(q.x) || !finite(q.y)) {
        flush();
        continue;
      }
      run.push_back(q);
    }
    flush();
  }

  for (std::size_t i = 0; i < p.hlines.size(); ++i) {
    const HLine& h = p.hlines[i];
    if (!finite(h.y)) continue;
    const double y = L.to_px_y(h.y);
    if (y < plot.y0 - 10 || y > plot.y1 + 10) continue;
    w.line(plot.x0, y, plot.x1, y, stroke_of(h.style, i));
  }
  for (std::size_t i = 0; i < p.vlines.size(); ++i) {
    const VLine& v = p.vlines[i];
    if (!finite(v.x)) continue;
    const double x = L.to_px_x(v.x);
    if (x < plot.x0 - 10 || x > plot.x1 + 10) continue;
    w.line(x, plot.y0, x, plot.y1, stroke_of(v.style, i));
  }

  for (std::size_t i = 0; i < p.markers.size(); ++i) {
    const Marker& m = p.markers[i];
    if (!finite(m.x) || !finite(m.y)) continue;
    const Point q{L.to_px_x(m.x), L.to_px_y(m.y)};
    if (!plot.expanded(60.0).contains(q)) continue;
    draw_marker(w, q.x, q.y, m.shape, m.size, m.color.empty() ? palette(i) : m.color);
  }
  w.end_group();  // data

  // Frame, ticks and labels.
  const StrokeAttrs axis{kAxisColor, 0.8, "", 1.0};
  w.rect(plot.x0, plot.y0, L.plot_width, L.plot_height, FillAttrs{"", 1.0}, axis);
  TextAttrs tick_text;
  tick_text.size = kTickFont;
  tick_text.color = "#333333";
  tick_text.anchor = TextAnchor::middle;
  tick_text.baseline = TextBaseline::hanging;
  for (std::size_t k = 0; k < L.x_ticks.values.size(); ++k) {
    const double x = L.to_px_x(L.x_ticks.values[k]);
    w.line(x, plot.y1, x, plot.y1 + kTickLength, axis);
    w.text(x, plot.y1 + kTickLength + 3, L.x_ticks.labels[k], tick_text);
  }
  tick_text.anchor = TextAnchor::end;
  tick_text.baseline = TextBaseline::middle;
  for (std::size_t k = 0; k < L.y_ticks.values.size(); ++k) {
    const double y = L.to_px_y(L.y_ticks.values[k]);
    w.line(plot.x0 - kTickLength, y, plot.x0, y, axis);
    w.text(plot.x0 - kTickLength - 3, y, L.y_ticks.labels[k], tick_text);
  }

  TextAttrs title_text;
  title_text.size = kAxisTitleFont;
  title_text.color = kTextColor;
  title_text.anchor = TextAnchor::middle;
  if (!p.x_label.empty()) {
    const std::string label = fit_text(p.x_label, kAxisTitleFont, cw - 16);
    w.text((plot.x0 + plot.x1) / 2, plot.y1 + kTickLength + 3 + kTickFont + 6 + kAxisTitleFont * 0.8,
           label, title_text);
  }
  if (!p.y_label.empty()) {
    const std::string label = fit_text(p.y_label, kAxisTitleFont, L.plot_height + 20);
    TextAttrs t = title_text;
    t.rotate_deg = -90.0;
    w.text(cx + 8 + kAxisTitleFont * 0.8, (plot.y0 + plot.y1) / 2, label, t);
  }
  if (!p.title.empty()) {
    TextAttrs t = title_text;
    t.size = kPanelTitleFont;
    t.bold = true;
    const double avail = cw - 16;
    while (t.size > 10.5 && text_width(p.title, t.size, true) > avail) t.size -= 0.5;
    const std::string title = fit_text(p.title, t.size, avail, true);
    const double half = text_width(title, t.size, true) / 2;
    // Centred over the plot area, but kept inside the cell.
    const double tx = std::clamp((plot.x0 + plot.x1) / 2, cx + 8 + half, std::max(cx + 8 + half, cx + cw - 8 - half));
    w.text(tx, cy + 19, title, t);
  }

  if (p.legend) draw_legend(w, p, L);
  w.end_group();  // panel
}

bool parse_number(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return false;
  const auto e = s.find_last_not_of(" \t");
  const char* first = s.data() + b;
  const char* last = s.data() + e + 1;
  if (*first == '+') ++first;
  if (first == last) return false;
  double v = 0.0;
  const auto r = std::from_chars(first, last, v);
  return r.ec == std::errc() && r.ptr == last;
}

}  // namespace

// ---- Public building blocks ---------------------------------------------------
std::pair<double, double> padded_range(double lo, double hi) {
  if (!finite(lo) || !finite(hi)) return {0.0, 1.0};
  if (lo > hi) std::swap(lo, hi);
  const double mag = std::max(std::fabs(lo), std::fabs(hi));
  const double span = hi - lo;
  if (span <= mag * 1e-9 || span == 0.0) {
    const double mid = 0.5 * (lo + hi);
    const double half = mid != 0.0 ? std::fabs(mid) * 0.05 : 1.0;
    return {mid - half, mid + half};
  }
  const double pad = 0.05 * span;
  return {lo - pad, hi + pad};
}

Ticks nice_ticks(double lo, double hi, int max_ticks) {
  Ticks t;
  if (!finite(lo) || !finite(hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (lo > hi) std::swap(lo, hi);
  const double mag = std::max(std::fabs(lo), std::fabs(hi));
  if (hi - lo <= mag * 1e-9 || hi == lo) std::tie(lo, hi) = padded_range(lo, hi);
  max_ticks = std::clamp(max_ticks, 2, 100);
  const double span = hi - lo;
  int k = static_cast<int>(std::floor(std::log10(span / max_ticks))) - 1;
  double step = 0.0;
  long long first = 0, last = -1;
  for (int guard = 0; guard < 40; ++guard, ++k) {
    bool found = false;
    for (double m : {1.0, 2.0, 5.0}) {
      const double s = m * std::pow(10.0, k);
      const auto f = static_cast<long long>(std::ceil(lo / s - 1e-9));
      const auto l = static_cast<long long>(std::floor(hi / s + 1e-9));
      if (l - f + 1 <= max_ticks) {
        step = s;
        first = f;
        last = l;
        found = true;
        break;
      }
    }
    if (found) break;
  }
  if (step == 0.0) return t;
  t.step = step;
  for (long long i = first; i <= last; ++i) {
    const double v = static_cast<double>(i) * step;
    t.values.push_back(i == 0 ? 0.0 : v);
  }
  for (double v : t.values) t.labels.push_back(format_tick(v, step, mag));
  return t;
}

std::vector<Point> decimate_minmax(const std::vector<Point>& pts) {
  const std::size_t n = pts.size();
  if (n <= 4) return pts;
  std::vector<Point> out;
  out.reserve(std::min<std::size_t>(n, 2048));
  std::size_t last_emitted = 0;
  out.push_back(pts[0]);
  auto emit = [&](std::size_t idx) {
    if (idx == last_emitted) return;
    out.push_back(pts[idx]);
    last_emitted = idx;
  };
  std::size_t i = 0;
  while (i < n) {
    const double col = std::floor(pts[i].x);
    std::size_t imin = i, imax = i, j = i;
    while (j < n && std::floor(pts[j].x) == col) {
      if (pts[j].y < pts[imin].y) imin = j;
      if (pts[j].y > pts[imax].y) imax = j;
      ++j;
    }
    emit(std::min(imin, imax));
    emit(std::max(imin, imax));
    i = j;
  }
  emit(n - 1);
  return out;
}

PanelLayout layout_panel(const Panel& p, double cx, double cy, double cw, double ch, double min_left,
                         double min_right) {
  PanelLayout L;
  Bounds bx, by;
  data_bounds(p, bx, by);
  const auto [x0, x1] = axis_range(p.x_range, bx);
  const auto [y0, y1] = axis_range(p.y_range, by);

  const double top = p.title.empty() ? 14.0 : 30.0;
  const double bottom = kTickLength + 3 + kTickFont + 8 + (p.x_label.empty() ? 0.0 : kAxisTitleFont + 8);
  const double title_w = p.y_label.empty() ? 0.0 : kAxisTitleFont + 8;
  double left = std::max(8 + title_w + 20 + kTickLength + 3, finite(min_left) ? min_left : 0.0);
  double right = std::max(16.0, finite(min_right) ? min_right : 0.0);

  for (int iter = 0; iter < 6; ++iter) {
    L.plot_x = cx + left;
    L.plot_y = cy + top;
    L.plot_width = std::max(20.0, cw - left - right);
    L.plot_height = std::max(20.0, ch - top - bottom);
    L.x_min = x0;
    L.x_max = x1;
    L.y_min = y0;
    L.y_max = y1;
    if (p.equal_aspect) {
      const double s = std::min(L.plot_width / (x1 - x0), L.plot_height / (y1 - y0));
      const double hx = 0.5 * L.plot_width / s, hy = 0.5 * L.plot_height / s;
      const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
      L.x_min = mx - hx;
      L.x_max = mx + hx;
      L.y_min = my - hy;
      L.y_max = my + hy;
    }
    L.y_ticks = nice_ticks(L.y_min, L.y_max, std::max(2, static_cast<int>(L.plot_height / 32)));
    int max_x = std::max(2, static_cast<int>(L.plot_width / 70));
    for (;;) {
      L.x_ticks = nice_ticks(L.x_min, L.x_max, max_x);
      const double spacing = L.x_ticks.step * L.x_scale();
      if (max_x <= 2 || spacing >= max_label_width(L.x_ticks, kTickFont) + 12) break;
      --max_x;
    }
    const double need_left = 8 + title_w + max_label_width(L.y_ticks, kTickFont) + kTickLength + 3 + 2;
    double need_right = 16.0;
    if (!L.x_ticks.values.empty()) {
      const double last_px = L.to_px_x(L.x_ticks.values.back());
      const double overhang = last_px + text_width(L.x_ticks.labels.back(), kTickFont) / 2 - (cx + cw - 4);
      need_right = std::max(need_right, right + overhang);
    }
    if ((need_left <= left && need_right <= right) || iter == 5) break;
    left = std::max(left, need_left);
    right = std::max(right, need_right);
  }
  return L;
}

std::string palette(std::size_t index) {
  static const std::array<const char*, 10> colors{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return colors[index % colors.size()];
}

// ---- Figure ---------------------------------------------------------------------
std::string render_svg(const Figure& figure) {
  const std::size_t n = figure.panels.size();
  const auto cols = static_cast<std::size_t>(std::clamp<long long>(figure.columns, 1, std::max<long long>(1, static_cast<long long>(n))));
  const std::size_t rows = n == 0 ? 0 : (n + cols - 1) / cols;
  const double pw = finite(figure.panel_width) ? std::clamp(figure.panel_width, 160.0, 10000.0) : 640.0;
  const double ph = finite(figure.panel_height) ? std::clamp(figure.panel_height, 100.0, 10000.0) : 300.0;
  const double title_h = figure.title.empty() ? 0.0 : kFigureTitleHeight;
  const double width = static_cast<double>(cols) * pw;
  const double height = std::max(title_h + static_cast<double>(rows) * ph, 40.0);

  SvgWriter w(width, height);
  if (!figure.title.empty()) {
    TextAttrs t;
    t.size = kFigureTitleFont;
    t.bold = true;
    t.anchor = TextAnchor::middle;
    t.color = kTextColor;
    while (t.size > 12.0 && text_width(figure.title, t.size, true) > width - 16) t.size -= 0.5;
    w.text(width / 2, 23, fit_text(figure.title, t.size, width - 16, true), t);
  }
  // Panels stacked in one grid column share their left and right margins so
  // that their plot areas line up.
  std::vector<double> col_left(cols, 0.0), col_right(cols, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = i % cols;
    const double cx = static_cast<double>(c) * pw;
    const double cy = title_h + static_cast<double>(i / cols) * ph;
    const PanelLayout L = layout_panel(figure.panels[i], cx, cy, pw, ph);
    col_left[c] = std::max(col_left[c], L.plot_x - cx);
    col_right[c] = std::max(col_right[c], cx + pw - (L.plot_x + L.plot_width));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = i % cols;
    const double cx = static_cast<double>(c) * pw;
    const double cy = title_h + static_cast<double>(i / cols) * ph;
    draw_panel(w, figure.panels[i], i, cx, cy, pw, ph, col_left[c], col_right[c]);
  }
  return w.str();
}

// ---- HTML ---------------------------------------------------------------------
std::string html_page(const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& sections) {
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>" + xml_escape(title) + "</title>\n";
  out +=
      "<style>\n"
      "body{font-family:'DejaVu Sans','Liberation Sans',Arial,Helvetica,sans-serif;color:#222;"
      "background:#fff;max-width:1320px;margin:24px auto;padding:0 16px;line-height:1.45}\n"
      "h1{font-size:22px;margin:0 0 18px}\n"
      "h2{font-size:17px;margin:30px 0 10px;padding-bottom:4px;border-bottom:1px solid #ddd}\n"
      "img{max-width:100%;height:auto;border:1px solid #eee}\n"
      "table{border-collapse:collapse;font-size:13px;margin:8px 0}\n"
      "th,td{border:1px solid #ccc;padding:4px 10px;text-align:left;vertical-align:top}\n"
      "th{background:#f2f2f2}\n"
      "td.num{text-align:right;font-variant-numeric:tabular-nums}\n"
      "tbody tr:nth-child(even){background:#fafafa}\n"
      "</style>\n</head>\n<body>\n";
  out += "<h1>" + xml_escape(title) + "</h1>\n";
  for (const auto& [heading, content] : sections) {
    out += "<section>\n<h2>" + xml_escape(heading) + "</h2>\n" + content + "\n</section>\n";
  }
  out += "</body>\n</html>\n";
  return out;
}

std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table>\n";
  if (!header.empty()) {
    out += "<thead><tr>";
    for (const auto& h : header) out += "<th>" + xml_escape(h) + "</th>";
    out += "</tr></thead>\n";
  }
  out += "<tbody>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    const std::size_t cells = std::max(row.size(), header.size());
    for (std::size_t i = 0; i < cells; ++i) {
      const std::string cell = i < row.size() ? row[i] : std::string{};
      out += parse_number(cell) ? "<td class=\"num\">" : "<td>";
      out += xml_escape(cell) + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n";
  return out;
}

}  // namespace boomgov::report
