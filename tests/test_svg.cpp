// Tests of boomgov::report: the SVG writer and the charts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "boomgov/report/plot.hpp"
#include "boomgov/report/svg.hpp"
#include "boomgov/runtime/files.hpp"

namespace rep = boomgov::report;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- A tiny XML well-formedness checker ------------------------------------
// Balanced tags, one root element, quoted attributes without duplicates, no raw
// '<' in attribute values, only known entities. Returns "" when fine.
bool valid_entity(const std::string& s, std::size_t amp) {
  const auto semi = s.find(';', amp);
  if (semi == std::string::npos || semi - amp > 10) return false;
  const std::string name = s.substr(amp + 1, semi - amp - 1);
  if (name == "amp" || name == "lt" || name == "gt" || name == "quot" || name == "apos") return true;
  if (name.size() >= 2 && name[0] == '#') {
    const bool hex = name[1] == 'x';
    const std::string digits = name.substr(hex ? 2 : 1);
    if (digits.empty()) return false;
    return std::all_of(digits.begin(), digits.end(),
                       [&](char c) { return hex ? std::isxdigit(static_cast<unsigned char>(c)) != 0
                                                : std::isdigit(static_cast<unsigned char>(c)) != 0; });
  }
  return false;
}

bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_' || c == ':' || c == '.';
}

std::string check_xml(const std::string& s, std::string* root_name = nullptr) {
  std::vector<std::string> stack;
  int roots = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '<') {
      if (s.compare(i, 2, "<?") == 0) {
        const auto e = s.find("?>", i);
        if (e == std::string::npos) return "unterminated <?";
        i = e + 2;
        continue;
      }
      if (s.compare(i, 4, "<!--") == 0) {
        const auto e = s.find("-->", i + 4);
        if (e == std::string::npos) return "unterminated comment";
        i = e + 3;
        continue;
      }
      if (s.compare(i, 2, "<!") == 0) {
        const auto e = s.find('>', i);
        if (e == std::string::npos) return "unterminated <!";
        i = e + 1;
        continue;
      }
      if (s.compare(i, 2, "</") == 0) {
        const auto e = s.find('>', i);
        if (e == std::string::npos) return "unterminated end tag";
        std::string name = s.substr(i + 2, e - i - 2);
        while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
        if (stack.empty()) return "end tag </" + name + "> without start tag";
        if (stack.back() != name) return "</" + name + "> closes <" + stack.back() + ">";
        stack.pop_back();
        i = e + 1;
        continue;
      }
      // Start tag.
      std::size_t j = i + 1;
      while (j < s.size() && is_name_char(s[j])) ++j;
      const std::string name = s.substr(i + 1, j - i - 1);
      if (name.empty()) return "empty tag name at " + std::to_string(i);
      std::set<std::string> attrs;
      bool self_closing = false;
      for (;;) {
        while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j >= s.size()) return "unterminated start tag <" + name;
        if (s[j] == '>') {
          ++j;
          break;
        }
        if (s.compare(j, 2, "/>") == 0) {
          self_closing = true;
          j += 2;
          break;
        }
        const std::size_t a = j;
        while (j < s.size() && is_name_char(s[j])) ++j;
        const std::string attr = s.substr(a, j - a);
        if (attr.empty()) return "bad attribute in <" + name + "> at " + std::to_string(j);
        if (!attrs.insert(attr).second) return "duplicate attribute " + attr + " in <" + name + ">";
        if (j >= s.size() || s[j] != '=') return "attribute " + attr + " without value";
        ++j;
        if (j >= s.size() || (s[j] != '"' && s[j] != '\'')) return "unquoted attribute " + attr;
        const char q = s[j];
        const auto e = s.find(q, j + 1);
        if (e == std::string::npos) return "unterminated attribute " + attr;
        for (std::size_t k = j + 1; k < e; ++k) {
          if (s[k] == '<') return "'<' in attribute " + attr;
          if (s[k] == '&' && !valid_entity(s, k)) return "bad entity in attribute " + attr;
        }
        j = e + 1;
      }
      if (stack.empty()) {
        if (++roots > 1) return "more than one root element";
        if (root_name) *root_name = name;
      }
      if (!self_closing) stack.push_back(name);
      i = j;
      continue;
    }
    if (c == '&' && !valid_entity(s, i)) return "bad entity in text at " + std::to_string(i);
    if (stack.empty() && !std::isspace(static_cast<unsigned char>(c))) {
      return "text outside the root element at " + std::to_string(i);
    }
    ++i;
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (roots != 1) return "no root element";
  return "";
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + needle.size())) ++n;
  return n;
}

// All points of all <polyline> elements.
std::vector<std::vector<rep::Point>> polylines(const std::string& svg) {
  std::vector<std::vector<rep::Point>> out;
  const std::string tag = "<polyline points=\"";
  for (auto p = svg.find(tag); p != std::string::npos; p = svg.find(tag, p + 1)) {
    const auto b = p + tag.size();
    const auto e = svg.find('"', b);
    std::string pts = svg.substr(b, e - b);
    std::replace(pts.begin(), pts.end(), ',', ' ');
    std::istringstream in(pts);
    std::vector<rep::Point> line;
    double x = 0, y = 0;
    while (in >> x >> y) line.push_back({x, y});
    out.push_back(std::move(line));
  }
  return out;
}

rep::Series make_series(std::string label, std::vector<double> x, std::vector<double> y, std::string color,
                        std::string dash = "") {
  rep::Series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style.color = std::move(color);
  s.style.dash = std::move(dash);
  return s;
}

}  // namespace

// ---- The checker itself ------------------------------------------------------
TEST(SvgChecker, DetectsMalformedDocuments) {
  EXPECT_EQ(check_xml("<a><b/></a>"), "");
  EXPECT_NE(check_xml("<a><b></a>"), "");
  EXPECT_NE(check_xml("<a x=\"1\" x=\"2\"/>"), "");
  EXPECT_NE(check_xml("<a>&</a>"), "");
  EXPECT_NE(check_xml("<a/><b/>"), "");
  EXPECT_NE(check_xml("<a x=1/>"), "");
}

// ---- Low-level writer ----------------------------------------------------------
TEST(SvgWriter, EscapesText) {
  EXPECT_EQ(rep::xml_escape("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&apos;d&apos;");
  EXPECT_EQ(rep::xml_escape(std::string("x\x01y\tz", 5)), "xy\tz");
  EXPECT_EQ(rep::xml_escape("\xC2\xB0 deg"), "\xC2\xB0 deg");  // UTF-8 passes through
}

TEST(SvgWriter, FormatsNumbers) {
  EXPECT_EQ(rep::format_number(-0.0), "0");
  EXPECT_EQ(rep::format_number(-1e-20, 3), "-1e-20");
  EXPECT_EQ(rep::format_number(1234.5678, 4), "1235");
  EXPECT_EQ(rep::format_number(0.000123456, 3), "0.000123");
  EXPECT_EQ(rep::format_number(1.5e6, 3), "1.5e6");
  EXPECT_EQ(rep::format_number(kNaN), "0");
  EXPECT_EQ(rep::format_number(kInf), "0");
  EXPECT_EQ(rep::format_coord(-0.001), "0");
  EXPECT_EQ(rep::format_coord(12.3456), "12.35");
  EXPECT_EQ(rep::format_coord(12.5), "12.5");
  EXPECT_EQ(rep::format_coord(-3.0), "-3");
}

TEST(SvgWriter, ProducesAWellFormedStandaloneDocument) {
  rep::SvgWriter w(200, 100);
  w.add_clip_rect("c1", 10, 10, 180, 80);
  w.begin_group("c1", "data");
  w.line(0, 0, 10, 10, {"#000", 1.0, "4 3", 0.5});
  w.polyline({{0, 0}, {5, 5}, {10, 0}}, {"red", 2.0, "", 1.0});
  w.polygon({{0, 0}, {5, 5}, {10, 0}}, {"#00f", 0.3}, rep::StrokeAttrs{"#00f", 1.0, "", 1.0});
  w.rect(1, 1, 3, 3, {"", 1.0}, rep::StrokeAttrs{});
  w.circle(5, 5, 2, {"green", 1.0});
  rep::TextAttrs t;
  t.rotate_deg = -90;
  t.anchor = rep::TextAnchor::middle;
  w.text(20, 50, "rope <length> & \"sway\"", t);
  // The group is left open on purpose: str() closes it.
  const std::string svg = w.str();
  std::string root;
  EXPECT_EQ(check_xml(svg, &root), "");
  EXPECT_EQ(root, "svg");
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 200 100\""), std::string::npos);
  EXPECT_NE(svg.find("clip-path=\"url(#c1)\""), std::string::npos);
  EXPECT_NE(svg.find("rotate(-90 20 50)"), std::string::npos);
  EXPECT_NE(svg.find("rope &lt;length&gt; &amp; &quot;sway&quot;"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray=\"4 3\""), std::string::npos);
  EXPECT_NE(svg.find("fill=\"#ffffff\""), std::string::npos);  // white background
}

TEST(SvgWriter, RejectsInjectedAttributes) {
  rep::SvgWriter w(10, 10);
  w.line(0, 0, 1, 1, {"red\" onload=\"x", 1.0, "4\" onclick=\"y", 1.0});
  const std::string svg = w.str();
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_EQ(svg.find("onload=\""), std::string::npos);
  EXPECT_EQ(svg.find("stroke-dasharray"), std::string::npos);
}

// ---- Ticks -----------------------------------------------------------------------
TEST(NiceTicks, ZeroTo120) {
  const rep::Ticks t = rep::nice_ticks(0, 120, 8);
  ASSERT_FALSE(t.values.empty());
  EXPECT_TRUE(t.step == 20 || t.step == 10) << t.step;
  EXPECT_DOUBLE_EQ(t.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.values.back(), 120.0);
  for (double v : t.values) EXPECT_NEAR(std::remainder(v, t.step), 0.0, 1e-9);
  EXPECT_EQ(t.labels.front(), "0");
  EXPECT_EQ(t.labels.back(), "120");
  EXPECT_LE(t.values.size(), 8u);
}

TEST(NiceTicks, SmallSymmetricRange) {
  const rep::Ticks t = rep::nice_ticks(-0.087, 0.087, 8);
  ASSERT_GE(t.values.size(), 3u);
  EXPECT_LE(t.values.size(), 8u);
  EXPECT_TRUE(std::abs(t.step - 0.02) < 1e-12 || std::abs(t.step - 0.05) < 1e-12) << t.step;
  for (double v : t.values) {
    EXPECT_GE(v, -0.087);
    EXPECT_LE(v, 0.087);
  }
  EXPECT_NE(std::find(t.labels.begin(), t.labels.end(), "0.00"), t.labels.end());
  for (const auto& l : t.labels) EXPECT_NE(l.rfind("-0.00", 0) == 0 && l == "-0.00", true) << l;
  const std::set<std::string> unique(t.labels.begin(), t.labels.end());
  EXPECT_EQ(unique.size(), t.labels.size());
  // Symmetric range, symmetric ticks.
  EXPECT_NEAR(t.values.front(), -t.values.back(), 1e-12);
}

TEST(NiceTicks, LabelsNeverNegativeZeroAndAreDistinct) {
  for (auto [lo, hi] : std::vector<std::pair<double, double>>{
           {-1, 1}, {-0.3, 0.3}, {-1e-7, 1e-7}, {0.999, 1.001}, {-5e7, 3e7}, {1000, 1000.5}, {-2.5, 7.3}}) {
    const rep::Ticks t = rep::nice_ticks(lo, hi, 7);
    ASSERT_GE(t.values.size(), 2u) << lo << " " << hi;
    EXPECT_LE(t.values.size(), 7u);
    const std::set<std::string> unique(t.labels.begin(), t.labels.end());
    EXPECT_EQ(unique.size(), t.labels.size()) << lo << " " << hi;
    for (const auto& l : t.labels) {
      EXPECT_NE(l.rfind("-0", 0) == 0 && l.find_first_not_of("-0.") == std::string::npos, true) << l;
      EXPECT_EQ(lower(l).find("nan"), std::string::npos);
      EXPECT_LE(l.size(), 9u) << l;
    }
    // 1-2-5 steps.
    const double m = t.step / std::pow(10.0, std::floor(std::log10(t.step) + 1e-9));
    EXPECT_TRUE(std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9) << t.step;
  }
}

TEST(NiceTicks, ScientificLabels) {
  const rep::Ticks t = rep::nice_ticks(0, 1e-4, 6);
  ASSERT_EQ(t.labels.size(), 6u);
  EXPECT_EQ(t.labels[0], "0");
  EXPECT_EQ(t.labels[1], "2e-5");
  EXPECT_EQ(t.labels[5], "1e-4");
  const rep::Ticks big = rep::nice_ticks(2e6, 3.5e6, 4);
  EXPECT_EQ(big.labels.front(), "2e6");
  EXPECT_EQ(big.labels[1], "2.5e6");
}

TEST(NiceTicks, DegenerateRange) {
  const auto [lo, hi] = rep::padded_range(3.0, 3.0);
  EXPECT_LT(lo, 3.0);
  EXPECT_GT(hi, 3.0);
  const auto [zlo, zhi] = rep::padded_range(0.0, 0.0);
  EXPECT_GT(zhi - zlo, 0.0);
  const auto [nlo, nhi] = rep::padded_range(kNaN, kNaN);
  EXPECT_GT(nhi - nlo, 0.0);
  const rep::Ticks t = rep::nice_ticks(3.0, 3.0, 6);
  EXPECT_GE(t.values.size(), 2u);
  EXPECT_GT(t.step, 0.0);
  const auto [plo, phi] = rep::padded_range(0.0, 10.0);
  EXPECT_DOUBLE_EQ(plo, -0.5);
  EXPECT_DOUBLE_EQ(phi, 10.5);

  rep::Figure f;
  rep::Panel p;
  p.series.push_back(make_series("flat", {1, 1, 1}, {2, 2, 2}, ""));
  f.panels.push_back(p);
  const std::string svg = rep::render_svg(f);
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_EQ(lower(svg).find("nan"), std::string::npos);
  const rep::PanelLayout L = rep::layout_panel(p, 0, 0, 640, 300);
  EXPECT_GT(L.x_max - L.x_min, 0.0);
  EXPECT_GT(L.y_max - L.y_min, 0.0);
}

// ---- Figures ------------------------------------------------------------------------
TEST(RenderSvg, WellFormedEvenWithNonFiniteData) {
  rep::Figure f;
  f.title = "Sway & slew";
  f.columns = 2;
  rep::Panel p;
  p.title = "slew";
  p.x_label = "time [s]";
  p.y_label = "angle [rad]";
  p.series.push_back(make_series("a", {0, 1, 2, 3, 4, 5}, {0, 1, kNaN, 3, kInf, 5}, ""));
  p.series.push_back(make_series("b", {0, kNaN, 2, 3}, {1, 1, -kInf, 2}, "#ff7f0e", "4 3"));
  p.series.push_back(make_series("", {}, {}, ""));                    // empty series
  p.series.push_back(make_series("mismatch", {0, 1, 2}, {0, 1}, ""));  // sizes differ
  p.polygons.push_back({"poly", {0, 1, kNaN, 1}, {0, 0, 1, 1}, {}});
  p.markers.push_back({"m", kNaN, 1, "", "square", 4});
  p.markers.push_back({"ok", 2, 2, "", "triangle", 4});
  p.hlines.push_back({kInf, {}, "bad limit"});
  p.vlines.push_back({2.5, {"#d62728", 1, "2 2", 1}, "v"});
  f.panels.push_back(p);
  rep::Panel empty;  // no data at all
  empty.title = "empty";
  f.panels.push_back(empty);
  const std::string svg = rep::render_svg(f);
  std::string root;
  EXPECT_EQ(check_xml(svg, &root), "");
  EXPECT_EQ(root, "svg");
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_NE(svg.find("viewBox="), std::string::npos);
  const std::string low = lower(svg);
  EXPECT_EQ(low.find("nan"), std::string::npos);
  EXPECT_EQ(low.find("inf"), std::string::npos);
  EXPECT_NE(svg.find("Sway &amp; slew"), std::string::npos);
  // Non-finite values break the lines: "a" keeps one two-point piece (the other
  // pieces are single points, drawn as dots), "mismatch" is drawn over its 2 points.
  EXPECT_EQ(polylines(svg).size(), 2u);
}

TEST(RenderSvg, EscapesAllText) {
  rep::Figure f;
  f.title = "<script>alert(\"x\")</script> & more";
  rep::Panel p;
  p.title = "A<B";
  p.x_label = "x > 0 & \"quoted\"";
  p.y_label = "it's";
  p.series.push_back(make_series("<legend & \"label\">", {0, 1}, {0, 1}, ""));
  f.panels.push_back(p);
  const std::string svg = rep::render_svg(f);
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("A&lt;B"), std::string::npos);
  EXPECT_NE(svg.find("x &gt; 0 &amp; &quot;quoted&quot;"), std::string::npos);
  EXPECT_NE(svg.find("it&apos;s"), std::string::npos);
  EXPECT_NE(svg.find("&lt;legend &amp; &quot;label&quot;&gt;"), std::string::npos);
}

TEST(RenderSvg, DecimationKeepsExtremesAndBoundsSize) {
  constexpr std::size_t n = 120000;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.05);
  rep::Series s;
  s.label = "noisy";
  s.x.resize(n);
  s.y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = 0.001 * static_cast<double>(i);
    s.y[i] = std::sin(s.x[i]) + noise(rng);
  }
  s.y[33333] = -3.0;  // a single-sample dip ...
  s.y[77777] = 4.0;   // ... and a single-sample peak
  rep::Panel p;
  p.x_label = "t [s]";
  p.y_label = "y";
  p.series.push_back(s);
  rep::Figure f;
  f.panels.push_back(p);
  const std::string svg = rep::render_svg(f);
  EXPECT_EQ(check_xml(svg), "");

  const rep::PanelLayout L = rep::layout_panel(p, 0, 0, f.panel_width, f.panel_height);
  std::size_t points = 0;
  double min_py = 1e300, max_py = -1e300;
  for (const auto& line : polylines(svg)) {
    points += line.size();
    for (const auto& q : line) {
      min_py = std::min(min_py, q.y);
      max_py = std::max(max_py, q.y);
    }
  }
  EXPECT_GT(points, 100u);
  EXPECT_LE(points, static_cast<std::size_t>(2 * L.plot_width + 8)) << "plot width " << L.plot_width;
  EXPECT_NEAR(min_py, L.to_px_y(4.0), 0.01);   // the peak is still drawn (top)
  EXPECT_NEAR(max_py, L.to_px_y(-3.0), 0.01);  // the dip is still drawn (bottom)
  EXPECT_LT(svg.size(), 60000u);
}

TEST(Decimate, MinMaxPerColumn) {
  std::vector<rep::Point> pts;
  for (int i = 0; i < 1000; ++i) pts.push_back({i * 0.01, std::sin(i * 0.37) * 10});  // 10 columns
  pts[555].y = 100;
  pts[444].y = -100;
  const auto d = rep::decimate_minmax(pts);
  EXPECT_LE(d.size(), 2u * 10u + 2u);
  EXPECT_DOUBLE_EQ(d.front().x, pts.front().x);
  EXPECT_DOUBLE_EQ(d.back().x, pts.back().x);
  double lo = 1e300, hi = -1e300;
  for (const auto& q : d) {
    lo = std::min(lo, q.y);
    hi = std::max(hi, q.y);
  }
  EXPECT_EQ(lo, -100);
  EXPECT_EQ(hi, 100);
  // Points stay in order of x (the input is monotonic).
  EXPECT_TRUE(std::is_sorted(d.begin(), d.end(), [](auto& a, auto& b) { return a.x < b.x; }));
  const std::vector<rep::Point> small{{0, 0}, {0.1, 1}, {0.2, 2}};
  EXPECT_EQ(rep::decimate_minmax(small).size(), 3u);
}

TEST(RenderSvg, PolygonsAreNotDecimated) {
  rep::Panel p;
  rep::Polygon g;
  g.label = "obstacle";
  for (int i = 0; i < 200; ++i) {  // a fine circle, radius 1
    const double a = 2 * std::numbers::pi * i / 200;
    g.x.push_back(std::cos(a));
    g.y.push_back(std::sin(a));
  }
  p.polygons.push_back(g);
  p.equal_aspect = true;
  rep::Figure f;
  f.panels.push_back(p);
  const std::string svg = rep::render_svg(f);
  const auto b = svg.find("<polygon points=\"");
  ASSERT_NE(b, std::string::npos);
  const auto e = svg.find('"', b + 17);
  EXPECT_EQ(count(svg.substr(b, e - b), ","), 200u);
}

TEST(RenderSvg, ClipsToThePanel) {
  rep::Panel p;
  p.x_range = std::pair{0.0, 10.0};
  p.y_range = std::pair{-1.0, 1.0};
  p.series.push_back(make_series("big", {-100, 0, 5, 10, 200}, {1e12, 0, 50, 0, -1e300}, ""));
  rep::Figure f;
  f.panels.push_back(p);
  const std::string svg = rep::render_svg(f);
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_NE(svg.find("<clipPath id="), std::string::npos);
  const rep::PanelLayout L = rep::layout_panel(p, 0, 0, 640, 300);
  EXPECT_DOUBLE_EQ(L.x_min, 0.0);
  EXPECT_DOUBLE_EQ(L.x_max, 10.0);
  const double m = 10;  // clip margin allowed beyond the plot area
  for (const auto& line : polylines(svg)) {
    for (const auto& q : line) {
      EXPECT_GE(q.x, L.plot_x - m);
      EXPECT_LE(q.x, L.plot_x + L.plot_width + m);
      EXPECT_GE(q.y, L.plot_y - m);
      EXPECT_LE(q.y, L.plot_y + L.plot_height + m);
    }
  }
}

TEST(RenderSvg, EqualAspectGivesEqualScales) {
  rep::Panel p;
  p.equal_aspect = true;
  p.series.push_back(make_series("path", {0, 10, 10, 0}, {0, 0, 1, 1}, ""));
  const rep::PanelLayout L = rep::layout_panel(p, 0, 0, 640, 300);
  EXPECT_NEAR(L.x_scale(), L.y_scale(), 1e-9 * L.x_scale());
  EXPECT_LE(L.x_min, 0.0);
  EXPECT_GE(L.x_max, 10.0);
  EXPECT_LE(L.y_min, 0.0);
  EXPECT_GE(L.y_max, 1.0);

  rep::Panel tall = p;  // explicit ranges much taller than wide
  tall.x_range = std::pair{-1.0, 1.0};
  tall.y_range = std::pair{-20.0, 20.0};
  const rep::PanelLayout T = rep::layout_panel(tall, 0, 0, 640, 300);
  EXPECT_NEAR(T.x_scale(), T.y_scale(), 1e-9 * T.x_scale());
  EXPECT_LE(T.y_min, -20.0);
  EXPECT_GE(T.y_max, 20.0);

  rep::Panel free = p;
  free.equal_aspect = false;
  const rep::PanelLayout F = rep::layout_panel(free, 0, 0, 640, 300);
  EXPECT_GT(F.y_scale() / F.x_scale(), 2.0);  // fills the panel instead
}

TEST(RenderSvg, LegendOnlyForLabelledItemsOncePerLabel) {
  rep::Panel p;
  p.series.push_back(make_series("governed", {0, 1}, {0, 1}, "#1f77b4"));
  p.series.push_back(make_series("", {0, 1}, {1, 0}, "#ff7f0e"));
  p.polygons.push_back({"obstacle", {0, 1, 1}, {0, 0, 1}, {"#d62728", 0.3, "", 1}});
  p.polygons.push_back({"obstacle", {0, 0.5, 0.5}, {0, 0, 0.5}, {"#d62728", 0.3, "", 1}});
  p.markers.push_back({"start", 0, 0, "#2ca02c", "circle", 5});
  p.hlines.push_back({0.8, {"#d62728", 1, "4 3", 1}, "limit"});
  rep::Figure f;
  f.panels.push_back(p);
  const std::string svg = rep::render_svg(f);
  const auto lg = svg.find("<g class=\"legend\">");
  ASSERT_NE(lg, std::string::npos);
  const std::string legend = svg.substr(lg, svg.find("</g>", lg) - lg);
  EXPECT_EQ(count(legend, "<text"), 4u);  // governed, limit, obstacle, start
  EXPECT_EQ(count(legend, ">obstacle<"), 1u);
  EXPECT_NE(legend.find("fill-opacity=\"0.85\""), std::string::npos);  // semi-transparent box

  p.legend = false;
  f.panels[0] = p;
  EXPECT_EQ(rep::render_svg(f).find("class=\"legend\""), std::string::npos);
}

TEST(RenderSvg, GridLayout) {
  rep::Figure f;
  f.title = "grid";
  f.columns = 2;
  f.panel_width = 500;
  f.panel_height = 250;
  for (int i = 0; i < 3; ++i) {
    rep::Panel p;
    p.title = "panel " + std::to_string(i);
    p.series.push_back(make_series("s", {0, 1}, {0, static_cast<double>(i)}, ""));
    f.panels.push_back(p);
  }
  const std::string svg = rep::render_svg(f);
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_NE(svg.find("viewBox=\"0 0 1000 534\""), std::string::npos) << svg.substr(0, 300);
  EXPECT_EQ(count(svg, "<g class=\"panel\">"), 3u);
  EXPECT_EQ(count(svg, "<clipPath"), 3u);
}

TEST(RenderSvg, StackedPanelsShareTheirPlotAreaColumns) {
  rep::Figure f;  // one column; very different y tick label widths
  rep::Panel a;
  a.series.push_back(make_series("a", {0, 10}, {0, 1}, ""));
  rep::Panel b;
  b.series.push_back(make_series("b", {0, 10}, {-123456.5, 234567.25}, ""));
  f.panels = {a, b};
  const std::string svg = rep::render_svg(f);
  std::vector<std::string> clip_rects;
  const std::string tag = "<clipPath id=";
  for (auto pos = svg.find(tag); pos != std::string::npos; pos = svg.find(tag, pos + 1)) {
    const auto x = svg.find(" x=\"", pos);
    const auto w = svg.find("\" y=", x);
    const auto h = svg.find(" width=", w);
    const auto e = svg.find(" height=", h);
    clip_rects.push_back(svg.substr(x, w - x) + svg.substr(h, e - h));  // x and width
  }
  ASSERT_EQ(clip_rects.size(), 2u);
  EXPECT_EQ(clip_rects[0], clip_rects[1]);
  EXPECT_GT(rep::layout_panel(b, 0, 0, 640, 300).plot_x, rep::layout_panel(a, 0, 0, 640, 300).plot_x);
}

TEST(Palette, TenColoursCycling) {
  std::set<std::string> colours;
  for (std::size_t i = 0; i < 10; ++i) colours.insert(rep::palette(i));
  EXPECT_EQ(colours.size(), 10u);
  EXPECT_EQ(rep::palette(0), rep::palette(10));
  EXPECT_EQ(rep::palette(0), "#1f77b4");
}

// ---- HTML ---------------------------------------------------------------------------
TEST(Html, PageAndTable) {
  const std::string table = rep::html_table({"quantity", "value <unit>"},
                                            {{"max sway", "0.087"}, {"a & b", "\"q\""}, {"short"}});
  EXPECT_EQ(check_xml(table), "");
  EXPECT_NE(table.find("<th>value &lt;unit&gt;</th>"), std::string::npos);
  EXPECT_NE(table.find("<td class=\"num\">0.087</td>"), std::string::npos);
  EXPECT_NE(table.find("<td>a &amp; b</td>"), std::string::npos);
  EXPECT_NE(table.find("<td>&quot;q&quot;</td>"), std::string::npos);
  EXPECT_EQ(count(table, "<td"), 6u);  // the short row is padded

  const std::string page = rep::html_page("Report <1>", {{"Plots & tables", "<img src=\"x.svg\">"},
                                                        {"Summary", table}});
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(page.find("<title>Report &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(page.find("<h2>Plots &amp; tables</h2>"), std::string::npos);
  EXPECT_NE(page.find("<img src=\"x.svg\">"), std::string::npos);
  EXPECT_NE(page.find(table), std::string::npos);
  EXPECT_EQ(count(page, "<section>"), 2u);
  EXPECT_EQ(count(page, "</section>"), 2u);
}

// ---- An example figure for a human to look at ------------------------------------------
TEST(Example, CraneFigure) {
  // Slew and luff reference vs governed reference vs response, payload sway
  // with its limit, and the joint-space picture with the forbidden regions.
  const double T = 40.0;
  const std::size_t n = 4001;
  std::vector<double> t(n), slew_ref(n), slew_gov(n), slew(n), luff_ref(n), luff_gov(n), luff(n), sway(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = T * static_cast<double>(i) / static_cast<double>(n - 1);
    slew_ref[i] = t[i] < 2 ? 0.0 : 1.6;
    luff_ref[i] = t[i] < 5 ? 0.9 : 0.45;
    slew_gov[i] = 1.6 * (1 - std::exp(-std::max(0.0, t[i] - 2) / 4.0));
    luff_gov[i] = 0.9 - 0.45 * (1 - std::exp(-std::max(0.0, t[i] - 5) / 6.0));
    slew[i] = slew_gov[i] - 0.05 * std::exp(-std::max(0.0, t[i] - 2) / 5) * std::sin(1.3 * std::max(0.0, t[i] - 2));
    luff[i] = luff_gov[i] + 0.02 * std::exp(-std::max(0.0, t[i] - 5) / 5) * std::sin(1.1 * std::max(0.0, t[i] - 5));
    sway[i] = 0.08 * std::exp(-std::max(0.0, t[i] - 2) / 9) * std::sin(1.25 * std::max(0.0, t[i] - 2));
  }
  sway[1234] = kNaN;  // a dropped sample

  const std::string c_ref = "#7f7f7f", c_gov = "#1f77b4", c_act = "#ff7f0e", c_lim = "#d62728";
  auto ts_panel = [&](std::string title, std::string ylabel) {
    rep::Panel p;
    p.title = std::move(title);
    p.x_label = "time [s]";
    p.y_label = std::move(ylabel);
    p.x_range = std::pair{0.0, T};
    return p;
  };
  rep::Panel slew_p = ts_panel("Slew angle", "slew [rad]");
  slew_p.series.push_back(make_series("reference", t, slew_ref, c_ref, "5 3"));
  slew_p.series.push_back(make_series("governed reference", t, slew_gov, c_gov));
  slew_p.series.push_back(make_series("response", t, slew, c_act));

  rep::Panel luff_p = ts_panel("Luff angle", "luff [rad]");
  luff_p.series.push_back(make_series("reference", t, luff_ref, c_ref, "5 3"));
  luff_p.series.push_back(make_series("governed reference", t, luff_gov, c_gov));
  luff_p.series.push_back(make_series("response", t, luff, c_act));
  luff_p.hlines.push_back({0.35, {c_lim, 1.2, "4 3", 1.0}, "luff lower limit"});

  rep::Panel sway_p = ts_panel("Payload sway", "sway [rad]");
  sway_p.series.push_back(make_series("sway", t, sway, c_act));
  sway_p.hlines.push_back({0.087, {c_lim, 1.2, "4 3", 1.0}, "sway limit \xC2\xB1" "0.087 rad"});
  sway_p.hlines.push_back({-0.087, {c_lim, 1.2, "4 3", 1.0}, "sway limit \xC2\xB1" "0.087 rad"});

  rep::Panel js = {};
  js.title = "Joint space: slew \xC3\x97 luff";
  js.x_label = "slew [rad]";
  js.y_label = "luff [rad]";
  js.equal_aspect = true;
  js.polygons.push_back({"obstacle (tower)", {0.6, 1.0, 1.0, 0.6}, {0.15, 0.15, 0.55, 0.55},
                         {"#d62728", 0.25, "#d62728", 1.0}});
  js.polygons.push_back({"obstacle (tower)", {1.9, 2.3, 2.2, 1.8}, {0.7, 0.8, 1.1, 1.0},
                         {"#d62728", 0.25, "#d62728", 1.0}});
  rep::Polygon safe;
  safe.label = "certified safe set";
  for (int i = 0; i < 64; ++i) {
    const double a = 2 * std::numbers::pi * i / 64;
    safe.x.push_back(1.3 + 1.2 * std::cos(a));
    safe.y.push_back(0.7 + 0.35 * std::sin(a));
  }
  safe.style = {"#2ca02c", 0.12, "#2ca02c", 1.0};
  js.polygons.push_back(safe);
  js.series.push_back(make_series("governed path", slew_gov, luff_gov, c_gov));
  js.series.push_back(make_series("response", slew, luff, c_act));
  js.markers.push_back({"start", slew_gov.front(), luff_gov.front(), "#2ca02c", "circle", 5});
  js.markers.push_back({"goal", 1.6, 0.45, "#000000", "cross", 5});
  js.markers.push_back({"closest approach", 1.0, 0.55, "#9467bd", "triangle", 5});

  rep::Figure f;
  f.title = "boomgov: governed point-to-point move (example)";
  f.columns = 2;
  f.panels = {slew_p, luff_p, sway_p, js};
  const std::string svg = rep::render_svg(f);
  EXPECT_EQ(check_xml(svg), "");
  EXPECT_EQ(lower(svg).find("nan"), std::string::npos);
  std::string error;
  ASSERT_TRUE(boomgov::write_file_atomically("/tmp/svg_example.svg", svg, error)) << error;
  const rep::PanelLayout L = rep::layout_panel(js, 640, 334, 640, 300);
  EXPECT_NEAR(L.x_scale(), L.y_scale(), 1e-9 * L.x_scale());
}
