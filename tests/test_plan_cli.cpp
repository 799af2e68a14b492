// boomgov plan, compare and run --governor assisted as a user meets them: the files they
// write, and one-line errors with nothing written on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using boomgov::testing::boomgov;
using boomgov::testing::read;
using boomgov::testing::Result;

std::string site(const char* name) { return std::string(BOOMGOV_SOURCE_DIR) + "/sites/" + name; }

class PlanCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boomgov_plan_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PlanCli, PlanWritesTheRunFilesAndThePlan) {
  const Result r = boomgov("plan " + site("mason_wall.yaml") + " --planner rrtconnect --seed 3 --timing-search quick -o " + dir_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"trajectory.csv", "summary.json", "plan.json", "joint_space.svg", "time_series.svg", "operational_space.svg", "report.html"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  EXPECT_EQ(read(dir_ / "trajectory.csv").substr(0, 20), "t,theta1,theta2,thet");
  const nlohmann::json plan = nlohmann::json::parse(read(dir_ / "plan.json"));
  EXPECT_EQ(plan["format"], "boomgov-plan/1");
  EXPECT_EQ(plan["seed"], 3);
  EXPECT_EQ(plan["legs"].size(), 2u);
  EXPECT_GT(plan["timing"]["speed"].get<double>(), 0.0);
  const nlohmann::json summary = nlohmann::json::parse(read(dir_ / "summary.json"));
  EXPECT_EQ(summary["violation_count"], 0);
  EXPECT_NE(r.output.find("violations: 0"), std::string::npos) << r.output;
}

TEST_F(PlanCli, BadOptionsGiveAnErrorAndWriteNothing) {
  for (const std::string args : {"--planner rrt", "--planner rrtstar --iterations 10 --time 1", "--planner rrtstar --scenario nope",
                                 "--planner rrtstar --clearance 90", "--planner rrtstar --timing-search fast"}) {
    const Result r = boomgov("plan " + site("mason_wall.yaml") + " " + args + " -o " + dir_.string());
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_FALSE(fs::exists(dir_)) << args;
    EXPECT_FALSE(r.output.empty()) << args;
  }
}

TEST_F(PlanCli, CompareWritesTableCsvJsonSvgAndLog) {
  const Result r = boomgov("compare " + site("screen_wall.yaml") + " --scenario round_the_screen --planners rrtconnect --seeds 1 --timing-search quick -o " +
                           dir_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"comparison.csv", "comparison.json", "paths.svg", "benchmark.log"}) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  EXPECT_NE(r.output.find("stalled"), std::string::npos) << r.output;  // the plain governor, on this site
  EXPECT_NE(r.output.find("erg_assisted"), std::string::npos);
  EXPECT_EQ(read(dir_ / "benchmark.log").substr(0, 12), "OMPL version");
  const nlohmann::json j = nlohmann::json::parse(read(dir_ / "comparison.json"));
  ASSERT_EQ(j["methods"].size(), 3u);
  EXPECT_EQ(j["methods"][0]["reach_seconds"][0], nullptr);   // erg: stalled
  EXPECT_TRUE(j["methods"][1]["reach_seconds"][0].is_number());  // assisted: reached
}

TEST_F(PlanCli, RunWithTheAssistedGovernor) {
  const Result r = boomgov("run " + site("screen_wall.yaml") + " --scenario round_the_screen --governor assisted -o " + dir_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(read(dir_ / "summary.json"));
  EXPECT_TRUE(summary["references"][0]["reached"].get<bool>());
  EXPECT_EQ(summary["violation_count"], 0);
}

// sites/tower_mast.yaml: the timing search also measures the boom (at the recorded samples):
// without that it took a speed whose tracking error put the boom 0.148 m into the mast.
TEST_F(PlanCli, ExecutedPlanKeepsTheBoomClear) {
  const Result r = boomgov("plan " + site("tower_mast.yaml") + " --scenario swing_past_the_mast --planner rrtconnect --seed 1" +
                           " --iterations 2000 --true-images -o " + dir_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Result v = boomgov("verify " + (dir_ / "trajectory.csv").string() + " --site " + site("tower_mast.yaml"));
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("; boom "), std::string::npos) << v.output;
}

}  // namespace
