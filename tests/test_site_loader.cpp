// Site files: the paper's site loads as documented; bad input is refused with one line naming
// the file, the field and the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {


std::string paper_site_text() {
  std::ifstream in(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the site";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Expects an InputError whose single line names the file and the field.
void expect_refused(const std::string& text, const std::string& field, const std::string& problem) {
  try {
    parse_site(text, "site.yaml");
    ADD_FAILURE() << "accepted; expected an error on " << field;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind("site.yaml", 0), 0u) << message;
    EXPECT_NE(message.find(field), std::string::npos) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
}

TEST(SiteLoader, LoadsThePapersSite) {
  const Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  EXPECT_EQ(site.name, "mason_wall");
  EXPECT_DOUBLE_EQ(site.crane.boom_mass, 2.5);
  EXPECT_DOUBLE_EQ(site.crane.payload_mass, 3.5);
  EXPECT_DOUBLE_EQ(site.crane.ballast_mass, 6.0);
  EXPECT_DOUBLE_EQ(site.crane.ballast_inertia, 0.125);
  EXPECT_NEAR(site.limits.pitch_min, std::numbers::pi / 18, 1e-15);
  EXPECT_NEAR(site.limits.pitch_max, 8 * std::numbers::pi / 9, 1e-15);
  EXPECT_NEAR(site.limits.swing, std::numbers::pi / 36, 1e-15);
  ASSERT_EQ(site.obstacles.size(), 3u);
  EXPECT_EQ(site.obstacles[2].name, "mason");
  EXPECT_DOUBLE_EQ(site.obstacles[0].max(2), -1.2);
  ASSERT_TRUE(site.ground_z);
  EXPECT_DOUBLE_EQ(*site.ground_z, -2.2);
  EXPECT_NEAR(site.erg.zeta, 10 * kDeg, 1e-15);
  EXPECT_EQ(site.simulation.timing.governor_every, 10);
  const Scenario* paper = site.find_scenario("paper");
  ASSERT_NE(paper, nullptr);
  EXPECT_NEAR(paper->initial_state(2), 105 * kDeg, 1e-15);
  EXPECT_NEAR(paper->initial_state(3), 90 * kDeg, 1e-15);
  ASSERT_EQ(paper->references.size(), 2u);
  EXPECT_NEAR(paper->references[0].target(1), -48 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(paper->references[1].time, 60.0);
  EXPECT_DOUBLE_EQ(paper->duration, 120.0);
  EXPECT_EQ(site.content_hash.size(), 16u);
}

TEST(SiteLoader, EverySiteInSitesLoads) {
  for (const char* name : {"mason_wall.yaml", "building_corner.yaml", "yard_behind.yaml"}) {
    const std::string path = std::string(BOOMGOV_SOURCE_DIR) + "/sites/" + name;
    if (!std::ifstream(path)) continue;  // sites added later are covered by the compiler tests
    EXPECT_NO_THROW(load_site(path)) << path;
  }
}

TEST(SiteLoader, MissingFileIsRefused) {
  try {
    load_site("/nonexistent/site.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/site.yaml: cannot open"), std::string::npos);
  }
}

// swing_margin's and embed_obstacles' preconditions (docs/api.md "Errors", precondition
// violations) hold for every site the loader accepts: it refuses each site that would break one.
TEST(SiteLoader, RefusesWhatTheCompilersPreconditionsExclude) {
  const std::string site = paper_site_text();
  expect_refused(replace(site, "rope_length: 1", "rope_length: 0"), "crane.rope_length", "must be positive");
  expect_refused(replace(site, "swing: 5 deg", "swing: 30 deg"), "limits.swing", "below 0.5 rad");
  expect_refused(replace(site, "swing: 5 deg", "swing: -5 deg"), "limits.swing", "positive");
  expect_refused(replace(site, "pitch: [10 deg, 160 deg]", "pitch: [-10 deg, 160 deg]"), "limits.pitch", "inside (0, pi)");
  expect_refused(replace(site, "pitch: [10 deg, 160 deg]", "pitch: [10 deg, 190 deg]"), "limits.pitch", "inside (0, pi)");
  expect_refused(site + "compiler:\n  tolerance: 0 deg\n", "compiler.tolerance", "positive");
  expect_refused(site + "compiler:\n  yaw_span: [90 deg, -90 deg]\n", "compiler.yaw_span", "min < max");
}

TEST(SiteLoader, MalformedYamlIsRefusedWithItsLine) {
  expect_refused("format: boomgov-site/1\nname: [unclosed\n", "malformed YAML", "");
}

TEST(SiteLoader, BadFieldsAreRefused) {
  const std::string site = paper_site_text();
  expect_refused(replace(site, "boom_mass: 2.5", "boom_mass: -2.5"), "crane.boom_mass", "must be positive");
  expect_refused(replace(site, "boom_mass: 2.5", "boom_mass: .nan"), "crane.boom_mass", "finite");
  expect_refused(replace(site, "boom_mass: 2.5", "boom_mass: heavy"), "crane.boom_mass", "must be a number");
  expect_refused(replace(site, "  boom_mass: 2.5\n", ""), "crane.boom_mass", "missing");
  expect_refused(replace(site, "boom_mass: 2.5", "boom_mas: 2.5"), "crane.boom_mas", "unknown field");
  expect_refused(replace(site, "pitch: [10 deg, 160 deg]", "pitch: [160 deg, 10 deg]"), "limits.pitch", "min < max");
  expect_refused(replace(site, "swing: 5 deg", "swing: 5 furlongs"), "limits.swing", "angle");
  expect_refused(replace(site, "max: [1.20,  2.40, -1.20]", "max: [0.50,  2.40, -1.20]"), "obstacles[0].max", "zero-size");
  expect_refused(replace(site, "min: [0.50, -2.40, -2.20]", "min: [0.50, -2.40]"), "obstacles[0].min", "3 numbers");
  expect_refused(replace(site, "name: brick", "name: wall"), "obstacles[1].name", "duplicate");
  expect_refused(replace(site, "zeta: 10 deg", "zeta: 1 deg"), "erg.zeta", "must exceed delta");
  expect_refused(replace(site, "at: 60}", "at: 600}"), "scenarios[0].references[1].at", "after the scenario");
  expect_refused(replace(site, "duration: 120", "duration: 0"), "scenarios[0].duration", "must be positive");
  expect_refused(replace(site, "format: boomgov-site/1", "format: boomgov-site/9"), "format", "boomgov-site/1");
  expect_refused(replace(site, "initial_state: [0, 0, 105 deg, 90 deg, 0, 0, 0, 0]", "initial_state: [0, 0, 105 deg]"),
                 "scenarios[0].initial_state", "8 numbers");
  expect_refused(replace(site, "scenarios:", "surprise: 1\nscenarios:"), "surprise", "unknown field");
  expect_refused(replace(site, "boom_mass: 2.5", "boom_mass: 2.5\n  boom_mass: -1"), "crane.boom_mass", "given twice");
  expect_refused(replace(site, "boom_mass: 2.5", "boom_mass: 0x2.8p0"), "crane.boom_mass", "decimal");
  expect_refused(replace(site, "design_pitch: 60 deg", "design_pitch: 400 deg"), "controller.design_pitch", "inside limits.pitch");
  expect_refused(replace(site, "    input: [1, 1]\n", "    input: [1, 1]\n  gain_schedule: {enabled: maybe}\n"),
                 "controller.gain_schedule.enabled", "true or false");
  expect_refused(replace(site, "    input: [1, 1]\n", "    input: [1, 1]\n  gain_schedule: {points: 2.9}\n"),
                 "controller.gain_schedule.points", "whole number");
  expect_refused(replace(site, "description: The paper", "description: [a, b]\n# The paper"), "description", "must be a string");
  expect_refused(replace(site, "governor_period: 0.01", "governor_period: 0.01\nsimulation: {plant_step: 1e-300}"),
                 "simulation.plant_step", "must lie in");
}

TEST(SiteLoader, DeclaredUncertainty) {
  const std::string site = paper_site_text();
  const Site s = parse_site(replace(site, "\nlimits:", "\nuncertainty: {wind: {mean: 0.3, gust: 0.2}, noise: {angle: 0.1 deg, rate: 1 deg}, rope_tolerance: 0.05}\nlimits:"),
                            "u.yaml");
  EXPECT_DOUBLE_EQ(s.uncertainty.wind_mean, 0.3);
  EXPECT_DOUBLE_EQ(s.uncertainty.wind_gust, 0.2);
  EXPECT_DOUBLE_EQ(s.uncertainty.noise_angle, 0.1 * kDeg);
  EXPECT_DOUBLE_EQ(s.uncertainty.noise_rate, 1.0 * kDeg);
  EXPECT_DOUBLE_EQ(s.uncertainty.rope_tolerance, 0.05);
  EXPECT_FALSE(parse_site(site, "paper.yaml").uncertainty.declared());
  expect_refused(replace(site, "\nlimits:", "\nuncertainty: {wind: {mean: -1}}\nlimits:"), "uncertainty.wind.mean", "must not be negative");
  expect_refused(replace(site, "\nlimits:", "\nuncertainty: {rope_tolerance: 0.9}\nlimits:"), "uncertainty.rope_tolerance", "must lie in");
  expect_refused(replace(site, "\nlimits:", "\nuncertainty: {noise: {angle: 10 deg}}\nlimits:"), "uncertainty.noise.angle", "must lie in");
  expect_refused(replace(site, "\nlimits:", "\nuncertainty: {wind: 0.3}\nlimits:"), "uncertainty.wind", "mapping");
  expect_refused(replace(site, "\nlimits:", "\nuncertainty: {gusts: 1}\nlimits:"), "uncertainty.gusts", "unknown field");
}

TEST(SiteLoader, BoomBodies) {
  const std::string site = paper_site_text();
  const Site none = parse_site(site, "site.yaml");
  EXPECT_EQ(none.bodies.boom_growth(), 0.0);  // the boom's axis is kept clear by default
  EXPECT_FALSE(none.bodies.hook_block);
  EXPECT_TRUE(none.compiler.body_images);
  const Site with = parse_site(replace(site, "load_radius: 0.0", "load_radius: 0.0\nboom: {radius: 0.05, clearance: 0.1, hook_block: {radius: 0.12}}"), "site.yaml");
  EXPECT_DOUBLE_EQ(with.bodies.boom_growth(), 0.15);
  EXPECT_TRUE(with.bodies.hook_block);
  EXPECT_DOUBLE_EQ(with.bodies.hook_growth(), 0.12);
  EXPECT_DOUBLE_EQ(with.bodies.ballast_growth(), 0.15);  // the boom's unless given
  const Site arm = parse_site(replace(site, "load_radius: 0.0", "load_radius: 0.0\nboom: {radius: 0.05, ballast_arm: {radius: 0.2}}"), "site.yaml");
  EXPECT_DOUBLE_EQ(arm.bodies.ballast_growth(), 0.2);
  const auto with_boom = [&](const std::string& boom) { return replace(site, "load_radius: 0.0", "load_radius: 0.0\nboom: " + boom); };
  expect_refused(with_boom("{radius: -0.05}"), "boom.radius", "must not be negative");
  expect_refused(with_boom("{radius: 0.05, girth: 1}"), "boom.girth", "unknown field");
  expect_refused(with_boom("{hook_block: {clearance: 0.1}}"), "boom.hook_block.radius", "missing");
  expect_refused(with_boom("{ballast_arm: {clearance: -1}}"), "boom.ballast_arm.clearance", "must not be negative");
  expect_refused(with_boom("0.05"), "boom", "mapping");
  expect_refused(replace(site, "governor_period: 0.01", "governor_period: 0.01\ncompiler: {body_images: sometimes}"),
                 "compiler.body_images", "true or false");
}

// erg.margin: lyapunov (the paper, the default) or predictive; erg.horizon [s], by default one
// swing period of the site's rope (docs/erg.md, "Predictive margin").
TEST(SiteLoader, SafetyMarginKindAndHorizon) {
  const std::string site = paper_site_text();
  const Site plain = parse_site(site, "p.yaml");
  EXPECT_EQ(plain.erg.margin, SafetyMarginKind::lyapunov);
  EXPECT_NEAR(plain.erg.horizon, 2.0 * std::numbers::pi * std::sqrt(1.0 / plain.crane.gravity), 1e-12);  // 1 m rope: 2.006 s
  const Site p = parse_site(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  margin: predictive"), "p.yaml");
  EXPECT_EQ(p.erg.margin, SafetyMarginKind::predictive);
  EXPECT_DOUBLE_EQ(p.erg.horizon, plain.erg.horizon);
  // Its terminal level sets must be certified at every applied pitch: the pitch table (every
  // site's default), and design_pitch asked for is refused.
  EXPECT_TRUE(plain.compiler.pitch_table);
  EXPECT_FALSE(parse_site(site + "compiler:\n  lyapunov: design_pitch\n", "p.yaml").compiler.pitch_table);
  EXPECT_TRUE(p.compiler.pitch_table);
  expect_refused(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  margin: predictive") + "compiler:\n  lyapunov: design_pitch\n",
                 "compiler.lyapunov", "must be pitch_table with erg.margin predictive");
  const Site h = parse_site(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  margin: predictive\n  horizon: 3.5"), "p.yaml");
  EXPECT_DOUBLE_EQ(h.erg.horizon, 3.5);
  EXPECT_EQ(parse_site(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  margin: lyapunov"), "p.yaml").erg.margin,
            SafetyMarginKind::lyapunov);
  expect_refused(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  margin: trajectory"), "erg.margin",
                 "must be 'lyapunov' or 'predictive', got 'trajectory'");
  expect_refused(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  horizon: -1"), "erg.horizon", "must be positive");
  // At least one swing period (2.006 s for the 1 m rope) with the predictive margin.
  expect_refused(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  margin: predictive\n  horizon: 1"), "erg.horizon",
                 "must be at least one swing period of the rope");
  // The gain: at most 100 (session 7's red team broke the swing limit with k = 300-1000 in both modes).
  EXPECT_EQ(parse_site(replace(site, "  k: 30", "  k: 100"), "k.yaml").erg.k, 100.0);
  expect_refused(replace(site, "  k: 30", "  k: 400"), "erg.k", "must be at most 100");
  expect_refused(replace(site, "governor_period: 0.01", "governor_period: 0.01\n  margin: predictive\n  horizon: 100"), "erg.horizon",
                 "plant steps");
}

TEST(SiteLoader, ErrorsNameTheLine) {
  try {
    parse_site(replace(paper_site_text(), "boom_mass: 2.5", "boom_mass: -1"), "site.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(std::string(e.what()), std::regex("^site\\.yaml:[0-9]+: crane\\.boom_mass"))) << e.what();
  }
}

}  // namespace
}  // namespace boomgov

namespace boomgov {
namespace {

// Hostile inputs in the fuzz corpus's spirit (tests/fuzz): deep nesting and binary bytes get a
// one-line InputError, not a crash or a stack overflow.
TEST(SiteLoaderHostile, DeepNestingAndBinaryBytesAreInputErrors) {
  for (const std::string& text : {std::string(20000, '['), std::string(5000 * 3, 'a').replace(1, 2, ": "),
                                  std::string("format: boomgov-site/1\nname: \x01\xff\x00\x7f", 33)}) {
    try {
      parse_site(text, "hostile.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.rfind("hostile.yaml", 0), 0u) << message;
    }
  }
}

}  // namespace
}  // namespace boomgov
