// boomgov verify and boomgov octomap as a user meets them: exit 0 clear, 3 on intrusion, a JSON
// report; bad input gives one line, a non-zero exit and no file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <sstream>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using boomgov::testing::boomgov;
using boomgov::testing::read;
using boomgov::testing::Result;

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

const std::string kSite = std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml";

class VerifyCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("boomgov_verify_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const Result r = boomgov("run " + kSite + " -o " + (dir_ / "run").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
  fs::path csv() const { return dir_ / "run" / "trajectory.csv"; }
};
fs::path VerifyCli::dir_;

TEST_F(VerifyCli, GovernedRunIsClearAgainstBoxesAndVoxels) {
  const Result r = boomgov("verify " + csv().string() + " --site " + kSite + " -o " + (dir_ / "v1").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(lines(r.output), 1u) << r.output;
  EXPECT_NE(r.output.find("clear, min clearance"), std::string::npos) << r.output;
  const std::string json = read(dir_ / "v1" / "verify.json");
  EXPECT_NE(json.find("\"format\": \"boomgov-verify/1\""), std::string::npos);
  EXPECT_NE(json.find("\"clear\": true"), std::string::npos);
  const Result bt = boomgov("octomap " + kSite + " -o " + (dir_ / "site.bt").string() + " --resolution 0.05");
  ASSERT_EQ(bt.exit_code, 0) << bt.output;
  const Result v = boomgov("verify " + csv().string() + " --site " + kSite + " --octomap " + (dir_ / "site.bt").string() +
                           " -o " + (dir_ / "v2.json").string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("occupied voxels"), std::string::npos) << v.output;
  EXPECT_TRUE(fs::exists(dir_ / "v2.json"));
}

TEST_F(VerifyCli, IntrusionExitsWithThree) {
  // The same trajectory against a site whose mason stands where the load passed.
  std::string site = read(kSite);
  const std::string from = "{name: mason, min: [1.30, -1.35, -2.20], max: [1.70, -0.95, -0.40]}";
  ASSERT_NE(site.find(from), std::string::npos);
  site.replace(site.find(from), from.size(), "{name: mason, min: [1.30, -1.35, -2.20], max: [1.70, -0.95, -0.40]}\n  - {name: pole, min: [1.0, -1.45, -1.0], max: [1.3, -1.1, 0.5]}");
  write(dir_ / "pole.yaml", site);
  const Result r = boomgov("verify " + csv().string() + " --site " + (dir_ / "pole.yaml").string() + " -o " + (dir_ / "v3.json").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_EQ(lines(r.output), 1u) << r.output;
  EXPECT_NE(r.output.find("INTRUSION: first at t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pole"), std::string::npos) << r.output;
  EXPECT_NE(read(dir_ / "v3.json").find("\"clear\": false"), std::string::npos);
}

TEST_F(VerifyCli, BadInputGivesOneLineAndNoReport) {
  const std::string out = (dir_ / "bad.json").string();
  auto expect_error = [&](const std::string& args, const std::string& needle) {
    const Result r = boomgov(args + " -o " + out);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.exit_code, 3) << args;
    EXPECT_EQ(lines(r.output), 1u) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  };
  expect_error("verify " + (dir_ / "none.csv").string() + " --site " + kSite, "none.csv: cannot open the trajectory");
  write(dir_ / "cols.csv", "t,theta1,theta2,theta3\n0,0,0,1\n");
  expect_error("verify " + (dir_ / "cols.csv").string() + " --site " + kSite, "cols.csv:1: theta4: missing column");
  write(dir_ / "cell.csv", "t,theta1,theta2,theta3,theta4\n0,0,0,1,1\n0.01,0,zero,1,1\n");
  expect_error("verify " + (dir_ / "cell.csv").string() + " --site " + kSite, "cell.csv:3: theta2: not a number: 'zero'");
  expect_error("verify " + csv().string() + " --site " + kSite + " --octomap " + (dir_ / "none.bt").string(), "none.bt: cannot open");
  write(dir_ / "corrupt.bt", "# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0.1\ndata\n\x03");
  expect_error("verify " + csv().string() + " --site " + kSite + " --octomap " + (dir_ / "corrupt.bt").string(),
               "corrupt.bt: data: truncated");
  write(dir_ / "corrupt.ot", "# Octomap OcTree file\nid OcTree\nsize 1\nres 0.1\ndata\n\x01\x02");
  expect_error("verify " + csv().string() + " --site " + kSite + " --octomap " + (dir_ / "corrupt.ot").string(),
               "corrupt.ot: data: truncated");
}

TEST_F(VerifyCli, OctomapFromPointsAndItsErrors) {
  write(dir_ / "cloud.xyz", "1 0 0\n1 0.05 0\n1 0.1 0\n");
  const Result ok = boomgov("octomap --points " + (dir_ / "cloud.xyz").string() + " --origin 0 0 0 -o " + (dir_ / "cloud.bt").string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_GT(fs::file_size(dir_ / "cloud.bt"), 20u);
  write(dir_ / "bad.xyz", "1 0 0\n1 x 0\n");
  const Result bad = boomgov("octomap --points " + (dir_ / "bad.xyz").string() + " -o " + (dir_ / "bad.bt").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_EQ(lines(bad.output), 1u) << bad.output;
  EXPECT_NE(bad.output.find("bad.xyz:2: y: must be a finite number"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad.bt"));
  // A site whose scan is corrupt: compile names the site, the field and the octree's problem.
  write(dir_ / "s.bt", "not an octree");
  std::string site = read(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall_scan.yaml");
  site.replace(site.find("file: mason_wall_scan.bt"), 24, "file: s.bt");
  write(dir_ / "s.yaml", site);
  const Result c = boomgov("compile " + (dir_ / "s.yaml").string() + " -o " + (dir_ / "s.json").string());
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_EQ(lines(c.output), 1u) << c.output;
  EXPECT_NE(c.output.find("s.yaml:"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("scan.file: "), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("s.bt: header: not an OctoMap file"), std::string::npos) << c.output;
  EXPECT_FALSE(fs::exists(dir_ / "s.json"));
}

// sites/tower_mast.yaml: the mast is out of the load's way and in the boom's. Governed with the
// body images the boom stays clear; without them (compiler.body_images: false), or ungoverned,
// verify finds the boom inside the mast.
TEST(VerifyCliTowerMast, TheBoomIsKeptClearOnlyWithItsImages) {
  const std::string mast = std::string(BOOMGOV_SOURCE_DIR) + "/sites/tower_mast.yaml";
  const fs::path dir = fs::temp_directory_path() / ("boomgov_verify_mast_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write(dir / "no_bodies.yaml", read(mast) + "\ncompiler: {body_images: false}\n");
  struct Case {
    std::string name, site, governor;
    int exit;
  };
  for (const Case& c : {Case{"governed", mast, "erg", 0}, Case{"load images only", (dir / "no_bodies.yaml").string(), "erg", 3},
                        Case{"ungoverned", mast, "none", 3}}) {
    SCOPED_TRACE(c.name);
    const fs::path out = dir / (c.governor + std::to_string(c.exit));
    const Result run = boomgov("run " + c.site + " --scenario swing_past_the_mast --governor " + c.governor + " -o " + out.string());
    // The ungoverned run breaks the swing limit too: boomgov run's exit 3 (the report is written).
    ASSERT_EQ(run.exit_code, c.governor == "none" ? 3 : 0) << run.output;
    if (c.site != mast) {
      EXPECT_NE(run.output.find("body_images: false"), std::string::npos) << run.output;
    }
    const Result v = boomgov("verify " + (out / "trajectory.csv").string() + " --site " + mast);
    std::printf("%s: %s", c.name.c_str(), v.output.c_str());
    EXPECT_EQ(v.exit_code, c.exit) << v.output;
    EXPECT_NE(v.output.find("; boom "), std::string::npos) << "every run reports the boom: " << v.output;
    EXPECT_NE(v.output.find("ballast arm "), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("hook block "), std::string::npos) << v.output;
    if (c.exit == 3) {
      EXPECT_NE(v.output.find("the boom "), std::string::npos) << "the boom, not the load, strikes: " << v.output;
      EXPECT_NE(v.output.find("inside mast"), std::string::npos) << v.output;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
