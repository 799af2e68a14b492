// Trust in an artifact, as a user meets it (docs/formats.md, "Trust"): the artifact names its site
// by its canonical path, so a stale one is refused from any directory; a site that cannot be read
// is refused unless --allow-missing-site, which the report then says; --site with another site
// names both; a scanned site written with JSON-style keys is not called stale; keygen, compile
// --sign and --trusted-key.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "boomgov/runtime/artifact.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using boomgov::testing::read;
using boomgov::testing::Result;

// `boomgov ARGUMENTS` run from `directory`, as `cd D && boomgov ...` in a shell.
Result boomgov_in(const fs::path& directory, const std::string& arguments) {
  return boomgov::testing::boomgov_in(directory.string(), arguments);
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A 2 s scenario beside the paper's, so that a run is cheap.
const char* kShortScenario = R"(
  - name: short
    initial_state: [0, 0, 105 deg, 90 deg, 0, 0, 0, 0]
    references:
      - {target: [100 deg, 90 deg], at: 0}
    duration: 2
)";

class TrustCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boomgov_trust_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "sites");
    write(dir_ / "sites/site.yaml", read(fs::path(BOOMGOV_SOURCE_DIR) / "sites/mason_wall.yaml") + kShortScenario);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Issue 12, item 1, the exact sequence: compile in D with a relative site path, raise the wall,
// run from D (refused) and from / (was: exit 0, "violations: 0"; now refused as well).
TEST_F(TrustCli, StaleArtifactIsRefusedFromAnotherDirectory) {
  ASSERT_EQ(boomgov_in(dir_, "compile sites/site.yaml -o a.json -q").exit_code, 0);
  const nlohmann::json artifact = nlohmann::json::parse(read(dir_ / "a.json"));
  EXPECT_EQ(artifact["site"]["path"], fs::canonical(dir_ / "sites/site.yaml").string());
  std::string site = read(dir_ / "sites/site.yaml");
  const std::string wall = "max: [1.20,  2.40, -1.20]";
  ASSERT_NE(site.find(wall), std::string::npos);
  site.replace(site.find(wall), wall.size(), "max: [1.20,  2.40, -0.60]");  // the wall raised by 0.6 m
  write(dir_ / "sites/site.yaml", site);
  Result r = boomgov_in(dir_, "run a.json -o r1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("stale artifact"), std::string::npos) << r.output;
  r = boomgov_in("/", "run " + (dir_ / "a.json").string() + " -o " + (dir_ / "r2").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("stale artifact: " + fs::canonical(dir_ / "sites/site.yaml").string()), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "r1"));
  EXPECT_FALSE(fs::exists(dir_ / "r2"));
}

// Red team (session 16): the torque site compiled, its u3 limit raised to 1000 N m in limits and
// in both u3 torque constraints alike and the artifact re-sealed (its hash recomputed, as anyone
// can): validation cannot tell it from a compiled one, the site check can (the site, unchanged,
// says 100 N m). The fresh artifact runs.
TEST_F(TrustCli, AnArtifactEditedAndResealedDisagreesWithItsSite) {
  write(dir_ / "sites/torque.yaml", read(fs::path(BOOMGOV_SOURCE_DIR) / "sites/mason_wall_torque.yaml") + kShortScenario);
  ASSERT_EQ(boomgov_in(dir_, "compile sites/torque.yaml -o a.json -q").exit_code, 0);
  Result r = boomgov_in(dir_, "run a.json --scenario short -o fresh");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  boomgov::Artifact a;
  std::string error;
  ASSERT_TRUE(boomgov::parse_artifact(read(dir_ / "a.json"), "a.json", a, error)) << error;
  a.limits.torque_max(0) = 1000.0;
  for (boomgov::TorqueConstraint& t : a.torque_constraints)
    if (t.input == 0) t.limit = 1000.0;
  // The simulator's sections as compiled (serialize_compiled_site's), the artifact's own re-written.
  const nlohmann::json original = nlohmann::json::parse(read(dir_ / "a.json"));
  nlohmann::json sections;
  sections["scenarios"] = original["scenarios"];
  for (const char* key : {"record_every", "reach_tolerance", "settle_swing", "settle_hold"})
    sections["simulation"][key] = original["simulation"][key];
  const std::string edited = boomgov::serialize_artifact(a, sections);
  boomgov::Artifact back;
  ASSERT_TRUE(boomgov::parse_artifact(edited, "b.json", back, error)) << "validation alone refuses it: " << error;
  write(dir_ / "b.json", edited);
  r = boomgov_in(dir_, "run b.json --scenario short -o edited");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("b.json: limits.torque.u3: 1000 here, 100 in its site"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "edited"));
}

// Red team: `current.yaml -> v1.yaml`, compiled, then repointed to an edited v2.yaml: stale (the
// artifact names the link, not what it pointed to).
TEST_F(TrustCli, ARepointedSiteLinkIsStale) {
  fs::rename(dir_ / "sites/site.yaml", dir_ / "sites/v1.yaml");
  std::string site = read(dir_ / "sites/v1.yaml");
  const std::string wall = "max: [1.20,  2.40, -1.20]";
  site.replace(site.find(wall), wall.size(), "max: [1.20,  2.40, -0.90]");
  write(dir_ / "sites/v2.yaml", site);
  fs::create_symlink("v1.yaml", dir_ / "sites/current.yaml");
  ASSERT_EQ(boomgov_in(dir_, "compile sites/current.yaml -o a.json -q").exit_code, 0);
  fs::remove(dir_ / "sites/current.yaml");
  fs::create_symlink("v2.yaml", dir_ / "sites/current.yaml");
  const Result r = boomgov_in("/", "run " + (dir_ / "a.json").string() + " --scenario short -o " + (dir_ / "r").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("stale artifact"), std::string::npos) << r.output;
}

TEST_F(TrustCli, MissingSiteIsRefusedUnlessAllowedAndThenReported) {
  ASSERT_EQ(boomgov_in(dir_, "compile sites/site.yaml -o a.json -q").exit_code, 0);
  fs::rename(dir_ / "sites/site.yaml", dir_ / "sites/moved.yaml");
  const std::string run = "run " + (dir_ / "a.json").string() + " --scenario short -o " + (dir_ / "r").string();
  Result r = boomgov_in("/", run);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a.json: site.path: cannot read " + (fs::canonical(dir_) / "sites/site.yaml").string()), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("--allow-missing-site"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "r"));
  r = boomgov_in("/", run + " --allow-missing-site");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("WARNING: site file"), std::string::npos) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(read(dir_ / "r/summary.json"));
  ASSERT_EQ(summary["warnings"].size(), 1u) << summary.dump();
  EXPECT_NE(summary["warnings"][0].get<std::string>().find("not checked against its site"), std::string::npos);
  // A run with its site checked records no warning.
  fs::rename(dir_ / "sites/moved.yaml", dir_ / "sites/site.yaml");
  ASSERT_EQ(boomgov_in("/", run).exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(read(dir_ / "r/summary.json"))["warnings"].empty());
}

TEST_F(TrustCli, AnotherSiteIsNamedAsSuch) {
  ASSERT_EQ(boomgov_in(dir_, "compile sites/site.yaml -o a.json -q").exit_code, 0);
  fs::copy_file(fs::path(BOOMGOV_SOURCE_DIR) / "sites/building_corner.yaml", dir_ / "other.yaml");
  Result r = boomgov_in(dir_, "run a.json --site other.yaml -o r");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a.json: site.path: the artifact comes from another site: it was compiled from " +
                          fs::canonical(dir_ / "sites/site.yaml").string() + " (site 'mason_wall'), not from other.yaml"),
            std::string::npos)
      << r.output;
  // A byte-identical copy of the right site is the same site.
  fs::copy_file(dir_ / "sites/site.yaml", dir_ / "copy.yaml");
  r = boomgov_in(dir_, "run a.json --site copy.yaml --scenario nope");
  EXPECT_NE(r.output.find("no scenario named 'nope'"), std::string::npos) << r.output;  // past the site check
  // The right site, named by another path, edited: stale, not "another site".
  std::ofstream(dir_ / "sites/site.yaml", std::ios::app) << "# edited\n";
  r = boomgov_in(dir_, "run a.json --site ./sites/../sites/site.yaml -o r");
  EXPECT_NE(r.output.find("stale artifact"), std::string::npos) << r.output;
}

// Issue 12, item 10: whether a site has a scan is decided from the parsed site, not by finding
// "scan:" in its text: a JSON-style "scan": key made a fresh artifact look stale.
TEST_F(TrustCli, ScannedSiteWithJsonStyleKeysIsNotStale) {
  std::string site = read(fs::path(BOOMGOV_SOURCE_DIR) / "sites/mason_wall_scan.yaml");
  ASSERT_NE(site.find("\nscan:"), std::string::npos);
  site.replace(site.find("\nscan:"), 6, "\n\"scan\":");
  ASSERT_EQ(site.find("scan:"), std::string::npos);
  write(dir_ / "scan.yaml", site);
  fs::copy_file(fs::path(BOOMGOV_SOURCE_DIR) / "sites/mason_wall_scan.bt", dir_ / "mason_wall_scan.bt");
  ASSERT_EQ(boomgov_in(dir_, "compile scan.yaml -o a.json -q").exit_code, 0);
  Result r = boomgov_in("/", "run " + (dir_ / "a.json").string() + " --scenario nope");
  EXPECT_NE(r.output.find("no scenario named 'nope'"), std::string::npos) << r.output;  // not "stale"
  // Its octree is still part of its content: a changed octree makes it stale.
  std::ofstream(dir_ / "mason_wall_scan.bt", std::ios::app) << '\0';
  r = boomgov_in("/", "run " + (dir_ / "a.json").string() + " --scenario nope");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.find("no scenario named"), std::string::npos) << r.output;
}

TEST_F(TrustCli, KeygenSignAndTrustedKey) {
  Result r = boomgov_in(dir_, "keygen -o office");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  struct stat st {};
  ASSERT_EQ(::stat((dir_ / "office.key").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  r = boomgov_in(dir_, "keygen -o office");  // keys are never replaced
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("office.key: cannot create the key file: File exists"), std::string::npos) << r.output;
  ASSERT_EQ(boomgov_in(dir_, "keygen -o intruder").exit_code, 0);

  ASSERT_EQ(boomgov_in(dir_, "compile sites/site.yaml -o signed.json -q --sign office.key").exit_code, 0);
  ASSERT_EQ(boomgov_in(dir_, "compile sites/site.yaml -o plain.json -q").exit_code, 0);
  r = boomgov_in(dir_, "run signed.json --trusted-key office.pub --scenario short -o r");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = boomgov_in(dir_, "run plain.json --trusted-key office.pub --scenario short -o r2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("plain.json: signature: missing"), std::string::npos) << r.output;
  r = boomgov_in(dir_, "run signed.json --trusted-key intruder.pub --scenario short -o r2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("signed.json: signature: made with key"), std::string::npos) << r.output;
  r = boomgov_in(dir_, "run signed.json --trusted-key office.key --scenario short -o r2");  // the wrong half
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("office.key: not a boomgov-ed25519-public key file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "r2"));
  // Re-signing with the intruder's key is what an attacker without the office key can do.
  ASSERT_EQ(boomgov_in(dir_, "compile sites/site.yaml -o forged.json -q --sign intruder.key").exit_code, 0);
  EXPECT_EQ(boomgov_in(dir_, "run forged.json --trusted-key office.pub --scenario short -o r2").exit_code, 2);
  r = boomgov_in(dir_, "compile sites/site.yaml -o x.json --sign office.pub");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("office.pub: not a boomgov-ed25519-secret key file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.json"));
}

}  // namespace
