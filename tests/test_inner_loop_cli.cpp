// Where the inner loop is not certified stable the governor does not go (docs/erg.md, "Certified
// pitch range"), as a user meets it: the two maneuvers of issue 11 that broke the swing limit by
// up to 43 deg now run clean and replay clean in `boomgov verify`; a slow control period, a start
// the governor refuses, a start beyond the pendulum's domain and two references at one time are
// refused at compile time with one line; `boomgov run` exits 3 on a broken limit, 4 on a failed plant.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <vector>

#include "boomgov/simulation/compiled_site.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using boomgov::testing::boomgov;
using boomgov::testing::read;
using boomgov::testing::Result;

class InnerLoopCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("boomgov_inner_loop_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    paper_ = read(fs::path(BOOMGOV_SOURCE_DIR) / "sites/mason_wall.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The paper's site with its text edited: `from` must occur in it.
  fs::path site(const std::string& from, const std::string& to) {
    std::string text = paper_;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path p = dir_ / "site.yaml";
    std::ofstream(p) << text;
    return p;
  }
  fs::path scenario(const std::string& body) {
    return site(paper_.substr(paper_.find("  - name: paper")), "  - name: case\n" + body);
  }
  // Compiled, governed and replayed: exit 0 from run (no violation, the plant in its domain)
  // and from verify (no intrusion into the real boxes); returns the summary.
  std::string expect_clean(const fs::path& s, const std::string& governor) {
    const fs::path out = dir_ / governor;
    const Result r = boomgov("run " + s.string() + " --scenario case --governor " + governor + " -o " + out.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string summary = read(out / "summary.json");
    EXPECT_NE(summary.find("\"violations\": []"), std::string::npos) << summary;
    const Result v = boomgov("verify " + (out / "trajectory.csv").string() + " --site " + s.string());
    EXPECT_EQ(v.exit_code, 0) << v.output;
    return summary;
  }
  // The paper's site with integral action and erg.k 100 (the gap side's red-team settings).
  void integral_action_at_erg_k100() {
    const std::string erg = "erg:\n  k: 30";
    paper_.replace(paper_.find(erg), erg.size(), "erg:\n  k: 100");
    paper_.replace(paper_.find("controller:"), 11, "controller:\n  integral: {enabled: true}");
  }
  static bool reached(const std::string& summary) { return summary.find("\"reached\": false") == std::string::npos; }
  void expect_refused(const fs::path& s, const std::string& field) {
    const Result r = boomgov("compile " + s.string() + " -o " + (dir_ / "a.json").string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(field), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "a.json"));
  }
  // Where a run's v (recorded at every governor step, trajectory.csv) crossed the gap around 90
  // deg, and how far the boom was then from the edge v left; a v applied inside the gap fails.
  struct Crossing {
    double t, lag;  // [s], [rad]
  };
  // A trajectory CSV's rows (numbers; text cells read as 0) and its columns v3 and theta3.
  struct Trajectory {
    std::vector<std::vector<double>> rows;
    std::size_t v3 = 0, theta3 = 0;
  };
  static Trajectory read_trajectory(const fs::path& csv_path) {
    std::istringstream csv(read(csv_path));
    std::string line;
    std::getline(csv, line);
    std::vector<std::string> header;
    for (std::istringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
    const auto column = [&](const std::string& name) { return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin()); };
    Trajectory out{{}, column("applied_theta3"), column("theta3")};
    EXPECT_LT(std::max(out.v3, out.theta3), header.size());
    if (std::max(out.v3, out.theta3) >= header.size()) return {};
    while (std::getline(csv, line)) {
      std::vector<double> row;
      for (std::istringstream cells(line); std::getline(cells, line, ',');) row.push_back(std::atof(line.c_str()));
      out.rows.push_back(row);
    }
    return out;
  }
  static std::vector<Crossing> gap_crossings(const fs::path& csv_path, const std::string& label) {
    const Trajectory trajectory = read_trajectory(csv_path);
    const std::vector<std::vector<double>>& rows = trajectory.rows;
    const std::size_t v3 = trajectory.v3, theta3 = trajectory.theta3;
    const double gap_lo = 89.0 * kDeg, gap_hi = 91.0 * kDeg;  // the paper crane's [89.03, 90.96] deg, rounded out
    std::vector<Crossing> out;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double v = rows[i][v3];
      EXPECT_FALSE(v > gap_lo + 0.05 * kDeg && v < gap_hi - 0.05 * kDeg) << label << ": v3 = " << v / kDeg << " deg in the gap";
      if (i == 0) continue;
      const double before = rows[i - 1][v3];
      // The step at row i saw the state of row i (a sample holds x and the v applied then).
      if ((before < 90.0 * kDeg) != (v < 90.0 * kDeg)) out.push_back({rows[i][0], std::abs(rows[i][theta3] - before)});
    }
    return out;
  }
  static constexpr double kDeg = 3.14159265358979323846 / 180.0;

  fs::path dir_;
  std::string paper_;
};

// Issue 11: from the paper's start with only its second reference, v stalled at 95.9 deg and the
// swing reached 28.4 deg against the 5 deg limit. Now the plain governor crosses 90 deg and
// stops where the navigation field balances between the wall's and the mason's images (86.9,
// -19.2 deg: the field's local minimum, docs/erg.md), with no violation; the assisted governor
// goes round and reaches it.
TEST_F(InnerLoopCli, PaperStartWithOnlyReferenceTwoRunsClean) {
  const fs::path s = scenario("    initial_state: [0, 0, 105 deg, 90 deg, 0, 0, 0, 0]\n"
                              "    references:\n      - {target: [88 deg, -58 deg], at: 0}\n    duration: 60\n");
  expect_clean(s, "erg");
  EXPECT_TRUE(reached(expect_clean(s, "assisted")));
}

// Issue 11: from 123 deg to 29.5 deg the swing reached 43 deg from t = 1.6 s.
TEST_F(InnerLoopCli, FromBeyondNinetyDegreesToAHighGoalRunsClean) {
  const fs::path s = scenario("    initial_state: [0, 0, 123 deg, 90 deg, 0, 0, 0, 0]\n"
                              "    references:\n      - {target: [29.5 deg, 90 deg], at: 0}\n    duration: 60\n");
  EXPECT_TRUE(reached(expect_clean(s, "erg")));
}

TEST_F(InnerLoopCli, SlowControlPeriodIsRefused) {
  // The governor period must be a multiple of the control period: 30 ms both, so that the
  // sampled loop's check is what refuses it (issue 11: 54-57 deg of swing, the plant lost).
  std::string text = paper_;
  text.replace(text.find("governor_period: 0.01"), 21, "governor_period: 0.03");
  paper_ = text;
  expect_refused(site("ground_z: -2.2", "ground_z: -2.2\nsimulation: {control_period: 0.03}"),
                 "simulation.control_period: 0.03 s is too long");
}

TEST_F(InnerLoopCli, FixedGainWithThePapersStartIsRefused) {
  // The paper's K is unstable at 105 deg (docs/model.md): asked for explicitly, it cannot start there.
  expect_refused(site("    input: [1, 1]\n", "    input: [1, 1]\n  gain_schedule: {enabled: false}\n"),
                 "scenarios[0].initial_state");
}

TEST_F(InnerLoopCli, StartOutsideThePendulumsDomainIsRefused) {
  expect_refused(site("[0, 0, 105 deg, 90 deg", "[1.2, 0, 105 deg, 90 deg"), "scenarios[0].initial_state");
}

TEST_F(InnerLoopCli, StartWithTooMuchSwingRateIsRefused) {
  expect_refused(site("105 deg, 90 deg, 0, 0, 0, 0]", "105 deg, 90 deg, 3, 0, 0, 0]"), "scenarios[0].initial_state");
}

TEST_F(InnerLoopCli, TwoReferencesAtOneTimeAreRefused) {
  expect_refused(site("at: 60}", "at: 0}"), "scenarios[0].references[1].at");
}

// Issue 11's red team: with an 8 kg payload (compiled for it) a slew from 47 to 99 deg crossed
// the gap at 90 deg while the boom lagged 23 deg behind v, and the loop diverged (57 deg of swing,
// the plant out of its domain). v now crosses only from rest at the gap's edge.
TEST_F(InnerLoopCli, HeavyPayloadCrossesTheGapFromRest) {
  paper_.replace(paper_.find("payload_mass: 3.5"), 17, "payload_mass: 8");
  const std::string summary = expect_clean(scenario(R"(    initial_state: [0, 0, 47 deg, 90 deg, 0, 0, 0, 0]
    references:
      - {target: [99 deg, 90 deg], at: 0}
    duration: 40
)"), "erg");
  EXPECT_NE(summary.find("\"reached\": true"), std::string::npos) << summary;
}

// Session 8's red team: where the pitch gain is weak against the load's weight (8.5 kg compiled
// exactly, or the paper's 3.5 kg with a pitch weight of 100), the nonlinear loop has a second
// rest 20-30 deg below v; the level sets let v lead the boom that far, v then held there and the
// swing grew past its limit (57 deg). The tracking bound (docs/erg.md) keeps the lag inside what
// the gain holds the load over: clean, and reached. With the pitch table and erg.k 60, 7 kg
// broke the same way.
TEST_F(InnerLoopCli, AWeakPitchGainDoesNotLetVLeadTheBoomPastWhatItHolds) {
  const std::string slew = R"(    initial_state: [0, 0, 47 deg, 90 deg, 0, 0, 0, 0]
    references:
      - {target: [99 deg, 90 deg], at: 0}
    duration: 60
)";
  const std::string paper = paper_;
  paper_.replace(paper_.find("payload_mass: 3.5"), 17, "payload_mass: 8.5");
  EXPECT_TRUE(reached(expect_clean(scenario(slew), "erg")));
  paper_ = paper;
  paper_.replace(paper_.find("state: [1e4, 1e4, 1e3,"), 22, "state: [1e4, 1e4, 100,");
  EXPECT_TRUE(reached(expect_clean(scenario(slew), "erg")));
#ifdef BOOMGOV_SANITIZED
  return;  // CI's time budget: the pitch table's compile takes about 40 s there; the Release suite runs it
#endif
  paper_ = paper;
  paper_.replace(paper_.find("payload_mass: 3.5"), 17, "payload_mass: 7");
  paper_.replace(paper_.find("  k: 30"), 7, "  k: 60");
  paper_.insert(paper_.find("scenarios:"), "compiler:\n  lyapunov: pitch_table\n\n");
  const std::string summary = expect_clean(scenario(slew), "erg");
  EXPECT_TRUE(reached(summary));
}

// Issue 15's red team: with a large erg.eta the step that applies r from inside the eta-ball
// skipped the gap rule, and v leapt across the uncertified gap around 90 deg while the boom was
// 10 deg away (eta 1 rad, 97 -> 84 deg), or from 3 deg below the gap's edge (eta 0.3, 86 -> 95).
// Every applied v (recorded at every governor step) lies outside the gap, and v crosses it only
// with the boom within 0.5 deg of the edge it leaves.
TEST_F(InnerLoopCli, ALargeEtaStillCrossesTheGapFromRest) {
  for (const auto& [eta, start, goal] : {std::tuple{"1.0", "97 deg", "84 deg"}, std::tuple{"0.3", "86 deg", "95 deg"}}) {
    std::string text = paper_;
    text.replace(text.find("eta: 1e-3"), 9, std::string("eta: ") + eta);
    text.replace(text.find("  - name: paper"), std::string::npos,
                 std::string("  - name: case\n    initial_state: [0, 0, ") + start + ", 90 deg, 0, 0, 0, 0]\n" +
                     "    references:\n      - {target: [" + goal + ", 90 deg], at: 0}\n    duration: 15\n");
    const fs::path s = dir_ / (std::string("eta_") + eta + ".yaml");
    std::ofstream(s) << text;
    const fs::path out = dir_ / (std::string("run_") + eta);
    const Result r = boomgov("run " + s.string() + " --scenario case -o " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::vector<Crossing> crossings = gap_crossings(out / "trajectory.csv", std::string("eta ") + eta);
    EXPECT_GE(crossings.size(), 1u) << "eta " << eta;
    for (const Crossing& c : crossings)
      EXPECT_LT(c.lag, 0.5 * kDeg) << "eta " << eta << ": v crossed at t = " << c.t << " s with the boom " << c.lag / kDeg << " deg from its edge";
  }
}

// With erg.margin predictive a crossing needs no rest at the gap's edge: the prediction from the
// state with the far edge held is its certificate (docs/erg.md, "Certified pitch range"). On the
// paper's scenario at erg.k 100 v crosses with the boom 8.0 deg from the edge (at 1.5 s;
// reference 1 in 13.1 s instead of 14.6 s waiting for rest); issue 11's heavy slew above (8 kg,
// 47 -> 99 deg), which diverged when v jumped with the boom 23 deg behind under the level sets,
// crosses with the boom 1.5 deg behind and stays clean: the prediction sees where a jump leads,
// and refuses one that leaves the boom across the gap at the horizon's end.
TEST_F(InnerLoopCli, WithThePredictiveMarginVCrossesTheGapWithoutWaitingForRest) {
  const std::string erg = "erg:\n  k: 30";
  paper_.replace(paper_.find(erg), erg.size(), "erg:\n  margin: predictive\n  k: 100");
  // Under the sanitizers (a prediction of 2 s per governor step, CI's time budget) the paper's
  // crossing only, the run cut short after it.
#ifdef BOOMGOV_SANITIZED
  const bool sanitized = true;
#else
  const bool sanitized = false;
#endif
  const std::string paper = paper_;
  const std::string paper_to_reference_1 = std::string(R"(    initial_state: [0, 0, 105 deg, 90 deg, 0, 0, 0, 0]
    references:
      - {target: [59 deg, -48 deg], at: 0}
    duration: )") + (sanitized ? "3" : "20") + "\n";
  const std::string heavy_slew = R"(    initial_state: [0, 0, 47 deg, 90 deg, 0, 0, 0, 0]
    references:
      - {target: [99 deg, 90 deg], at: 0}
    duration: 40
)";
  for (const bool heavy : {false, true}) {
    if (heavy && sanitized) break;
    paper_ = paper;
    if (heavy) paper_.replace(paper_.find("payload_mass: 3.5"), 17, "payload_mass: 8");
    const char* label = heavy ? "8 kg slew" : "paper";
    const std::string summary = expect_clean(scenario(heavy ? heavy_slew : paper_to_reference_1), "erg");
    if (!sanitized) {
      EXPECT_TRUE(reached(summary)) << label;
    }
    const std::vector<Crossing> crossings = gap_crossings(dir_ / "erg" / "trajectory.csv", label);
    ASSERT_EQ(crossings.size(), 1u) << label;
    // The rest rule would have waited for the boom within 0.5 deg of the edge. (The paper's jump
    // came with the boom 8.0 deg behind until the polygons' predictive term became the polygon's
    // own slack: v now runs ahead in yaw first and jumps with the boom 2.2 deg behind, 2 s sooner
    // at reference 1.)
    EXPECT_GT(crossings[0].lag, 1.0 * kDeg) << label << ": the crossing waited for rest";
  }
}

// Session 10's red team: a lift from 61 to 92.24 deg with the predictive margin at erg.k 100.
// The jump across the gap was taken with the boom 27 deg behind, and the prediction's terminal
// state, the boom still across the gap at the horizon's end, sat inside the level sets of v's
// side: the swing reached 6.4 deg after the horizon (5 deg limit). With integral action, the
// integrator carried the boom from 66 to 96 deg and back while v waited at 86 deg: 7.3 deg.
// Now a prediction must end with the boom on v's side of the gap and may not leave it once
// there (docs/erg.md, "Predictive margin"): both run clean and reach the goal.
TEST_F(InnerLoopCli, ThePredictiveMarginKeepsTheBoomOnVsSideOfTheGap) {
#ifdef BOOMGOV_SANITIZED
  GTEST_SKIP() << "two predictive runs of 10-30 s: the Release suite runs them (CI's time budget)";
#endif
  const std::string erg = "erg:\n  k: 30";
  paper_.replace(paper_.find(erg), erg.size(), "erg:\n  margin: predictive\n  k: 100");
  const std::string paper = paper_;
  for (const bool integral : {false, true}) {
    paper_ = paper;
    if (integral) paper_.replace(paper_.find("controller:"), 11, "controller:\n  integral: {enabled: true}");
    const std::string summary = expect_clean(scenario(R"(    initial_state: [0, 0, 61 deg, 180 deg, 0, 0, 0, 0]
    references:
      - {target: [92.24 deg, 184.5 deg], at: 0}
    duration: 30
)"), "erg");
    EXPECT_TRUE(reached(summary)) << (integral ? "integral action" : "") << summary;
  }
}

// Session 10: with the Lyapunov margin, integral action and erg.k 100, a lift from 61 to 92.24 deg
// brought v to the gap's edge (89.03 deg) with the boom 13 deg behind at 21 deg/s; the boom
// overshot to 97.5 deg, across the gap, where the pitch/swing coupling has the other sign, and
// the radial swing passed its limit (5.07 deg; 6.59 deg with the pitch table). The level set at
// v now stops short of the gap's middle (the gap-side term, docs/erg.md "Certified pitch
// range"): clean, reached, and the boom stays below the gap's middle while v is below the gap.
TEST_F(InnerLoopCli, TheLyapunovMarginKeepsItsLevelSetOnVsSideOfTheGap) {
  integral_action_at_erg_k100();
  const std::string paper = paper_;
  for (const bool table : {false, true}) {
#ifdef BOOMGOV_SANITIZED
    if (table) continue;  // the pitch table's compile under the sanitizers: the Release suite runs it (CI's time budget)
#endif
    paper_ = paper;
    if (table) paper_.insert(paper_.find("scenarios:"), "compiler:\n  lyapunov: pitch_table\n\n");
    const std::string summary = expect_clean(scenario(R"(    initial_state: [0, 0, 61 deg, 180 deg, 0, 0, 0, 0]
    references:
      - {target: [92.24 deg, 184.5 deg], at: 0}
    duration: 30
)"), "erg");
    EXPECT_TRUE(reached(summary)) << (table ? "pitch table " : "") << summary;
    const Trajectory trajectory = read_trajectory(dir_ / "erg" / "trajectory.csv");
    double highest = 0.0;  // the boom's pitch while v is below the gap
    for (const std::vector<double>& row : trajectory.rows)
      if (row[trajectory.v3] < 89.5 * kDeg) highest = std::max(highest, row[trajectory.theta3]);
    EXPECT_LT(highest, 90.0 * kDeg) << (table ? "pitch table: " : "design pitch: ") << highest / kDeg << " deg";  // the gap [89.03, 90.96] deg's middle
  }
}

// Session 11's red team: with compiler.stability_margin 0.005 the gap narrows to [89.51, 90.49]
// deg and its edges are barely damped; a lift down from 115 deg (integral action, erg.k 100) broke
// the swing limit before the gap side (6.54 deg). Now it is clean, and v stalls above the gap while
// the load's 1 deg swing decays too slowly for the level set at v to stay on v's side: the stall
// names the gap side as what refuses v's steps (terminal and summary.json), not "nothing".
TEST_F(InnerLoopCli, AStallHeldByTheGapSideNamesIt) {
  integral_action_at_erg_k100();
  paper_.insert(paper_.find("scenarios:"), "compiler:\n  stability_margin: 0.005\n\n");
  const fs::path s = scenario(R"(    initial_state: [0, 0, 115 deg, 180 deg, 0, 0, 0, 0]
    references:
      - {target: [61 deg, 175 deg], at: 0}
    duration: 60
)");
  const fs::path out = dir_ / "stall";
  const Result r = boomgov("run " + s.string() + " --scenario case -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;  // no violation
  EXPECT_NE(r.output.find("STALLED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("it refuses v's steps on gap side ("), std::string::npos) << r.output;
  EXPECT_NE(read(out / "summary.json").find("\"refused_by\": \"gap side ("), std::string::npos) << read(out / "summary.json");
}

// Session 13's red team: a descent from 121.7 deg to 10.5 deg, 0.5 deg above pitch_min, at erg.k
// 100 stalls at rest 4.7 deg short of it, held by pitch_min's repulsion (erg.delta). Its stall
// named as refusing v's steps the gap side, which had refused a step near 90 deg 15 s before: a
// stall names a refusal only when the step before it was held.
TEST_F(InnerLoopCli, AStallAtRestNamesNoRefusal) {
  const std::string erg = "erg:\n  k: 30";
  paper_.replace(paper_.find(erg), erg.size(), "erg:\n  k: 100");
  const fs::path s = scenario(R"(    initial_state: [0, 0, 121.67 deg, 180 deg, 0, 0, 0, 0]
    references:
      - {target: [10.5 deg, 180 deg], at: 0}
    duration: 30
)");
  const fs::path out = dir_ / "stall";
  const Result r = boomgov("run " + s.string() + " --scenario case -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("STALLED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("held by the repulsion of pitch_min"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("refuses v's steps"), std::string::npos) << r.output;
  EXPECT_NE(read(out / "summary.json").find("\"refused_by\": \"none\""), std::string::npos) << read(out / "summary.json");
}

// Session 9's red team (M4): without integral action a payload measured to 5 % leaves the boom off
// v, the gap around 90 deg widens (16-24 deg on the paper's crane declaring 0.5-1.5 x) and a lift
// across it stalls at its edge, the jump failing its check from where the boom rests; `run` blamed
// the swing constraint that set the margin. The stall now names the gap, on the terminal and in
// summary.json (the campaign's reason, from the same ExplicitReferenceGovernor::describe_gap).
TEST_F(InnerLoopCli, AStallAtTheGapsEdgeNamesTheGap) {
#ifdef BOOMGOV_SANITIZED
  GTEST_SKIP() << "a payload range's twelve load cases under the sanitizers: the Release suite runs it (CI's time budget)";
#endif
  paper_.replace(paper_.find("  payload_mass: 3.5\n"), 20, "  payload_mass: 3.5\n  payload_range: [1.75, 5.25]\n  payload_accuracy: 0.05\n");
  const fs::path s = scenario(R"(    initial_state: [0, 0, 70 deg, 180 deg, 0, 0, 0, 0]
    references:
      - {target: [105 deg, 180 deg], at: 0}
    duration: 30
)");
  const fs::path out = dir_ / "stall";
  const Result r = boomgov("run " + s.string() + " --scenario case --payload 4.5 -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("STALLED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("held by the gap crossing ("), std::string::npos) << r.output;
  EXPECT_NE(read(out / "summary.json").find("\"held_by\": \"gap crossing ("), std::string::npos) << read(out / "summary.json");
}

TEST_F(InnerLoopCli, RunExitsThreeOnABrokenLimitAndFourOnAFailedPlant) {
  const fs::path s = site("name: mason_wall", "name: mason_wall");
  const Result none = boomgov("run " + s.string() + " --governor none -o " + (dir_ / "none").string());
  EXPECT_EQ(none.exit_code, 3) << none.output;
  EXPECT_NE(none.output.find("violation"), std::string::npos) << none.output;
  // An artifact at a 100 ms control period, written by the library (the compiler refuses that
  // period): the ungoverned loop diverges and the plant leaves the pendulum's domain.
  const Result c = boomgov("compile " + s.string() + " -o " + (dir_ / "a.json").string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  boomgov::CompiledSite compiled;
  std::string error;
  ASSERT_TRUE(boomgov::load_compiled_site((dir_ / "a.json").string(), compiled, error)) << error;
  compiled.artifact.timing.control_every = 100;
  compiled.artifact.timing.governor_every = 100;  // erg.governor_period is written from it
  std::ofstream(dir_ / "b.json") << boomgov::serialize_compiled_site(compiled);
  // Beside its site such an edit is refused (the site says 1 ms); run unchecked, without it.
  const Result edited = boomgov("run " + (dir_ / "b.json").string() + " --governor none -o " + (dir_ / "edited").string());
  EXPECT_EQ(edited.exit_code, 2) << edited.output;
  EXPECT_NE(edited.output.find("simulation.control_every: 100 here, 1 in its site"), std::string::npos) << edited.output;
  fs::rename(s, dir_ / "moved.yaml");
  const Result failed =
      boomgov("run " + (dir_ / "b.json").string() + " --allow-missing-site --governor none -o " + (dir_ / "failed").string());
  EXPECT_EQ(failed.exit_code, 4) << failed.output;
  EXPECT_NE(failed.output.find("domain"), std::string::npos) << failed.output;
}

}  // namespace
