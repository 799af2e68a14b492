// The payload as a runtime input (docs/erg.md, "Payload"; docs/compiler.md, "Load cases"): the
// site's declared range, the compiled load cases and their certificate, the governor's per-lift
// payload and its refusals (API and CLI), and the steady pitch a measured payload removes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "boomgov/campaign/campaign.hpp"
#include "boomgov/compiler/load_cases.hpp"
#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/report/run_report.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/units.hpp"
#include "cli_runner.hpp"
#include "payload_site.hpp"

namespace boomgov {
namespace {

namespace fs = std::filesystem;
using testing::kPayloadAccuracy;
using testing::kPayloadHi;
using testing::kPayloadLo;

const Artifact& payload_artifact() { return testing::payload_paper_site().artifact; }

std::string site_text() { return testing::read(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml"); }

std::string with_crane_fields(const std::string& fields, bool second_reference_moved = false) {
  std::string text = site_text();
  if (second_reference_moved) {  // as payload_site.hpp does
    const std::string reference = "target: [88 deg, -58 deg]";
    text.replace(text.find(reference), reference.size(), "target: [76 deg, -66 deg]");
  }
  const std::string anchor = "  payload_mass: 3.5\n";
  text.replace(text.find(anchor), anchor.size(), anchor + fields);
  // The paper's Lyapunov scheme, as payload_site.hpp says why (these sites compile per run).
  text.insert(text.find("scenarios:"), "compiler:\n  lyapunov: design_pitch\n");
  return text;
}

void expect_refused(const std::string& yaml, const std::string& field, const std::string& problem) {
  try {
    parse_site(yaml, "s.yaml");
    ADD_FAILURE() << "accepted; expected " << field;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(Payload, SiteFieldsAreReadAndCheckedOneLineEach) {
  const Site plain = parse_site(site_text(), "s.yaml");
  EXPECT_FALSE(plain.payload.declared);
  EXPECT_EQ(plain.payload.lo, 3.5);
  EXPECT_EQ(plain.payload.hi, 3.5);
  EXPECT_EQ(plain.payload.accuracy, 0.0);
  const Site ranged = parse_site(with_crane_fields("  payload_range: [2, 5]\n"), "s.yaml");
  EXPECT_TRUE(ranged.payload.declared);
  EXPECT_EQ(ranged.payload.lo, 2.0);
  EXPECT_EQ(ranged.payload.hi, 5.0);
  EXPECT_EQ(ranged.payload.accuracy, 0.05);  // the default with a range
  EXPECT_EQ(parse_site(with_crane_fields("  payload_range: [2, 5]\n  payload_accuracy: 0.02\n"), "s.yaml").payload.accuracy, 0.02);
  expect_refused(with_crane_fields("  payload_range: [4, 5]\n"), "crane.payload_range", "must contain crane.payload_mass");
  expect_refused(with_crane_fields("  payload_range: [5, 2]\n"), "crane.payload_range", "0 < lo <= hi");
  expect_refused(with_crane_fields("  payload_range: [0, 5]\n"), "crane.payload_range", "0 < lo <= hi");
  expect_refused(with_crane_fields("  payload_accuracy: 0.7\n"), "crane.payload_accuracy", "must lie in [0, 0.5]");
  expect_refused(with_crane_fields("  payload_accuracy: -0.1\n"), "crane.payload_accuracy", "must not be negative");
}

// The cases adjoin and cover the range, and each case's gain is certified where the artifact
// says for every true payload its measurements stand for: checked here at the true payloads'
// ends and middle, on a grid of each certified interval, independently of how the compiler
// sampled them.
TEST(Payload, LoadCasesCoverTheRangeAndHoldForEveryTruePayload) {
  const Artifact& a = payload_artifact();
  ASSERT_GE(a.load_cases.size(), 2u);
  EXPECT_EQ(a.payload_accuracy, kPayloadAccuracy);
  EXPECT_EQ(a.payload_range()[0], kPayloadLo);
  EXPECT_EQ(a.payload_range()[1], kPayloadHi);
  const double period = a.timing.control_period();
  for (std::size_t k = 0; k < a.load_cases.size(); ++k) {
    const LoadCase& c = a.load_cases[k];
    EXPECT_EQ(&a.load_case(0.5 * (c.payload[0] + c.payload[1])), &c);
    EXPECT_EQ(a.controller(c.payload[1]).gain, c.gain);  // a cell serves its upper end
    if (k > 0) {
      EXPECT_EQ(c.payload[0], a.load_cases[k - 1].payload[1]);
    }
    EXPECT_LT(c.payload[0], c.payload[1]);
    EXPECT_FALSE(c.gain_schedule.empty());  // the paper's range reaches past 90 deg
    ASSERT_FALSE(c.certified_pitch.empty());
    for (const double measured : {c.payload[0], 0.5 * (c.payload[0] + c.payload[1]), c.payload[1]})
      for (const double e : {-kPayloadAccuracy, -0.3 * kPayloadAccuracy, 0.0, 0.7 * kPayloadAccuracy, kPayloadAccuracy}) {
        // The case's own gain (a measurement on a cell's boundary is served by the cell below,
        // which is certified for it too).
        LoopPlant loop{a.controller(measured), measured / (1.0 + e)};
        loop.controller.gain = c.gain;
        loop.controller.schedule = c.gain_schedule;
        for (const auto& [lo, hi] : c.certified_pitch)
          for (int i = 0; i <= 40; ++i) {
            const double pitch = lo + (hi - lo) * i / 40;
            EXPECT_GE(continuous_decay_rate(loop, pitch), a.stability_margin)
                << "case " << k << ", measured " << measured << " kg, error " << e << ", at " << pitch / kDeg << " deg";
            EXPECT_GE(sampled_decay_rate(loop, pitch, period), a.stability_margin)
                << "case " << k << ", measured " << measured << " kg, error " << e << ", at " << pitch / kDeg << " deg";
          }
      }
  }
  // The compiler's samples of a cell: measurements at most 10 % apart, errors 2.5 %, ends included.
  const std::vector<Measurement> pairs = measurements(1.0, 1.1, 0.05);
  double lightest = 1e9, heaviest = 0.0;
  for (const Measurement& m : pairs) {
    EXPECT_GE(m.measured, 1.0);
    EXPECT_LE(m.measured, 1.1);
    EXPECT_LE(std::abs(m.measured / m.truth - 1.0), 0.05 + 1e-12);
    lightest = std::min(lightest, m.truth), heaviest = std::max(heaviest, m.truth);
  }
  EXPECT_EQ(pairs.size(), 10u);
  EXPECT_DOUBLE_EQ(lightest, 1.0 / 1.05);
  EXPECT_DOUBLE_EQ(heaviest, 1.1 / 0.95);
}

// Where the plant rests when told the wrong payload: the weight error over the pitch stiffness.
TEST(Payload, RestingPitchBalancesTheWeightErrorAgainstThePitchGain) {
  const Artifact& a = payload_artifact();
  const Controller told = a.controller(3.5);
  const double v = 60 * kDeg;
  EXPECT_EQ(resting_pitch({told, 3.5}, v), v);
  const double sag = resting_pitch({told, 3.5 * 1.05}, v) - v, lift = resting_pitch({told, 3.5 * 0.95}, v) - v;
  EXPECT_GT(sag, 0.5 * kDeg);  // heavier than told: the boom sinks (theta3 grows)
  EXPECT_LT(lift, -0.5 * kDeg);
  // The static balance, to first order: delta m g L sin v / (K_pitch - G cos v), G sin v the
  // true weight's moment.
  CraneModel heavy = told.model;
  heavy.parameters.payload_mass = 3.5 * 1.05;
  const double k = told.gain_at(v)(0, 2), moment = -equilibrium_input(heavy, v)(0) / std::sin(v);
  const double expected = 0.05 * 3.5 * a.crane.gravity * a.crane.boom_length * std::sin(v) / (k - moment * std::cos(v));
  EXPECT_NEAR(sag, expected, 0.05 * expected);
}

TEST(Payload, GovernorRefusesAPayloadOutsideTheRangeOrAWorseAccuracy) {
  const Artifact& a = payload_artifact();
  ExplicitReferenceGovernor erg(a);
  EXPECT_EQ(erg.payload(), a.crane.payload_mass);  // until told: the nominal payload
  EXPECT_EQ(erg.set_payload(4.0, 0.05), PayloadStatus::ok);
  EXPECT_EQ(erg.controller().model.parameters.payload_mass, 4.0);
  EXPECT_EQ(erg.set_payload(kPayloadHi * 1.01, 0.05), PayloadStatus::outside_range);
  EXPECT_EQ(erg.set_payload(kPayloadLo * 0.99, 0.0), PayloadStatus::outside_range);
  EXPECT_EQ(erg.set_payload(4.5, 0.06), PayloadStatus::accuracy_worse);
  EXPECT_EQ(erg.set_payload(std::nan(""), 0.05), PayloadStatus::invalid);
  EXPECT_EQ(erg.set_payload(-1.0, 0.05), PayloadStatus::invalid);
  EXPECT_EQ(erg.set_payload(4.5, std::nan("")), PayloadStatus::invalid);
  EXPECT_EQ(erg.payload(), 4.0);  // each refusal kept the payload it had
  EXPECT_EQ(erg.controller().model.parameters.payload_mass, 4.0);
  EXPECT_EQ(erg.set_payload(kPayloadHi, 0.0), PayloadStatus::ok);  // the range's ends are inside
  EXPECT_EQ(erg.set_payload(kPayloadLo, 0.05), PayloadStatus::ok);
  EXPECT_EQ(a.payload_problem(6.0, 0.05), "payload 6 kg lies outside the range 1.75 .. 5.25 kg this artifact was compiled for (crane.payload_range)");
  EXPECT_EQ(a.payload_problem(4.0, 0.1), "payload accuracy 10 % is worse than the 5 % this artifact was certified for (crane.payload_accuracy)");
  EXPECT_EQ(a.payload_problem(4.0, 0.05), "");
}

// Held at 60 deg with a payload 1.3 x the nominal one: told the payload, the inner loop's u_eq
// holds the boom on v; told nothing (the nominal payload), the boom sags several degrees.
double steady_pitch_offset(double plant_payload, double told) {
  const Artifact& a = payload_artifact();
  ExplicitReferenceGovernor erg(a);
  EXPECT_EQ(erg.set_payload(told, 0.0), PayloadStatus::ok);
  Scenario hold;
  hold.name = "hold";
  const Vector2 v(60 * kDeg, 0.0);
  hold.initial_state = equilibrium_state(v);
  hold.references = {{v, ReferenceTrigger::at_time, 0.0}};
  hold.duration = 30.0;
  CraneModel plant{a.crane, PlantModel::exact};
  plant.parameters.payload_mass = plant_payload;
  const SimulationResult r = simulate(plant, erg.controller(), hold, a.limits, testing::payload_paper_site().simulation, &erg);
  EXPECT_FALSE(r.plant_failed);
  const TrajectorySample& last = r.samples.back();
  return last.x(2) - last.applied(0);
}

TEST(Payload, AHeavyPayloadMeasuredExactlyLeavesNoSteadyPitchOffset) {
  const double heavy = 1.3 * 3.5;
  const double told = steady_pitch_offset(heavy, heavy), untold = steady_pitch_offset(heavy, 3.5);
  std::printf("steady pitch offset with 1.3 x payload: %.4f deg measured, %.2f deg at the nominal payload\n", told / kDeg, untold / kDeg);
  EXPECT_LT(std::abs(told), 0.01 * kDeg);
  EXPECT_GT(std::abs(untold), 2.0 * kDeg);
}

// The governor weighs the payload at rest from the pitch torque the loop commands: to 0.1 % of
// the plant's payload whatever it was told (every reading of the run to 0.5 %), with or without
// integral action, both sides of 90 deg (docs/erg.md, "The payload weighed at rest"). It reads
// nothing before the crane has been still for a second, nor near a vertical boom.
const CompiledSite& payload_integral_site() {
  static const CompiledSite compiled = [] {
    Site site = testing::payload_paper_site_description();
    site.controller.weights.integral = kDefaultIntegralWeights;
    CompileReport report;
    return compile_site(site, report);
  }();
  return compiled;
}

SimulationResult weighed_hold(const CompiledSite& site, double plant_payload, double told, double pitch_deg, double seconds = 20.0) {
  const Artifact& a = site.artifact;
  ExplicitReferenceGovernor erg(a);
  EXPECT_EQ(erg.set_payload(told, 0.0), PayloadStatus::ok);
  const Vector2 v(pitch_deg * kDeg, 0.3);
  const Scenario hold{"hold", equilibrium_state(v), {{v, ReferenceTrigger::at_time, 0.0}}, seconds};
  CraneModel plant{a.crane, PlantModel::exact};
  plant.parameters.payload_mass = plant_payload;
  return simulate(plant, erg.controller(), hold, a.limits, site.simulation, &erg);
}

TEST(Payload, TheGovernorWeighsThePayloadAtRest) {
  int weighed = 0;
  for (const CompiledSite* site : {&testing::payload_paper_site(), &payload_integral_site()}) {
    for (const double pitch : {20.0, 60.0, 110.0}) {
      for (const double truth : {3.0, 3.43, 3.5, 4.0}) {
        const SimulationResult r = weighed_hold(*site, truth, 3.5, pitch);
        ASSERT_FALSE(r.plant_failed) << r.failure;
        std::printf("%s, %.0f deg: carrying %.2f kg, told 3.5 kg: weighed %.4f kg (%.4f .. %.4f over the run)\n",
                    site->artifact.integral.enabled ? "integral action" : "proportional", pitch, truth, r.payload_at_rest,
                    r.payload_at_rest_min, r.payload_at_rest_max);
        // A proportional loop 14 % lighter than told at 110 deg drifts to 90 deg for the whole run
        // (at 1 deg/s): never still, never weighed.
        if (!site->artifact.integral.enabled && pitch == 110.0 && truth == 3.0) {
          EXPECT_TRUE(std::isnan(r.payload_at_rest));
          continue;
        }
        ++weighed;
        EXPECT_NEAR(r.payload_at_rest, truth, 0.001 * truth) << pitch;
        EXPECT_NEAR(r.payload_at_rest_min, truth, 0.005 * truth) << pitch;
        EXPECT_NEAR(r.payload_at_rest_max, truth, 0.005 * truth) << pitch;
      }
    }
  }
  EXPECT_EQ(weighed, 23);
  // Not before a second at rest: the start is at rest, but not yet holding the payload.
  EXPECT_TRUE(std::isnan(weighed_hold(testing::payload_paper_site(), 4.0, 3.5, 60.0, 0.5).payload_at_rest));
  // Not where the load's lever is under 5 cm (the boom within about 2 deg of vertical).
  EXPECT_TRUE(std::isnan(weighed_hold(testing::payload_paper_site(), 3.5, 3.5, 89.5).payload_at_rest));
}

// A run whose plant carries another payload than the runtime was told says so: the weighing at
// rest lies outside what the told payload and its accuracy stand for (summary.json `payload`,
// the run table's WARNING).
TEST(Payload, AWrongPayloadInputIsReported) {
  const SimulationResult heavier = weighed_hold(testing::payload_paper_site(), 4.0, 3.5, 60.0);
  report::RunDescription run;
  run.payload = 3.5;
  EXPECT_FALSE(report::payload_consistent(run, heavier));
  const std::string table = report::terminal_table(run, heavier);
  EXPECT_NE(table.find("WARNING: the boom's torque at rest held 4.00"), std::string::npos) << table;
  EXPECT_NE(table.find(" kg, 14.3 % from the payload the runtime was told, beyond its accuracy"), std::string::npos) << table;
  EXPECT_EQ(nlohmann::json::parse(report::summary_json(run, heavier))["payload"]["consistent"], false);
  run.payload_accuracy = 0.15;  // 3.5 kg to 15 % stands for 3.04 .. 4.12 kg
  EXPECT_TRUE(report::payload_consistent(run, heavier));
  run.payload_accuracy = 0.0;
  const SimulationResult told = weighed_hold(testing::payload_paper_site(), 3.5, 3.5, 60.0);
  EXPECT_TRUE(report::payload_consistent(run, told));
  EXPECT_EQ(report::terminal_table(run, told).find("WARNING"), std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(report::summary_json(run, told));
  EXPECT_NEAR(summary["payload"]["at_rest"].get<double>(), 3.5, 1e-9);
  EXPECT_EQ(summary["payload"]["consistent"], true);
}

TEST(Payload, RunRefusesAPayloadOutsideTheRangeInOneLine) {
  const fs::path dir = fs::temp_directory_path() / ("boomgov_payload_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "ranged.yaml") << with_crane_fields("  payload_range: [1.75, 5.25]\n", true);
  // Compiled once (12 load cases: a minute under the sanitizers for each `run` of the site file).
  const fs::path site = dir / "ranged.json";
  const testing::Result compiled = testing::boomgov("compile '" + (dir / "ranged.yaml").string() + "' -o '" + site.string() + "' -q");
  ASSERT_EQ(compiled.exit_code, 0) << compiled.output;
  auto refused = [&](const std::string& args, const std::string& line) {
    const testing::Result r = testing::boomgov("run '" + site.string() + "' " + args + " -o '" + (dir / "out").string() + "'");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(line), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << "a refused run wrote its directory";
  };
  refused("--payload 9", "ranged.json: --payload: payload 9 kg lies outside the range 1.75 .. 5.25 kg this artifact was compiled for (crane.payload_range)");
  refused("--payload 4 --payload-accuracy 8",
          "--payload-accuracy: payload accuracy 8 % is worse than the 5 % this artifact was certified for (crane.payload_accuracy)");
  // The paper's site declares no range: its nominal payload only.
  const testing::Result paper =
      testing::boomgov("run '" + std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml' --payload 3.6 -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(paper.exit_code, 2) << paper.output;
  EXPECT_NE(paper.output.find("--payload: payload 3.6 kg lies outside the range 3.5 .. 3.5 kg"), std::string::npos) << paper.output;
  // Inside the range, measured to the compiled accuracy: the paper's scenario with a 4.5 kg load.
  const testing::Result ok = testing::boomgov("run '" + site.string() + "' --payload 4.5 --payload-accuracy 5 -o '" + (dir / "ok").string() + "'");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  fs::remove_all(dir);
}

// A scenario's payload: the load lifted, inside the range (else refused at compile time), kept
// through the artifact file.
TEST(Payload, AScenarioPayloadIsCheckedAndKept) {
  const std::string ranged = with_crane_fields("  payload_range: [1.75, 5.25]\n", true);
  const std::string anchor = "    duration: 120";
  auto with_payload = [&](const std::string& kg) {
    std::string text = ranged;
    text.replace(text.find(anchor), anchor.size(), anchor + "\n    payload: " + kg);
    return text;
  };
  CompileReport report;
  try {
    compile_site(parse_site(with_payload("9"), "s.yaml"), report);
    ADD_FAILURE() << "a scenario payload outside the range compiled";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml: scenarios[0].payload: 9 kg lies outside crane.payload_range"), std::string::npos)
        << e.what();
  }
  const CompiledSite compiled = compile_site(parse_site(with_payload("4.5"), "s.yaml"), report);
  EXPECT_EQ(compiled.scenarios.at(0).payload, 4.5);
  CompiledSite parsed;
  std::string error;
  ASSERT_TRUE(parse_compiled_site(serialize_compiled_site(compiled), "a.json", parsed, error)) << error;
  EXPECT_EQ(parsed.scenarios.at(0).payload, 4.5);
}

// Sanitized builds run it smaller (docs/robustness.md, "Sanitizers").
#ifdef BOOMGOV_SANITIZED
constexpr int kSites = 2;
#else
constexpr int kSites = 4;
#endif

// Payloads drawn over 0.5 .. 1.5 x, told to the runtime as a 5 % load cell measures them, on
// random sites declaring that range, starts and goals on both sides of 90 deg: no violation.
TEST(Payload, CampaignOverHalfToOneAndAHalfTimesMeasuredToFivePercentIsSafe) {
#ifdef BOOMGOV_SANITIZED
  GTEST_SKIP() << "a statistic over seeded maneuvers, run by the Release suite (docs/robustness.md, Sanitizers)";
#endif
  campaign::CampaignSettings s;
  s.seed = 14;
  s.sites = kSites;
  s.maneuvers_per_site = 5;
  s.duration = 30.0;
  s.threads = 2;
  s.mass_scale_min = 0.5, s.mass_scale_max = 1.5;
  s.payload_accuracy = 0.05;
  s.pitch_min = 70 * kDeg, s.pitch_max = 110 * kDeg;
  const campaign::CampaignResult r = campaign::run_campaign(s);
  const campaign::CampaignTotals t = campaign::totals(r);
  EXPECT_EQ(t.maneuvers, s.sites * s.maneuvers_per_site) << campaign::campaign_table(r);
  EXPECT_EQ(t.ran, t.maneuvers) << campaign::campaign_table(r);
  EXPECT_EQ(t.with_violation, 0) << campaign::campaign_table(r);
  EXPECT_EQ(t.plant_failed, 0) << campaign::campaign_table(r);
  int below = 0, above = 0;
  double lightest = 1e9, heaviest = 0.0;
  for (const campaign::ManeuverRecord& m : r.maneuvers) {
    below += m.start_pitch < 90 * kDeg || m.goal_pitch < 90 * kDeg;
    above += m.start_pitch > 90 * kDeg || m.goal_pitch > 90 * kDeg;
    EXPECT_NEAR(m.payload, 3.5 * m.mass_scale, 1e-12);
    EXPECT_LE(std::abs(m.payload_measured / m.payload - 1.0), 0.05 + 1e-12);
    EXPECT_NE(m.payload_measured, m.payload);  // measured, not handed over exactly
    lightest = std::min(lightest, m.payload), heaviest = std::max(heaviest, m.payload);
  }
  EXPECT_GE(below, t.maneuvers / 4);
  EXPECT_GE(above, t.maneuvers / 4);
  EXPECT_LT(lightest, 0.7 * 3.5);
  EXPECT_GT(heaviest, 1.3 * 3.5);
  std::printf("%s", campaign::campaign_table(r).c_str());
}

// Robust mode (campaign --payload-unknown): no measurement; 0.9 .. 1.1 x is one measurement, the
// harmonic mean 0.99 x to +-10 %, which every lift is told; with integral action nothing breaks.
TEST(Payload, UnknownWithinTheDeclaredRangeIsSafeWithIntegralAction) {
  campaign::CampaignSettings s;
  s.seed = 15;
  s.sites = kSites / 2;
  s.maneuvers_per_site = 4;
  s.duration = 30.0;
  s.threads = 2;
  s.mass_scale_min = 0.9, s.mass_scale_max = 1.1;
  s.payload_unknown = true;
  s.integral = true;
  const PayloadRange declared = campaign::campaign_payload(s, 3.5);
  EXPECT_NEAR(declared.lo, 2.0 * 0.9 * 1.1 / 2.0 * 3.5, 1e-12);
  EXPECT_EQ(declared.lo, declared.hi);
  EXPECT_NEAR(declared.accuracy, 0.1, 1e-12);
  const campaign::CampaignResult r = campaign::run_campaign(s);
  const campaign::CampaignTotals t = campaign::totals(r);
  EXPECT_EQ(t.ran, s.sites * s.maneuvers_per_site) << campaign::campaign_table(r);
  EXPECT_EQ(t.with_violation, 0) << campaign::campaign_table(r);
  EXPECT_EQ(t.plant_failed, 0) << campaign::campaign_table(r);
  for (const campaign::ManeuverRecord& m : r.maneuvers) {
    EXPECT_NEAR(m.payload, 3.5 * m.mass_scale, 1e-12);  // the true payload is drawn as ever
    EXPECT_EQ(m.payload_measured, declared.lo);        // the runtime is told the one measurement
    EXPECT_LE(std::abs(m.payload_measured / m.payload - 1.0), 0.1 + 1e-12);
  }
  std::printf("%s", campaign::campaign_table(r).c_str());
}

}  // namespace
}  // namespace boomgov
