// The reader and the writers of boomgov/runtime/files.hpp: regular files only, with a cap; one
// file replaced atomically through a fresh temporary (never a planted link, never shared with a
// concurrent writer); a result directory replaced as one set. The kill tests use this test's own
// copy of files.cpp, built with the writer's delay hook (tests/CMakeLists.txt); the race tests
// run two real boomgov processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "../tools/boomgov/output_directory.hpp"
#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/content_hash.hpp"
#include "boomgov/runtime/files.hpp"
#include "cli_runner.hpp"

namespace boomgov::cli {
namespace {

namespace fs = std::filesystem;
using boomgov::testing::read;

class OutputDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("boomgov_output_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> entries(const fs::path& d) const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  fs::path dir_;
};

TEST_F(OutputDirectory, ReadsRegularFilesOnlyWithinTheCap) {
  std::string text, error;
  std::ofstream(dir_ / "a.txt") << "hello";
  ASSERT_TRUE(read_regular_file((dir_ / "a.txt").string(), "site file", 5, text, error)) << error;
  EXPECT_EQ(text, "hello");
  EXPECT_FALSE(read_regular_file((dir_ / "a.txt").string(), "site file", 4, text, error));
  EXPECT_NE(error.find("more than the 4 bytes a site file may"), std::string::npos) << error;
  EXPECT_FALSE(read_regular_file(dir_.string(), "site file", 100, text, error));
  EXPECT_NE(error.find("is a directory, not a site file"), std::string::npos) << error;
  EXPECT_FALSE(read_regular_file("/dev/zero", "site file", 100, text, error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
  // A FIFO with no writer: refused at once (a blocking open would hang here).
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  EXPECT_FALSE(read_regular_file((dir_ / "fifo").string(), "octree file", 100, text, error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
  EXPECT_FALSE(read_regular_file((dir_ / "none").string(), "artifact", 100, text, error));
  EXPECT_NE(error.find("cannot open the artifact: No such file or directory"), std::string::npos) << error;
}

TEST_F(OutputDirectory, OneFileIsReplacedAndNoTemporaryIsLeft) {
  std::string error;
  ASSERT_TRUE(write_file_atomically((dir_ / "plot.svg").string(), "first", error)) << error;
  ASSERT_TRUE(write_file_atomically((dir_ / "plot.svg").string(), "second version", error)) << error;
  EXPECT_EQ(read(dir_ / "plot.svg"), "second version");
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"plot.svg"});
  EXPECT_EQ(fs::status(dir_ / "plot.svg").permissions() & fs::perms::group_read, fs::perms::group_read);  // not mkstemp's 0600
  // Missing directories are made; a file in the way, or a directory as the target, is an error.
  ASSERT_TRUE(write_file_atomically((dir_ / "new" / "x.svg").string(), "x", error)) << error;
  EXPECT_FALSE(write_file_atomically((dir_ / "plot.svg" / "x.svg").string(), "x", error));
  EXPECT_NE(error.find("cannot create its directory"), std::string::npos) << error;
  EXPECT_FALSE(write_file_atomically(dir_.string(), "x", error));
  EXPECT_NE(error.find("it is a directory"), std::string::npos) << error;
  EXPECT_FALSE(write_file_atomically("", "x", error));
}

// Item 4: a planted OUT.tmp symlink is never followed (the old writer opened OUT.tmp with O_TRUNC).
TEST_F(OutputDirectory, APlantedTemporaryLinkIsNotFollowed) {
  std::ofstream(dir_ / "victim") << "precious";
  fs::create_symlink(dir_ / "victim", dir_ / "a.json.tmp");
  std::string error;
  ASSERT_TRUE(write_file_atomically((dir_ / "a.json").string(), "artifact", error)) << error;
  EXPECT_EQ(read(dir_ / "victim"), "precious");
  EXPECT_EQ(read(dir_ / "a.json"), "artifact");
  EXPECT_TRUE(fs::is_symlink(dir_ / "a.json.tmp"));
}

TEST_F(OutputDirectory, AFailedFileOfLooseFilesLeavesTheOldOnesAndNoTemporaries) {
  std::ofstream(dir_ / "a.json") << "old";
  fs::create_directories(dir_ / "a.svg");  // cannot become a file
  EXPECT_THROW(write_files({{(dir_ / "a.json").string(), "new"}, {(dir_ / "a.svg").string(), "s"}}), InputError);
  EXPECT_EQ(read(dir_ / "a.json"), "old");
  EXPECT_EQ(entries(dir_), (std::vector<std::string>{"a.json", "a.svg"}));
}

TEST_F(OutputDirectory, ASetReplacesTheOldSetWholeWithAManifest) {
  const fs::path run = dir_ / "run";
  write_directory(run.string(), {{"trajectory.csv", "t1"}, {"summary.json", "s1"}, {"extra.svg", "e"}});
  write_directory(run.string(), {{"trajectory.csv", "t2"}, {"summary.json", "s2"}});
  EXPECT_EQ(entries(run), (std::vector<std::string>{"manifest.json", "summary.json", "trajectory.csv"}));  // no stale extra.svg
  EXPECT_EQ(read(run / "trajectory.csv"), "t2");
  EXPECT_EQ(manifest_mismatch(run.string(), "trajectory.csv", "t2"), "");
  EXPECT_NE(manifest_mismatch(run.string(), "trajectory.csv", "t1").find("does not match the manifest"), std::string::npos);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"run"});  // no temporary directory left
  // A directory of files boomgov did not write is refused, untouched; an empty one is used.
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "thesis.tex") << "years";
  EXPECT_THROW(write_directory((dir_ / "mine").string(), {{"summary.json", "s"}}), InputError);
  EXPECT_EQ(read(dir_ / "mine" / "thesis.tex"), "years");
  fs::create_directories(dir_ / "empty");
  write_directory((dir_ / "empty").string(), {{"summary.json", "s"}});
  EXPECT_EQ(read(dir_ / "empty" / "summary.json"), "s");
  // A trailing slash names the same directory.
  write_directory((dir_ / "slash").string() + "/", {{"summary.json", "s1"}});
  write_directory((dir_ / "slash").string() + "/", {{"summary.json", "s2"}});
  EXPECT_EQ(entries(dir_ / "slash"), (std::vector<std::string>{"manifest.json", "summary.json"}));
  EXPECT_EQ(read(dir_ / "slash" / "summary.json"), "s2");
  // A file where the directory should be.
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THROW(write_directory((dir_ / "file").string(), {{"summary.json", "s"}}), InputError);
}

// Item 5: a writer killed at any moment (here: during the delay before its rename, or after it)
// leaves the old set or the new one, each consistent with its manifest; never a mix.
TEST_F(OutputDirectory, AKilledSetWriteLeavesTheOldSetOrTheNew) {
  const fs::path run = dir_ / "run";
  const std::vector<std::pair<std::string, std::string>> old_set{{"trajectory.csv", "swing 0 deg"}, {"summary.json", "violations 0"}};
  const std::vector<std::pair<std::string, std::string>> new_set{{"trajectory.csv", "swing 28 deg"}, {"summary.json", "violations 1"}};
  std::set<std::string> seen;
  for (int attempt = 0; attempt < 6; ++attempt) {
    fs::remove_all(run);
    write_directory(run.string(), old_set);
    ::setenv("BOOMGOV_TEST_WRITE_DELAY_MS", "150", 1);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      std::string error;
      write_directory_atomically(run.string(), new_set, error);
      ::_exit(0);
    }
    ::unsetenv("BOOMGOV_TEST_WRITE_DELAY_MS");
    ::usleep(static_cast<useconds_t>(60000 * attempt));  // 0 .. 300 ms: before and after the rename
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::string trajectory = read(run / "trajectory.csv"), summary = read(run / "summary.json");
    EXPECT_EQ(manifest_mismatch(run.string(), "trajectory.csv", trajectory), "");
    EXPECT_EQ(manifest_mismatch(run.string(), "summary.json", summary), "");
    const bool old_one = trajectory == "swing 0 deg" && summary == "violations 0";
    const bool new_one = trajectory == "swing 28 deg" && summary == "violations 1";
    EXPECT_TRUE(old_one || new_one) << trajectory << " / " << summary;
    seen.insert(old_one ? "old" : "new");
  }
  EXPECT_EQ(seen.size(), 2u);  // both outcomes happened: the kill fell before and after the rename
}

// A single file killed in the middle of a long write: the old content or the whole new one.
TEST_F(OutputDirectory, AKilledWriteLeavesTheOldContentOrTheNewOneNeverAHalfFile) {
  const std::string old_content = "old artifact\n";
  const std::string new_content(std::size_t{64} << 20, 'x');  // long enough to be killed inside
  for (int attempt = 0; attempt < 5; ++attempt) {
    std::ofstream(dir_ / "artifact.json", std::ios::trunc) << old_content;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      write_files({{(dir_ / "artifact.json").string(), new_content}});
      ::_exit(0);
    }
    ::usleep(static_cast<useconds_t>(2000 + 4000 * attempt));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    const std::uintmax_t size = fs::file_size(dir_ / "artifact.json");
    EXPECT_TRUE(size == old_content.size() || size == new_content.size()) << size;
    if (size == old_content.size()) {
      EXPECT_EQ(read(dir_ / "artifact.json"), old_content);
    }
  }
}

// Item 4: two real boomgov processes compiling two sites to one output. The old fixed OUT.tmp
// gave a final artifact half of one site and half of the other.
TEST_F(OutputDirectory, TwoConcurrentCompilesLeaveOneWholeArtifact) {
  const std::string sites = std::string(BOOMGOV_SOURCE_DIR) + "/sites/";
  const fs::path out = dir_ / "a.json";
  for (int round = 0; round < 3; ++round) {
    const std::string a = std::string(BOOMGOV_CLI) + " compile -q " + sites + "mason_wall.yaml -o " + out.string() + " >/dev/null 2>&1";
    const std::string b = std::string(BOOMGOV_CLI) + " compile -q " + sites + "yard_behind.yaml -o " + out.string() + " >/dev/null 2>&1";
    FILE* pa = ::popen(a.c_str(), "r");
    FILE* pb = ::popen(b.c_str(), "r");
    ASSERT_TRUE(pa && pb);
    EXPECT_EQ(::pclose(pa), 0);
    EXPECT_EQ(::pclose(pb), 0);
    Artifact artifact;
    std::string error;
    EXPECT_TRUE(load_artifact(out.string(), artifact, error)) << error;
    EXPECT_TRUE(artifact.site_name == "mason_wall" || artifact.site_name == "yard_behind") << artifact.site_name;
  }
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"a.json"});
}

// Item 5 with real processes: two runs (governed and not) into one directory.
TEST_F(OutputDirectory, TwoConcurrentRunsLeaveOneWholeSet) {
  const std::string site = std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml";
  const fs::path run = dir_ / "run";
  const std::string a = std::string(BOOMGOV_CLI) + " run " + site + " --governor erg -o " + run.string() + " >/dev/null 2>&1";
  const std::string b = std::string(BOOMGOV_CLI) + " run " + site + " --governor none -o " + run.string() + " >/dev/null 2>&1";
  FILE* pa = ::popen(a.c_str(), "r");
  FILE* pb = ::popen(b.c_str(), "r");
  ASSERT_TRUE(pa && pb);
  EXPECT_EQ(::pclose(pa), 0);
  const int ungoverned = ::pclose(pb);  // breaks the swing limit: exit 3, the set written all the same
  EXPECT_TRUE(WIFEXITED(ungoverned) && WEXITSTATUS(ungoverned) == 3) << ungoverned;
  for (const char* name : {"trajectory.csv", "summary.json", "report.html", "joint_space.svg"})
    EXPECT_EQ(manifest_mismatch(run.string(), name, read(run / name)), "") << name;
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"run"});
}

}  // namespace
}  // namespace boomgov::cli
