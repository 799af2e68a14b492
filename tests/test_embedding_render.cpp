// The mason site's embedding SVG, rendered by headless Chromium: the screenshot exists and shows
// the picture (ink, the wall's red, the brick's blue, the mason's black), not a blank page.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "boomgov/compiler/tangent_embedding.hpp"
#include "boomgov/report/embedding_figure.hpp"
#include "embedding_test_sites.hpp"

namespace boomgov {
namespace {

namespace fs = std::filesystem;
using test::deg;

report::EmbeddingFigureData figure_data(const test::EmbeddingSite& site, const TangentEmbedding& e) {
  report::EmbeddingFigureData data;
  data.title = "mason_wall: tangent embedding (tolerance 0.5 deg)";
  data.boom_length = site.settings.boom_length;
  data.rope_length = site.settings.rope_length;
  data.pitch_min = site.settings.pitch_min;
  data.pitch_max = site.settings.pitch_max;
  data.ground_z = -2.2;
  for (std::size_t i = 0; i < e.images.size(); ++i) {
    report::EmbeddingFigureObstacle o;
    o.name = e.images[i].name;
    o.original = site.original[i];
    o.inflated = e.images[i].inflated;
    o.dropped = e.images[i].dropped;
    for (const ImageOutline& part : e.images[i].outline) {
      o.boundary.push_back(part.outer);
      for (const auto& hole : part.holes) o.boundary.push_back(hole);
    }
    data.obstacles.push_back(std::move(o));
  }
  for (const ConvexPiece& p : e.pieces) data.pieces.push_back({p.obstacles, "load", p.vertices});
  data.points = {{"start", {deg(105), deg(90)}}, {"reference 1", {deg(59), deg(-48)}}, {"reference 2", {deg(88), deg(-58)}}};
  return data;
}

std::string find_program(const std::string& names) {
  const std::string command = "command -v " + names + " 2>/dev/null | head -n 1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {};
  char buffer[512] = {};
  std::string out;
  if (fgets(buffer, sizeof buffer, pipe)) out = buffer;
  pclose(pipe);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string run(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {};
  std::string out;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  return out;
}

TEST(EmbeddingRender, MasonSiteRendersInChromium) {
  const test::EmbeddingSite site = test::mason_site();
  const TangentEmbedding e = embed_obstacles(site.settings, site.inflated);
  const std::string svg = report::render_embedding_svg(figure_data(site, e));
  ASSERT_NE(svg.find("<svg"), std::string::npos);
  std::smatch size;
  ASSERT_TRUE(std::regex_search(svg, size, std::regex("width=\"([0-9.]+)\" height=\"([0-9.]+)\"")));
  const int width = static_cast<int>(std::stod(size[1])), height = static_cast<int>(std::stod(size[2]));

  const fs::path dir = fs::absolute("embedding_render");
  fs::create_directories(dir);
  const fs::path svg_path = dir / "mason_wall_embedding.svg", png_path = dir / "mason_wall_embedding.png";
  std::ofstream(svg_path) << svg;
  fs::remove(png_path);

  const std::string chromium = find_program("chromium chromium-browser google-chrome");
  ASSERT_FALSE(chromium.empty())
      << "Chromium is not installed: this test renders the embedding SVG in headless Chromium "
         "(Debian package 'chromium'; add it to tools/deps)";
  const std::string python = find_program("python3");
  ASSERT_FALSE(python.empty()) << "python3 is needed to read the screenshot";

  const fs::path profile = dir / "chromium-profile";
  fs::create_directories(profile);
  std::ostringstream cmd;
  cmd << "timeout 120 '" << chromium << "' --headless --no-sandbox --disable-gpu --disable-background-networking"
      << " --disable-component-update --disable-sync --no-first-run --hide-scrollbars"
      << " --user-data-dir='" << profile.string() << "' --screenshot='" << png_path.string() << "'"
      << " --window-size=" << width << "," << height << " 'file://" << svg_path.string() << "' > '"
      << (dir / "chromium.log").string() << "' 2>&1";
  const int status = std::system(cmd.str().c_str());
  ASSERT_TRUE(fs::exists(png_path)) << "Chromium wrote no screenshot (exit status " << status << "), see "
                                    << (dir / "chromium.log").string();
  EXPECT_GT(fs::file_size(png_path), 10000u);

  const std::string counts =
      run("'" + python + "' '" BOOMGOV_SOURCE_DIR "/tests/png_ink.py' '" + png_path.string() + "'");
  std::istringstream in(counts);
  long w = 0, h = 0, total = 0, nonwhite = 0, red = 0, blue = 0, dark = 0;
  ASSERT_TRUE(static_cast<bool>(in >> w >> h >> total >> nonwhite >> red >> blue >> dark)) << counts;
  std::printf("screenshot %s: %ldx%ld, %.1f %% ink, red %ld, blue %ld, dark %ld pixels\n", png_path.c_str(), w, h,
              100.0 * static_cast<double>(nonwhite) / static_cast<double>(total), red, blue, dark);
  EXPECT_EQ(w, width);
  EXPECT_GT(nonwhite, total / 50) << "the screenshot is (nearly) blank";
  EXPECT_LT(nonwhite, total / 2) << "the screenshot is mostly ink: not the figure";
  EXPECT_GT(red, 2000) << "the wall (red) is missing";
  EXPECT_GT(blue, 300) << "the brick (blue) is missing";
  EXPECT_GT(dark, 2000) << "the mason (black), axes and text are missing";
}

}  // namespace
}  // namespace boomgov
