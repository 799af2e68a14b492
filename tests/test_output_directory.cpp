// Result files are written atomically (tools/boomgov/output_directory.hpp): a failed or killed
// write never leaves a half file, nor a partial set, under a name a later step would load.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../tools/boomgov/output_directory.hpp"

namespace boomgov::cli {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class OutputDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("boomgov_output_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(OutputDirectory, AFailedFileOfTheSetLeavesTheOldFilesAndNoTemporaries) {
  std::ofstream(dir_ / "summary.json") << "old";
  fs::create_directories(dir_ / "report.html");  // cannot become a file
  EXPECT_THROW(write_files(dir_, {{"summary.json", "new"}, {"trajectory.csv", "t"}, {"report.html", "r"}}), InputError);
  EXPECT_EQ(read(dir_ / "summary.json"), "old");
  EXPECT_FALSE(fs::exists(dir_ / "trajectory.csv"));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

TEST_F(OutputDirectory, AKilledWriteLeavesTheOldContentOrTheNewOneNeverAHalfFile) {
  const std::string old_content = "old artifact\n";
  const std::string new_content(std::size_t{64} << 20, 'x');  // long enough to be killed inside
  for (int attempt = 0; attempt < 5; ++attempt) {
    std::ofstream(dir_ / "artifact.json", std::ios::trunc) << old_content;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      write_files(dir_, {{"artifact.json", new_content}});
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

}  // namespace
}  // namespace boomgov::cli
