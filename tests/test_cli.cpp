// The boomgov command as a user meets it: exit codes, one-line errors, no partial files,
// refused corrupt and stale artifacts.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using boomgov::testing::boomgov;
using boomgov::testing::read;
using boomgov::testing::Result;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boomgov_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    site_ = dir_ / "site.yaml";
    fs::copy_file(fs::path(BOOMGOV_SOURCE_DIR) / "sites/mason_wall.yaml", site_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, site_;
};

TEST_F(Cli, HelpListsTheSubcommands) {
  const Result r = boomgov("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"compile", "run", "design"}) EXPECT_NE(r.output.find(sub), std::string::npos) << r.output;
}

TEST_F(Cli, BadSiteGivesOneLineAndWritesNothing) {
  std::string text = read(site_);
  text.replace(text.find("boom_mass: 2.5"), 14, "boom_mass: -3");
  std::ofstream(site_) << text;
  const Result r = boomgov("run " + site_.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(r.output.find(site_.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("crane.boom_mass"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  const Result c = boomgov("compile " + site_.string() + " -o " + (dir_ / "a.json").string());
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));
}

TEST_F(Cli, MissingSiteIsRefused) {
  const Result r = boomgov("compile " + (dir_ / "nope.yaml").string() + " -o " + (dir_ / "a.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("cannot open"), std::string::npos) << r.output;
}

TEST_F(Cli, ReferenceInsideAnObstacleIsRefused) {
  std::string text = read(site_);
  // (110 deg, 60 deg) hangs the load beside the wall's top, inside it.
  text.replace(text.find("[88 deg, -58 deg]"), 17, "[110 deg, 60 deg]");
  std::ofstream(site_) << text;
  const Result r = boomgov("compile " + site_.string() + " -o " + (dir_ / "a.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("references[1].target"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("wall"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));
}

TEST_F(Cli, YawOutsideTheEmbeddedSpanIsRefused) {
  // The obstacles are embedded over compiler.yaw_span (+-360 deg): a reference two turns away
  // would otherwise meet no polygon while its load hits the wall.
  std::string text = read(site_);
  text.replace(text.find("[88 deg, -58 deg]"), 17, "[88 deg, 662 deg]");
  std::ofstream(site_) << text;
  const Result r = boomgov("compile " + site_.string() + " -o " + (dir_ / "a.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("compiler.yaw_span"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));
}

TEST_F(Cli, NoArtifactIsLeftWhenTheSvgCannotBeWritten) {
  const Result r = boomgov("compile " + site_.string() + " -o " + (dir_ / "a.json").string() + " --svg /proc/nope/x.svg");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));
  EXPECT_FALSE(fs::exists(dir_ / "a.json.tmp"));
}

TEST_F(Cli, CompileThenRunTheArtifact) {
  const fs::path artifact = dir_ / "a.json", svg = dir_ / "a.svg";
  const Result c = boomgov("compile " + site_.string() + " -o " + artifact.string() + " --svg " + svg.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_TRUE(fs::exists(artifact));
  EXPECT_TRUE(fs::exists(svg));
  const Result r = boomgov("run " + artifact.string() + " --governor erg -o " + (dir_ / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"trajectory.csv", "summary.json", "time_series.svg", "operational_space.svg", "joint_space.svg", "report.html"})
    EXPECT_TRUE(fs::exists(dir_ / "run" / f)) << f;
  EXPECT_NE(read(dir_ / "run/summary.json").find("\"violation_count\": 0"), std::string::npos);
}

TEST_F(Cli, StaleAndCorruptArtifactsAreRefused) {
  const fs::path artifact = dir_ / "a.json";
  ASSERT_EQ(boomgov("compile " + site_.string() + " -o " + artifact.string()).exit_code, 0);
  std::string text = read(artifact);
  const fs::path corrupt = dir_ / "corrupt.json";
  std::ofstream(corrupt) << text.substr(0, text.size() - 100);
  Result r = boomgov("run " + corrupt.string() + " -o " + (dir_ / "x").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("not a valid artifact"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  std::ofstream(site_, std::ios::app) << "# edited after compiling\n";
  r = boomgov("run " + artifact.string() + " -o " + (dir_ / "x").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("stale"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

TEST_F(Cli, ObstacleAtThePivotIsRefusedAndOneOutOfReachDropped) {
  std::string text = read(site_);
  const std::string mason = "  - {name: mason, min: [1.30, -1.35, -2.20], max: [1.70, -0.95, -0.40]}";
  text.replace(text.find(mason), mason.size(), mason + "\n  - {name: far_shed, min: [8, 8, -2.2], max: [9, 9, 0]}");
  std::ofstream(site_) << text;
  Result r = boomgov("compile " + site_.string() + " -o " + (dir_ / "a.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("far_shed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dropped"), std::string::npos) << r.output;
  text.replace(text.find("[8, 8, -2.2], max: [9, 9, 0]"), 28, "[-0.2, -0.2, -0.5], max: [0.2, 0.2, 0.3]");
  std::ofstream(site_) << text;
  r = boomgov("compile " + site_.string() + " -o " + (dir_ / "b.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("contains the crane's pivot"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "b.json"));
}

// The beam at pivot height: out of the load's reach, in the boom's. It is not dropped: the
// warning says whose reach it is out of, and the boom's image of it is embedded.
TEST_F(Cli, ObstacleOutOfTheLoadsReachIsKeptForTheBoom) {
  std::string text = read(site_);
  const std::string mason = "  - {name: mason, min: [1.30, -1.35, -2.20], max: [1.70, -0.95, -0.40]}";
  text.replace(text.find(mason), mason.size(), mason + "\n  - {name: beam, min: [0.55, -0.5, 0.0], max: [0.95, 0.5, 0.5]}");
  std::ofstream(site_) << text;
  const Result r = boomgov("compile " + site_.string() + " -o " + (dir_ / "beam.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("obstacles[3] (beam): out of the load's reach within the limits: embedded for the boom only"),
            std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("dropped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("beam (boom)"), std::string::npos) << r.output;
  std::ofstream(site_) << text + "\ncompiler: {body_images: false}\n";
  const Result off = boomgov("compile " + site_.string() + " -o " + (dir_ / "beam_off.json").string());
  EXPECT_EQ(off.exit_code, 0) << off.output;
  EXPECT_NE(off.output.find("(beam): out of the load's reach within the limits: dropped"), std::string::npos) << off.output;
  EXPECT_NE(off.output.find("body_images: false"), std::string::npos) << off.output;
}

TEST_F(Cli, UnknownScenarioIsRefused) {
  const Result r = boomgov("run " + site_.string() + " --scenario nope -o " + (dir_ / "x").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no scenario named 'nope'"), std::string::npos) << r.output;
}

#ifdef BOOMGOV_SANITIZED
constexpr int kCampaignSites = 1;  // one site's compile and lifts: the files are the same code (CI's time budget)
#else
constexpr int kCampaignSites = 2;
#endif

TEST_F(Cli, CampaignWritesItsFilesAndRefusesBadRanges) {
  const fs::path out = dir_ / "campaign";
  Result r = boomgov("campaign --seed 5 --sites " + std::to_string(kCampaignSites) +
                     " --maneuvers-per-site 2 --duration 20 --threads 2 -q -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("maneuvers " + std::to_string(2 * kCampaignSites)), std::string::npos) << r.output;
  EXPECT_NE(read(out / "summary.json").find("\"format\": \"boomgov-campaign/1\""), std::string::npos);
  EXPECT_NE(read(out / "maneuvers.csv").find("site,maneuver,boxes,seed"), std::string::npos);
  r = boomgov("campaign --boxes 5 2 -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--boxes"), std::string::npos) << r.output;
  // NaN passes CLI11's range checks: refused by the command, not a crash (red team, session 5).
  for (const char* option : {"--mass-scale nan 1", "--payload-accuracy nan", "--duration nan", "--wind nan", "--torque-limit nan 5"}) {
    r = boomgov(std::string("campaign ") + option + " -o " + (dir_ / "bad").string());
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.output;
    EXPECT_NE(r.output.find("must be a finite number"), std::string::npos) << option << ": " << r.output;
  }
  r = boomgov("campaign --gust-band 1 0.5 -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--gust-band: expected LO HI [Hz] with 0 < LO <= HI <= 100, got 1 0.5"), std::string::npos) << r.output;
  r = boomgov("campaign --tighten-wind 5 -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the declared uncertainty swings the load"), std::string::npos) << r.output;
  // A campaign that runs nothing proves nothing (red team F5, session 5): below every site's
  // pitch range no start and goal is feasible; inside the 90 deg gap none is certified. Either is
  // the crane's doing, not the layout's: one compile a site, not twenty (session 13's red team).
  r = boomgov("campaign --sites 2 --maneuvers-per-site 2 --pitch 0 5 -q -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("campaign: no maneuver ran (0 sites compiled, 2 drawn and rejected"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("most sites: --pitch lies outside the site's pitch limits"), std::string::npos) << r.output;
  r = boomgov("campaign --sites 2 --maneuvers-per-site 2 --pitch 89.3 90.7 -q -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("most sites: no pitch drawn in the range is certified for every payload"), std::string::npos) << r.output;
#ifndef BOOMGOV_SANITIZED  // tightens for a 50 % error: minutes under ASan
  // Robust mode over 0.5 .. 1.5 x: one measurement to +-50 % leaves no swing range.
  r = boomgov("campaign --payload-unknown --mass-scale 0.5 1.5 --integral -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--payload-unknown with --mass-scale: the declared uncertainty swings the load"), std::string::npos) << r.output;
#endif
  r = boomgov("campaign --payload-unknown --mass-scale 0.4 1.5 -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--payload-unknown: --mass-scale HI may be at most 3 LO"), std::string::npos) << r.output;
  r = boomgov("campaign --payload-nominal --payload-accuracy 5 -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("excludes"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

}  // namespace
