// boomgov as a hostile or careless user meets it (issue 12): outputs that would overwrite an
// input, runs that did not happen, unbounded sizes, blocking files, messages that name the
// field, usage errors and exit codes (tools/boomgov/exit_codes.hpp).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "boomgov/runtime/content_hash.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using boomgov::testing::boomgov;
using boomgov::testing::read;
using boomgov::testing::Result;

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

class CliTrust : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boomgov_trust_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    site_ = dir_ / "site.yaml";
    fs::copy_file(fs::path(BOOMGOV_SOURCE_DIR) / "sites/mason_wall.yaml", site_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string edited(const std::string& from, const std::string& to) const {
    std::string text = read(site_);
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }
  fs::path write_site(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // One line "boomgov: error: ..." naming `field`, exit 2, and `output` not written.
  void expect_refused(const std::string& arguments, const std::string& field, const fs::path& output = {}) const {
    const Result r = boomgov(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
    EXPECT_EQ(lines(r.output), 1u) << r.output;
    EXPECT_EQ(r.output.rfind("boomgov: error: ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(field), std::string::npos) << field << " in " << r.output;
    if (!output.empty()) {
      EXPECT_FALSE(fs::exists(output)) << output;
    }
  }
  fs::path dir_, site_;
};

// Item 3: an output that is an input, or another output, by name, hard link or symlink.
TEST_F(CliTrust, OutputsThatAreInputsAreRefused) {
  const std::string site_text = read(site_);
  expect_refused("compile " + site_.string() + " -o " + site_.string(), "is the input");
  expect_refused("compile " + site_.string() + " -o " + (dir_ / "a.json").string() + " --svg " + site_.string(), "--svg",
                 dir_ / "a.json");
  fs::create_hard_link(site_, dir_ / "hard.yaml");
  expect_refused("compile " + site_.string() + " -o " + (dir_ / "hard.yaml").string(), "is the input");
  fs::create_symlink(site_, dir_ / "soft.json");
  expect_refused("compile " + site_.string() + " -o " + (dir_ / "soft.json").string(), "is the input");
  expect_refused("compile " + site_.string() + " -o " + (dir_ / "a.json").string() + " --svg " + (dir_ / "." / "a.json").string(),
                 "is also the output of -o", dir_ / "a.json");
  EXPECT_EQ(read(site_), site_text);
  // A result directory is replaced as a whole: it must not hold the input.
  fs::create_directories(dir_ / "runs");
  fs::copy_file(site_, dir_ / "runs" / "site.yaml");
  expect_refused("run " + (dir_ / "runs" / "site.yaml").string() + " -o " + (dir_ / "runs").string(), "holds the input");
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "site.yaml"));
  // Nor files boomgov did not write.
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "notes.txt") << "mine";
  expect_refused("design " + site_.string() + " -o " + (dir_ / "mine").string(), "which boomgov did not write");
  EXPECT_EQ(read(dir_ / "mine" / "notes.txt"), "mine");
}

// Item 11: an empty output path.
TEST_F(CliTrust, EmptyOutputPathIsRefused) {
  expect_refused("compile " + site_.string() + " -o ''", "-o: an empty path");
  expect_refused("run " + site_.string() + " -o ''", "-o: an empty path");
  expect_refused("campaign --sites 1 -o ''", "-o: an empty path");
}

// Item 6: an infeasible start runs nothing and writes nothing.
TEST_F(CliTrust, InfeasibleStartWritesNothing) {
  const fs::path site = write_site("fast.yaml", edited("[0, 0, 105 deg, 90 deg, 0, 0, 0, 0]", "[0, 0, 105 deg, 90 deg, 0, 0, 0, 0.3]"));
  const Result r = boomgov("run " + site.string() + " -o " + (dir_ / "run").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // Refused before anything runs: since issue 11 the compiler puts every start through the
  // governor's own admissibility check.
  EXPECT_NE(r.output.find("the governor refuses this start"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

// Item 7: every size bounded, with the field and the size asked for.
TEST_F(CliTrust, UnboundedSizesAreRefusedNamingTheField) {
  const fs::path out = dir_ / "a.json";
  expect_refused("compile " + write_site("t.yaml", edited("erg:", "compiler:\n  tolerance: 1e-9\nerg:")).string() + " -o " + out.string(),
                 "compiler.tolerance: 1e-09 rad over a yaw span of 12.57 rad asks for", out);
  expect_refused("compile " + write_site("y.yaml", edited("erg:", "compiler:\n  yaw_span: [-1e6, 1e6]\nerg:")).string() + " -o " + out.string(),
                 "compiler.yaw_span: must lie within [-1440, 1440] deg", out);
  expect_refused("compile " + write_site("d.yaml", edited("duration: 120", "duration: 1e9")).string() + " -o " + out.string(),
                 "scenarios[0].duration: 1e9 s asks for 1e+12 plant steps", out);
  // An artifact's plant_step (re-sealed, as a hostile edit would be) is bounded before the run.
  ASSERT_EQ(boomgov("compile " + site_.string() + " -o " + out.string()).exit_code, 0);
  nlohmann::json j = nlohmann::json::parse(read(out));
  j["simulation"]["plant_step"] = 1e-9;
  j.erase("payload_hash");
  j["payload_hash"] = boomgov::content_hash(j.dump());
  std::ofstream(dir_ / "fine.json") << j.dump();
  expect_refused("run " + (dir_ / "fine.json").string() + " -o " + (dir_ / "run").string(), "plant_step", dir_ / "run");
}

TEST_F(CliTrust, OnlyRegularFilesAreRead) {
  expect_refused("compile /dev/zero -o " + (dir_ / "a.json").string(), "/dev/zero: is not a regular file", dir_ / "a.json");
  expect_refused("compile " + dir_.string() + " -o " + (dir_ / "a.json").string(), "is a directory, not a site file", dir_ / "a.json");
  // A FIFO as scan.file: refused at once, not waited on.
  ASSERT_EQ(::mkfifo((dir_ / "scan.bt").c_str(), 0600), 0);
  const fs::path scanned = write_site("scan.yaml", edited("obstacles:", "scan: {file: scan.bt}\nobstacles:"));
  expect_refused("compile " + scanned.string() + " -o " + (dir_ / "a.json").string(), "scan.bt: is not a regular file", dir_ / "a.json");
  // A site over the size cap.
  const fs::path big = dir_ / "big.yaml";
  std::ofstream(big).put('#');
  fs::resize_file(big, std::uintmax_t{65} << 20);
  expect_refused("compile " + big.string() + " -o " + (dir_ / "a.json").string(), "more than the 64.0 MiB a site file may");
}

// Item 11: field ranges, usage errors, seeds, write errors, a campaign that reached nothing.
TEST_F(CliTrust, MessagesNameTheField) {
  const fs::path out = dir_ / "a.json";
  expect_refused("compile " + write_site("b.yaml", edited("boom_length: 2", "boom_length: 1e308")).string() + " -o " + out.string(),
                 "crane.boom_length: must lie in [0.001, 1000] m, got 1e+308", out);
  expect_refused("compile " + write_site("g.yaml", edited("gravity: 9.81", "gravity: 1e-300")).string() + " -o " + out.string(),
                 "crane.gravity: must lie in [0.1, 100] m/s^2", out);
  expect_refused("compile " + site_.string(), "--output is required");
  expect_refused("run", "input is required");
  expect_refused("campaign --seed -1 -o " + (dir_ / "c").string(), "--seed", dir_ / "c");
  expect_refused("campaign --seed 1e23 -o " + (dir_ / "c").string(), "must be a whole number from 0 to 18446744073709551615", dir_ / "c");
  expect_refused("plan " + site_.string() + " --planner rrtstar --seed 4294967296 -o " + (dir_ / "p").string(), "--seed", dir_ / "p");
  // The write error's reason, as the system gives it.
  const int fd = ::open("/sys/boomgov_probe.json", O_WRONLY | O_CREAT | O_EXCL, 0600);
  const int err = errno;
  if (fd >= 0) {
    ::close(fd);
    ::unlink("/sys/boomgov_probe.json");
  } else {
    expect_refused("compile " + site_.string() + " -o /sys/boomgov_x.json", std::string("cannot write the file: ") + std::strerror(err));
  }
}

TEST_F(CliTrust, CampaignThatReachesNoGoalStatesNoMean) {
  const Result r = boomgov("campaign --sites 1 --maneuvers-per-site 2 --duration 1 -q -o " + (dir_ / "c").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_NE(r.output.find("reached 0"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("mean 0.00"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no maneuver reached its goal"), std::string::npos) << r.output;
  EXPECT_NE(read(dir_ / "c" / "summary.json").find("\"mean\": null"), std::string::npos);
}

// Item 8 at compile time: a constraint set too large for the period (here the paper's half-planes,
// load and boom families, against a 20 us period: 3 x 558 x 20 ns = 33 us) is warned about.
TEST_F(CliTrust, CompileWarnsWhenTheConstraintSetMayBreakThePeriod) {
  const fs::path site = write_site("fast.yaml", edited("  governor_period: 0.01", "  governor_period: 2e-5\nsimulation:\n  plant_step: 1e-5\n  record_period: 1e-3"));
  const Result r = boomgov("compile " + site.string() + " -q -o " + (dir_ / "a.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("boomgov: warning: " + site.string() + ": erg.governor_period: 558 half-planes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("more than 25 % of the 0.02 ms period"), std::string::npos) << r.output;
  const Result paper = boomgov("compile " + site_.string() + " -q -o " + (dir_ / "b.json").string());
  EXPECT_EQ(paper.output.find("governor_period"), std::string::npos) << paper.output;
}

// Item 8: the worst governor step against the period, in the table and summary.json.
TEST_F(CliTrust, RunReportsTheWorstGovernorStepAgainstThePeriod) {
  const Result r = boomgov("run " + site_.string() + " --scenario paper -o " + (dir_ / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("% of its 10.0 ms period"), std::string::npos) << r.output;
  const nlohmann::json s = nlohmann::json::parse(read(dir_ / "run" / "summary.json"));
  EXPECT_DOUBLE_EQ(s["governor_step"]["period"].get<double>(), 0.01);
  EXPECT_NEAR(s["governor_step"]["max_over_period"].get<double>(), s["governor_step"]["max"].get<double>() / 0.01, 1e-12);
  EXPECT_TRUE(s["governor_step"]["overruns"].is_number_integer());
}

}  // namespace
