// Campaigns beyond one process (docs/robustness.md "Sharded and MPI campaigns"): one seed gives
// the same maneuvers whether it runs whole, on 2 threads, as 3 shards merged, or over 3 MPI
// ranks; the merge refuses shards that are not one campaign; the confidence bound is the exact
// binomial one.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "boomgov/campaign/campaign_shards.hpp"
#include "boomgov/campaign/confidence.hpp"
#include "cli_runner.hpp"

namespace boomgov::campaign {
namespace {

namespace fs = std::filesystem;
using testing::boomgov;
using testing::read;
using testing::Result;

// Sanitized builds run the campaigns with 3 sites, one per shard, and 8 s lifts (docs/robustness.md,
// "Sanitizers"): what is compared, rows whatever the split, does not depend on either.
#ifdef BOOMGOV_SANITIZED
constexpr int kSites = 3, kCliSites = 3, kDuration = 8;
#else
constexpr int kSites = 5, kCliSites = 4, kDuration = 15;
#endif

CampaignSettings small_campaign() {
  CampaignSettings s;
  s.seed = 11;
  s.sites = kSites;
  s.maneuvers_per_site = 2;
  s.duration = kDuration;
  s.wind = 0.3;
  s.gust = 0.1;
  s.threads = 1;
  return s;
}

// summary.json without the wall-clock time, which no two runs share.
nlohmann::json figures(const CampaignResult& r) {
  nlohmann::json j = nlohmann::json::parse(campaign_json(r));
  j.erase("seconds");
  return j;
}

// A shard file's text read back; a refusal fails the test.
CampaignResult parsed(const std::string& text) {
  CampaignResult r;
  std::string error;
  EXPECT_TRUE(parse_shard_json(text, "shard.json", r, error)) << error;
  return r;
}

// The merge of shards that make one campaign; a refusal fails the test.
CampaignResult merged_of(const std::vector<CampaignResult>& shards) {
  CampaignResult r;
  std::string error;
  EXPECT_TRUE(merge_shards(shards, r, error)) << error;
  return r;
}

// Why the merge refuses the shards ("" when it takes them); the result is left as it was.
std::string merge_refusal(const std::vector<CampaignResult>& shards) {
  CampaignResult r;
  r.sites_compiled = -7;
  std::string error;
  if (merge_shards(shards, r, error)) return "";
  EXPECT_EQ(r.sites_compiled, -7) << "a refused merge wrote its result";
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  return error.empty() ? "(refused without a message)" : error;
}

TEST(CampaignShards, OneShardThreeShardsMergedAndTwoThreadsGiveTheSameManeuvers) {
  const CampaignSettings whole = small_campaign();
  const CampaignResult one = run_campaign(whole);
  ASSERT_GT(one.maneuvers.size(), 4u);

  CampaignSettings threaded = whole;
  threaded.threads = 2;
  EXPECT_EQ(campaign_csv(run_campaign(threaded)), campaign_csv(one));

  std::vector<CampaignResult> shards;
  for (int k : {2, 0, 1}) {  // any order
    CampaignSettings s = whole;
    s.shard_index = k;
    s.shard_count = 3;
    const CampaignResult shard = run_campaign(s);
    for (const ManeuverRecord& m : shard.maneuvers) EXPECT_EQ(m.site % 3, k);
    shards.push_back(parsed(shard_json(shard)));  // through the file format
  }
  const CampaignResult merged = merged_of(shards);
  EXPECT_EQ(campaign_csv(merged), campaign_csv(one));
  EXPECT_EQ(figures(merged), figures(one));
  EXPECT_EQ(campaign_table(merged).substr(campaign_table(merged).find('\n')),
            campaign_table(one).substr(campaign_table(one).find('\n')));  // all but the line with the time
}

// The assisted governor plans each maneuver's path in a child process seeded from the
// maneuver's seed (campaign_assist.hpp): threads and shards give the same rows, and the shard
// file carries its fields (the planning time too, bit for bit: summary.json sums it).
TEST(CampaignShards, TheAssistedCampaignIsTheSameWholeShardedAndThreaded) {
#ifdef BOOMGOV_SANITIZED
  GTEST_SKIP() << "the same rows whatever the threads and shards: the code's logic, run by the Release suite; CampaignAssist.ReachesWhatThePlainGovernorStallsOn runs the assisted governor and CampaignShards.OneShardThreeShardsMergedAndTwoThreadsGiveTheSameManeuvers runs threads and shards under the sanitizers";
#endif
  CampaignSettings whole = small_campaign();
  whole.assisted = true;
  const CampaignResult one = run_campaign(whole);
  ASSERT_GT(one.maneuvers.size(), 4u);
  for (const ManeuverRecord& m : one.maneuvers) EXPECT_FALSE(m.assist.empty());
  CampaignSettings threaded = whole;
  threaded.threads = 2;
  EXPECT_EQ(campaign_csv(run_campaign(threaded)), campaign_csv(one));
  std::vector<CampaignResult> shards;
  for (int k : {1, 2, 0}) {
    CampaignSettings s = whole;
    s.shard_index = k;
    s.shard_count = 3;
    const CampaignResult shard = run_campaign(s);
    const CampaignResult back = parsed(shard_json(shard));
    EXPECT_EQ(shard_json(back), shard_json(shard));
    ASSERT_EQ(back.maneuvers.size(), shard.maneuvers.size());
    for (std::size_t i = 0; i < shard.maneuvers.size(); ++i) EXPECT_EQ(back.maneuvers[i].plan_seconds, shard.maneuvers[i].plan_seconds);
    shards.push_back(back);
  }
  const CampaignResult merged = merged_of(shards);
  EXPECT_EQ(campaign_csv(merged), campaign_csv(one));
  nlohmann::json a = figures(merged), b = figures(one);
  EXPECT_EQ(a["settings"]["governor"], "assisted");
  a["assist"].erase("planning_s"), b["assist"].erase("planning_s");  // wall-clock times
  EXPECT_EQ(a, b);
  // A plain shard is not a part of an assisted campaign.
  CampaignResult plain = shards.front();
  plain.settings.assisted = false;
  EXPECT_NE(merge_refusal({plain, shards[1], shards[2]}), "");
}

TEST(CampaignShards, TheShardFileIsLossless) {
  CampaignSettings s = small_campaign();
  s.sites = 2;
  s.shard_index = 1;
  s.shard_count = 2;
  const CampaignResult r = run_campaign(s);
  const std::string text = shard_json(r);
  const CampaignResult back = parsed(text);
  EXPECT_EQ(shard_json(back), text);
  ASSERT_EQ(back.maneuvers.size(), r.maneuvers.size());
  for (std::size_t i = 0; i < r.maneuvers.size(); ++i) {
    EXPECT_EQ(back.maneuvers[i].peak_swing, r.maneuvers[i].peak_swing);  // bit for bit
    EXPECT_EQ(back.maneuvers[i].seed, r.maneuvers[i].seed);
  }
  // Every field a merged campaign writes comes back, the stall's too (a stall is rare in a
  // campaign this small, so one is written in by hand): the CSV and summary of the merge.
  CampaignResult stalled = r;
  stalled.settings.shard_index = 0, stalled.settings.shard_count = 1;
  ASSERT_FALSE(stalled.maneuvers.empty());
  ManeuverRecord& m = stalled.maneuvers.front();
  m.stalled = true, m.stalled_at = 7.5, m.stalled_pitch = 1.2, m.stalled_yaw = -0.4;
  m.stalled_constraint = "polygon 3 (box0, box1)";
  m.stall_reason = "field at rest (nearest: polygon 3 (box0, box1) at 2.10 deg)";
  for (ManeuverRecord& other : stalled.maneuvers) other.negative_margin_steps = 0;
  m.negative_margin_steps = 42;  // steps outside the governor's argument (run's governor_negative_margin)
  // Rejected draws and why (rare too): summed by reason in the merge, printed in the table.
  stalled.sites_rejected = 3;
  stalled.rejections = {{"obstacles[#] (box#): contains the crane's pivot", 2}, {"no start and goal pair drawn that the governor accepts", 1}};
  const CampaignResult merged = merged_of({parsed(shard_json(stalled))});
  const CampaignResult expected = merged_of({stalled});
  EXPECT_EQ(merged.rejections, stalled.rejections);
  const nlohmann::json summary = nlohmann::json::parse(campaign_json(merged));
  EXPECT_EQ(summary["rejections"]["no start and goal pair drawn that the governor accepts"], 1);
  EXPECT_EQ(summary["rejections"]["obstacles[#] (box#): contains the crane's pivot"], 2);
  EXPECT_NE(campaign_table(merged).find("  rejected: 2 obstacles[#] (box#): contains the crane's pivot; 1 no start and goal"),
            std::string::npos)
      << campaign_table(merged);
  EXPECT_NE(campaign_csv(merged).find(m.stall_reason), std::string::npos);
  EXPECT_NE(campaign_csv(merged).find(",worst_torque_nm,negative_margin_steps\n"), std::string::npos);
  EXPECT_EQ(summary["negative_margin"]["maneuvers"], 1);
  EXPECT_EQ(summary["negative_margin"]["steps"], 42);
  EXPECT_NE(campaign_table(merged).find("  safety margin negative in 1 maneuvers (42 governor steps)"), std::string::npos)
      << campaign_table(merged);
  EXPECT_EQ(campaign_csv(merged), campaign_csv(expected));
  EXPECT_EQ(campaign_json(merged), campaign_json(expected));
  // A broken file is refused in one line naming the file and the field, the result untouched.
  CampaignResult untouched;
  untouched.sites_compiled = -7;
  std::string error;
  EXPECT_FALSE(parse_shard_json("{}", "s0/shard.json", untouched, error));
  EXPECT_EQ(error, "s0/shard.json: format: expected \"boomgov-campaign-shard/2\"");
  EXPECT_FALSE(parse_shard_json("not json", "s0/shard.json", untouched, error));
  EXPECT_EQ(error, "s0/shard.json: not JSON");
  nlohmann::json j = nlohmann::json::parse(text);
  j["maneuvers"][0].erase("peak_swing");
  EXPECT_FALSE(parse_shard_json(j.dump(), "s0/shard.json", untouched, error)) << "a row without peak_swing was accepted";
  EXPECT_EQ(error, "s0/shard.json: maneuvers[].peak_swing: missing");
  j = nlohmann::json::parse(text);
  j["format"] = 3;  // a field of another type
  EXPECT_FALSE(parse_shard_json(j.dump(), "s0/shard.json", untouched, error));
  EXPECT_EQ(error.rfind("s0/shard.json: ", 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  j = nlohmann::json::parse(shard_json(stalled));
  j["rejections"]["no start and goal pair drawn that the governor accepts"] = 2;  // 4 reasons, 3 rejected
  EXPECT_FALSE(parse_shard_json(j.dump(), "s0/shard.json", untouched, error));
  EXPECT_EQ(error, "s0/shard.json: rejections: counts 4 rejected draws, sites_rejected 3");
  EXPECT_EQ(untouched.sites_compiled, -7) << "a refused file wrote its result";
}

TEST(CampaignShards, ARejectionReasonKeepsTheCheckAndDropsTheParticulars) {
  EXPECT_EQ(rejection_reason("campaign_17.yaml: obstacles[3] (box3): inflated by the swing margin it contains the crane's pivot",
                             "campaign_17.yaml"),
            "obstacles[#] (box#): inflated by the swing margin it contains the crane's pivot");
  EXPECT_EQ(rejection_reason("s.yaml: uncertainty: the swing margin for the declared uncertainty (6.95 deg) leaves nothing of "
                             "limits.swing (5 deg), -1.5e-3 off",
                             "s.yaml"),
            "uncertainty: the swing margin for the declared uncertainty (# deg) leaves nothing of limits.swing (# deg), # off");
  EXPECT_EQ(rejection_reason("other.yaml: x", "s.yaml"), "other.yaml: x");  // another path is kept
}

TEST(CampaignShards, MergeRefusesWhatIsNotOneCampaign) {
  CampaignSettings s = small_campaign();
  s.sites = 2;
  s.maneuvers_per_site = 1;
  s.shard_count = 2;
  s.shard_index = 0;
  const CampaignResult a = run_campaign(s);
  s.shard_index = 1;
  const CampaignResult b = run_campaign(s);
  EXPECT_EQ(merge_refusal({a, b}), "");
  EXPECT_EQ(merge_refusal({a}), "shard 1 of 2 is missing");
  EXPECT_EQ(merge_refusal({a, a}), "shard 0 of 2 given twice or out of range");
  CampaignResult other = b;
  other.settings.seed = 12;
  EXPECT_EQ(merge_refusal({a, other}), "shard 1 has other settings than shard 0: not one campaign");
  other = b;
  other.settings.gust_band_lo = 0.4;  // and the band comes back from the shard file
  EXPECT_EQ(merge_refusal({a, parsed(shard_json(other))}), "shard 1 has other settings than shard 0: not one campaign");
  other = b;
  other.settings.shard_count = 3;
  EXPECT_EQ(merge_refusal({a, other}), "shard 1 is one of 3 shards, another one of 2");
  EXPECT_EQ(merge_refusal({}), "no shard to merge");
  CampaignSettings bad = s;
  bad.shard_index = 2;
  EXPECT_THROW(run_campaign(bad), std::invalid_argument);
}

// P(X <= k; n, p) by direct summation, independent of the implementation's log-space sum.
double cdf(int k, int n, double p) {
  double sum = 0.0, term = std::pow(1.0 - p, n);  // i = 0
  for (int i = 0; i <= k; ++i) {
    sum += term;
    term *= (n - i) / static_cast<double>(i + 1) * p / (1.0 - p);
  }
  return sum;
}

TEST(Confidence, ExactBinomialUpperBound) {
  // No failure: 1 - 0.05^(1/n), which the rule of three approximates by 3/n.
  EXPECT_NEAR(binomial_upper_bound(0, 10), 1.0 - std::pow(0.05, 0.1), 1e-15);
  EXPECT_NEAR(binomial_upper_bound(0, 3'000'000) * 3'000'000, 2.9957, 1e-4);
  EXPECT_LT(binomial_upper_bound(0, 100000), 3.0 / 100000);
  // Clopper-Pearson one-sided 95 % (two-sided 90 %) for 1 in 10 and 5 in 100: 0.3942, 0.1023.
  EXPECT_NEAR(binomial_upper_bound(1, 10), 0.3942, 1e-4);
  EXPECT_NEAR(binomial_upper_bound(5, 100), 0.1023, 1e-4);
  for (const auto& [k, n] : {std::pair{1, 10}, {3, 40}, {5, 100}, {20, 1000}})
    EXPECT_NEAR(cdf(k, n, binomial_upper_bound(k, n)), 0.05, 1e-9) << k << " in " << n;
  EXPECT_EQ(binomial_upper_bound(0, 0), 1.0);
  EXPECT_EQ(binomial_upper_bound(7, 7), 1.0);
  EXPECT_LT(binomial_upper_bound(1, 10, 0.9), binomial_upper_bound(1, 10, 0.99));
}

class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boomgov_shards_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

const std::string kCampaign =
    "campaign --seed 4 --sites " + std::to_string(kCliSites) + " --maneuvers-per-site 2 --duration " + std::to_string(kDuration) + " -q";

TEST_F(CampaignCli, ShardsMergedWriteTheUnshardedFiles) {
  Result whole = boomgov(kCampaign + " --threads 1 -o " + (dir_ / "whole").string());
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_NE(whole.output.find("violation rate < "), std::string::npos) << whole.output;
  EXPECT_FALSE(fs::exists(dir_ / "whole" / "shard.json"));
  std::string shards;
  for (int k = 0; k < 3; ++k) {
    const fs::path out = dir_ / ("s" + std::to_string(k));
    const Result r = boomgov(kCampaign + " --threads 1 --shard " + std::to_string(k) + "/3 -o " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "shard.json"));
    shards += " " + out.string();
  }
  const Result merged = boomgov("campaign merge" + shards + " -o " + (dir_ / "merged").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(read(dir_ / "merged" / "maneuvers.csv"), read(dir_ / "whole" / "maneuvers.csv"));
  nlohmann::json a = nlohmann::json::parse(read(dir_ / "merged" / "summary.json"));
  nlohmann::json b = nlohmann::json::parse(read(dir_ / "whole" / "summary.json"));
  a.erase("seconds"), b.erase("seconds");
  EXPECT_EQ(a, b);

  // Refused, with one line: a missing shard, a bad --shard, a directory without shard.json.
  Result r = boomgov("campaign merge " + (dir_ / "s0").string() + " " + (dir_ / "s1").string() + " -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shard 2 of 3 is missing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  r = boomgov(kCampaign + " --shard 3/3 -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--shard"), std::string::npos) << r.output;
  r = boomgov("campaign merge " + (dir_ / "whole").string() + " -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shard.json"), std::string::npos) << r.output;
}

// --governor assisted (a site of tests/test_campaign_assist.cpp, whose one maneuver the plain
// governor stalls on): the table and summary.json say how many maneuvers went along a path; any
// other governor is refused.
TEST_F(CampaignCli, TheAssistedGovernorIsAnOption) {
  const std::string site = "campaign --seed 4 --first-site 12 --sites 1 --maneuvers-per-site 1 --integral --payload-accuracy 0 --threads 1 -q";
  Result r = boomgov(site + " --governor assisted -o " + (dir_ / "assisted").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("assisted: 1 along a planned path (1 with an escape"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("planning: "), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(read(dir_ / "assisted" / "summary.json"));
  EXPECT_EQ(j["settings"]["governor"], "assisted");
  EXPECT_EQ(j["assist"]["along_path"], 1);
  EXPECT_EQ(j["reached"], 1);
  r = boomgov(site + " --governor none -o " + (dir_ / "bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--governor"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

#ifdef BOOMGOV_MPIRUN
TEST_F(CampaignCli, ThreeMpiRanksWriteTheUnshardedFiles) {
  Result whole = boomgov(kCampaign + " --threads 1 -o " + (dir_ / "whole").string());
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  // Root may run mpirun only when told so; 3 ranks on a 2-core machine need --oversubscribe.
  // Under ASan, LeakSanitizer would report OpenMPI's own allocations that live until exit.
  const std::string command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" " +
                              std::string(BOOMGOV_MPIRUN) + " --oversubscribe -n 3 " + BOOMGOV_CLI + " " + kCampaign +
                              " --threads 1 --mpi -o " + (dir_ / "mpi").string() + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  EXPECT_NE(output.find("MPI: 3 ranks"), std::string::npos) << output;
  EXPECT_EQ(read(dir_ / "mpi" / "maneuvers.csv"), read(dir_ / "whole" / "maneuvers.csv"));
  nlohmann::json a = nlohmann::json::parse(read(dir_ / "mpi" / "summary.json"));
  nlohmann::json b = nlohmann::json::parse(read(dir_ / "whole" / "summary.json"));
  a.erase("seconds"), b.erase("seconds");
  EXPECT_EQ(a, b);
}
#endif

}  // namespace
}  // namespace boomgov::campaign
