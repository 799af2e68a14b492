// Actuator limits as governor constraints (docs/erg.md, "Torque limits"): the torque-limited
// paper site runs with no torque violation at any plant step, while ungoverned it exceeds both
// limits, and a limit the governed run would break holds only with the torque constraints; the margin's ellipsoid bound implies the
// limit; the artifact round-trips and refuses a mangled torque constraint; the compiler refuses
// a target the actuator cannot hold.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/closed_loop.hpp"
#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/lyapunov_table.hpp"
#include "boomgov/runtime/torque_constraints.hpp"
#include "boomgov/report/run_report.hpp"
#include "boomgov/report/trajectory_reader.hpp"
#include "boomgov/simulation/compiled_site.hpp"
#include "boomgov/verify/verify.hpp"
#include "integral_site.hpp"

namespace boomgov {
namespace {

const std::string kSite = std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall_torque.yaml";
constexpr double kPi = 3.14159265358979323846, kHalfPi = kPi / 2.0;

const CompiledSite& torque_site() {
  static const CompiledSite compiled = [] {
    CompileReport report;
    return compile_site(load_site(kSite), report);
  }();
  return compiled;
}

// The torque-limited site with integral action in its inner loop (docs/erg.md "Integral action").
const CompiledSite& integral_torque_site() {
  static const CompiledSite compiled = [] {
    CompileReport report;
    return compile_site(testing::with_integral_action("mason_wall_torque"), report);
  }();
  return compiled;
}

SimulationResult run(const Artifact& governed_by, bool governed) {
  const CompiledSite& site = torque_site();
  const Artifact& a = site.artifact;
  ExplicitReferenceGovernor erg(governed_by);
  return simulate(CraneModel{a.crane, PlantModel::exact}, a.controller(), *site.find_scenario("paper"), a.limits, site.simulation,
                  governed ? &erg : nullptr);
}

// No limit broken at any plant step, the torque peaks within the limits, both references reached.
void expect_clean_and_reached(const SimulationResult& r, const Artifact& a) {
  EXPECT_FALSE(r.plant_failed) << r.failure;
  for (const ViolationEvent& v : r.violations)
    ADD_FAILURE() << to_string(v.kind) << " " << v.name << " violated from " << v.start << " to " << v.end << " s, worst " << v.worst;
  EXPECT_LE(r.peak_u3, a.limits.torque_max(0));
  EXPECT_LE(r.peak_u4, a.limits.torque_max(1));
  ASSERT_EQ(r.references.size(), 2u);
  for (const ReferenceOutcome& o : r.references) EXPECT_TRUE(o.reached) << o.target.transpose();
}

int torque_violations(const SimulationResult& r) {
  int n = 0;
  for (const ViolationEvent& v : r.violations) n += v.kind == ViolationKind::torque;
  return n;
}

TEST(TorqueLimits, TheSiteIsTorqueLimitedBetweenTheStaticNeedAndTheUngovernedPeak) {
  const Artifact& a = torque_site().artifact;
  ASSERT_TRUE(a.limits.torque_max.allFinite());
  ASSERT_EQ(a.torque_constraints.size(), 4u);  // both signs of u3 and u4
  // Above the static need everywhere in the pitch range (so that v may rest anywhere)...
  const Controller c = a.controller();
  for (double th = a.limits.theta3_min; th <= a.limits.theta3_max; th += 0.001)
    EXPECT_LT(std::abs(c.torque(equilibrium_state(Vector2(th, 0.0)), Vector2(th, 0.0))(0)), a.limits.torque_max(0)) << th;
  // ... and below what the ungoverned run commands; its actuators saturate there.
  const SimulationResult ungoverned = run(a, false);
  EXPECT_GT(ungoverned.peak_u3, a.limits.torque_max(0));
  EXPECT_GT(ungoverned.peak_u4, a.limits.torque_max(1));
  EXPECT_GT(torque_violations(ungoverned), 0);
  for (const TrajectorySample& s : ungoverned.samples) ASSERT_LE((s.u.cwiseAbs() - a.limits.torque_max).maxCoeff(), 0.0) << s.time;
}

TEST(TorqueLimits, GovernedNoTorqueViolationAtAnyPlantStepAndBothReferencesReached) {
  const Artifact& a = torque_site().artifact;
  const SimulationResult r = run(a, true);
  expect_clean_and_reached(r, a);
}

TEST(TorqueLimits, ABindingLimitHoldsOnlyWithTheGovernorsTorqueConstraints) {
  // The site's yaw limit lowered to 1 N m, below the 1.2 N m the governed run commands: the
  // governor built without the torque constraints (the geometric ones alone) exceeds it on the
  // same plant; with them, no plant step does (v then moves far slower: docs/erg.md).
  Site site = load_site(kSite);
  site.limits.torque_u4 = 1.0;
  CompileReport report;
  const CompiledSite tight = compile_site(site, report);
  const Artifact& a = tight.artifact;
  auto governed = [&](const Artifact& by) {
    ExplicitReferenceGovernor erg(by);
    return simulate(CraneModel{a.crane, PlantModel::exact}, a.controller(), *tight.find_scenario("paper"), a.limits, tight.simulation, &erg);
  };
  Artifact blind = a;
  blind.torque_constraints.clear();
  const SimulationResult without = governed(blind);
  EXPECT_GT(without.peak_u4, 1.0);
  EXPECT_GT(torque_violations(without), 0);
  const SimulationResult with = governed(a);
  EXPECT_FALSE(with.plant_failed) << with.failure;
  for (const ViolationEvent& v : with.violations)
    ADD_FAILURE() << to_string(v.kind) << " " << v.name << " violated from " << v.start << " to " << v.end << " s, worst " << v.worst;
  EXPECT_LE(with.peak_u4, 1.0);
  EXPECT_LE(with.peak_u3, a.limits.torque_max(0));
}

TEST(TorqueLimits, ANonNegativeMarginKeepsTheCommandedTorqueWithinTheLimit) {
  // Delta_t >= 0 puts the state in an ellipsoid inside the half-space of the limit, whatever v
  // and whichever node serves it: sampled over pitch (both sides of 90 deg), yaw, swing, rates
  // and, with integral action, the integrator (u = -K e - K_i xi + u_eq).
  for (const CompiledSite* site : {&torque_site(), &integral_torque_site()}) {
    const Artifact& a = site->artifact;
    const TorqueConstraintSet set(a);
    const ConstraintSet constraints(a);
    const Controller c = a.controller();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), unit(-1.0, 1.0);
    int inside = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vector2 v(pitch(rng), 3.0 * unit(rng));
      Vector8 x = equilibrium_state(v);
      const double scale = 0.5 * std::abs(unit(rng));
      for (int i = 0; i < 8; ++i) x(i) += scale * unit(rng);
      const Vector2 xi = a.integral.enabled ? Vector2(scale * unit(rng), scale * unit(rng)) : Vector2::Zero();
      int limiting = -1;
      if (set.margin(c, x, xi, Vector2::Zero(), v, constraints.node_of(v), limiting) < 0.0) continue;
      ++inside;
      const Vector2 u = c.torque(x, v, xi);
      ASSERT_LE(std::abs(u(0)), a.limits.torque_max(0) * (1.0 + 1e-12)) << "v " << v.transpose() << " x " << x.transpose();
      ASSERT_LE(std::abs(u(1)), a.limits.torque_max(1) * (1.0 + 1e-12)) << "v " << v.transpose() << " x " << x.transpose();
    }
    EXPECT_GT(inside, 1000) << a.integral.enabled;  // the test looked at states inside the sets, not only outside
  }
}

TEST(TorqueLimits, EveryRowsLyapunovMatrixCertifiesTheLoopWhereverItsNodeServes) {
  // The torque rows take their P from the Lyapunov table's node serving v, so a decrease
  // A^T P + P A < 0 holds at every applied pitch the governor may use, not only around the
  // design pitch (where the row's own P certifies 54-61 deg of the 10-127 deg range); with
  // integral action on the augmented loop. Checked on a 0.25 deg grid over each case's certified
  // pitch, for every true payload of the case.
  for (const CompiledSite* site : {&torque_site(), &integral_torque_site()}) {
    const Artifact& a = site->artifact;
    ASSERT_FALSE(a.lyapunov_tables.empty());
    const TorqueConstraintSet set(a);
    ConstraintSet constraints(a);
    int checked = 0;
    for (std::size_t k = 0; k < a.load_cases.size(); ++k) {
      constraints.select_load_case(k);
      for (const double m : a.load_case_loop_payloads(k)) {
        const Controller loop = a.load_case_loop(k, m);
        for (const auto& [lo, hi] : a.load_cases[k].certified_pitch)
          for (double th = lo; th <= hi; th += 0.25 * kPi / 180.0) {
            const int node = constraints.node_of(Vector2(th, 0.0));
            const Eigen::MatrixXd A = a.integral.enabled ? Eigen::MatrixXd(augmented_closed_loop(loop, th)) : Eigen::MatrixXd(closed_loop(loop, th));
            const Eigen::Index n = A.rows();
            for (std::size_t t = 0; t < set.size(); ++t) {
              const Eigen::MatrixXd P = set.lyapunov_matrix(t, node).topLeftCorner(n, n);
              const Eigen::MatrixXd L = A.transpose() * P + P * A;
              ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (L + L.transpose())).eigenvalues().maxCoeff(), 0.0)
                  << "row " << t << " at " << th * 180.0 / kPi << " deg, case " << k << (a.integral.enabled ? ", integral action" : "");
              ++checked;
            }
          }
      }
    }
    EXPECT_GT(checked, 1000);
  }
}

TEST(TorqueLimits, WithIntegralActionAHeavierPayloadReachesBothReferencesWithinTheLimits) {
  // Integral action removes the pitch offset a payload 10 % heavier than compiled leaves; the
  // integrator's torque is part of the commanded one, so the torque rows are of (x - x_v, xi):
  // no plant step commands beyond a limit, and both references are reached.
  const CompiledSite& site = integral_torque_site();
  const Artifact& a = site.artifact;
  ASSERT_TRUE(a.integral.enabled);
  ASSERT_EQ(a.torque_constraints.size(), 4u);
  CraneModel plant{a.crane, PlantModel::exact};
  plant.parameters.payload_mass *= 1.1;
  ExplicitReferenceGovernor erg(a);
  const SimulationResult r = simulate(plant, a.controller(), *site.find_scenario("paper"), a.limits, site.simulation, &erg);
  expect_clean_and_reached(r, a);
}

TEST(TorqueLimits, TheMarginFollowsTheController) {
  // Evaluated through the Controller: a heavier payload (more gravity torque to hold) leaves less
  // slack at the same v, so the margin of the same state shrinks. Nothing was frozen at compile time.
  const Artifact& a = torque_site().artifact;
  const TorqueConstraintSet set(a);
  Controller light = a.controller(), heavy = a.controller();
  heavy.model.parameters.payload_mass *= 1.2;
  const Vector2 v(80.0 * 3.14159265358979 / 180.0, 0.0);
  const Vector8 x = equilibrium_state(v);
  const int node = ConstraintSet(a).node_of(v);
  int l1 = -1, l2 = -1;
  EXPECT_LT(set.margin(heavy, x, Vector2::Zero(), Vector2::Zero(), v, node, l1),
            set.margin(light, x, Vector2::Zero(), Vector2::Zero(), v, node, l2));
}

TEST(TorqueLimits, TheFieldsStaticDistanceNeverExceedsTheTrueOneAndPointsAway) {
  // u3 limited to 70 N m, below the 78.5 N m static need at 90 deg: v may rest below 63.1 deg
  // or above 116.9 deg only. The field's distance (a Newton step) is at most the true distance to
  // that boundary and repels towards smaller need; the yaw's static need is flat: no repulsion.
  Artifact a = torque_site().artifact;
  for (TorqueConstraint& t : a.torque_constraints)
    if (t.input == 0) t.limit = 70.0;
  const TorqueConstraintSet set(a);
  const Controller c = a.controller();
  const double need = std::abs(c.torque(equilibrium_state(Vector2(kHalfPi, 0.0)), Vector2(kHalfPi, 0.0))(0));
  const double boundary = std::asin(70.0 / need);  // the gravity torque is need * sin v3
  TorqueConstraintSet::StaticDistance d[TorqueConstraintSet::kMaxRows];
  int checked = 0;
  for (double th = 0.2; th < kHalfPi - 0.05; th += 0.01) {
    const double truth = std::abs(boundary - th);  // from th, and from pi - th, to the nearer boundary
    for (const double v3 : {th, kPi - th}) {
      set.static_distances(c, Vector2(v3, 0.3), d);
      for (std::size_t t = 0; t < set.size(); ++t) {
        const TorqueConstraintSet::Row& r = set.rows()[t];
        if (r.input == 1) {
          EXPECT_FALSE(d[t].repels);
          continue;
        }
        ASSERT_TRUE(d[t].repels);
        if (r.sign > 0.0) continue;  // -u3 <= limit is the one the gravity torque approaches
        EXPECT_LE(d[t].distance, truth + 1e-9) << v3;
        EXPECT_GT(d[t].distance * (boundary - th), 0.0) << v3;  // the sign says which side v is on
        EXPECT_LT(d[t].away(0) * (v3 < kHalfPi ? 1.0 : -1.0), 0.0) << v3;  // towards smaller need
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(TorqueLimits, VerifyReportsTheTorquePeaksAgainstTheLimits) {
  const Artifact& a = torque_site().artifact;
  const SimulationResult ungoverned = run(a, false);
  const report::TrajectoryTable table = report::parse_trajectory_csv(report::trajectory_csv(ungoverned), "run");
  ASSERT_TRUE(table.has_torque);
  verify::CraneGeometry crane{a.crane.boom_length, a.crane.rope_length, 0.0};
  crane.torque_max = a.limits.torque_max;
  const verify::Report r = verify::verify_trajectory(table, "run", crane, verify::Geometry{});
  EXPECT_EQ(r.peak_torque, a.limits.torque_max);  // the CSV holds the saturated torque
  EXPECT_GT(r.samples_at_torque_limit, 0u);
  EXPECT_NE(verify::summary_line(r).find("AT THE LIMIT"), std::string::npos);
  const verify::Report governed = verify::verify_trajectory(
      report::parse_trajectory_csv(report::trajectory_csv(run(a, true)), "run"), "run", crane, verify::Geometry{});
  EXPECT_EQ(governed.samples_at_torque_limit, 0u);
  EXPECT_LT(governed.peak_torque(0), a.limits.torque_max(0));
  // Both columns or none.
  EXPECT_THROW(report::parse_trajectory_csv("t,theta1,theta2,theta3,theta4,u3\n0,0,0,1,0,2\n", "s"), report::TrajectoryFormatError);
}

TEST(TorqueLimits, ArtifactRoundTripsAndRefusesAMangledTorqueConstraint) {
  const CompiledSite& site = torque_site();
  const std::string text = serialize_artifact(site.artifact, nlohmann::json::object());
  Artifact back;
  std::string error;
  ASSERT_TRUE(parse_artifact(text, "t.json", back, error)) << error;
  ASSERT_EQ(back.torque_constraints.size(), site.artifact.torque_constraints.size());
  EXPECT_EQ(back.limits.torque_max, site.artifact.limits.torque_max);
  for (std::size_t t = 0; t < back.torque_constraints.size(); ++t)
    EXPECT_EQ(back.torque_constraints[t].P, site.artifact.torque_constraints[t].P);
  // Validation runs after the hash: mangle, then re-serialise so that the hash matches.
  auto refused = [&](auto mangle, const std::string& field) {
    Artifact bad = site.artifact;
    mangle(bad);
    Artifact out;
    std::string e;
    EXPECT_FALSE(parse_artifact(serialize_artifact(bad, nlohmann::json::object()), "t.json", out, e)) << field;
    EXPECT_NE(e.find(field), std::string::npos) << e;
  };
  refused([](Artifact& b) { b.torque_constraints.pop_back(); }, "torque_constraints");
  refused([](Artifact& b) { b.torque_constraints[0].limit *= 2.0; }, "torque_constraints[0].limit");
  refused([](Artifact& b) { b.torque_constraints[0].P *= 2.0; }, "torque_constraints[0].P");
  refused([](Artifact& b) { b.torque_constraints[1].sign = b.torque_constraints[0].sign; }, "torque_constraints[1]");
  // The Lyapunov table must hold the shapes the torque rows take their P from.
  refused([](Artifact& b) {
    const Eigen::VectorXd n = design_torque_normal(b, 1, 1.0);
    const int key = b.lyapunov_tables.front().key_of(1, shape_direction(block_part(n, 1, 4)));
    for (LyapunovTable& t : b.lyapunov_tables) t.keys[static_cast<std::size_t>(key)].direction = {0.0, 0.0, 0.0, 1.0};
  }, "torque_constraints[2]");
  // With integral action P is the augmented one, normalised on the augmented normal.
  const Artifact& integral = integral_torque_site().artifact;
  ASSERT_TRUE(parse_artifact(serialize_artifact(integral, nlohmann::json::object()), "t.json", back, error)) << error;
  for (std::size_t t = 0; t < back.torque_constraints.size(); ++t)
    EXPECT_EQ(back.torque_constraints[t].P_augmented, integral.torque_constraints[t].P_augmented);
  Artifact bad = integral;
  bad.torque_constraints[0].P_augmented *= 2.0;
  EXPECT_FALSE(parse_artifact(serialize_artifact(bad, nlohmann::json::object()), "t.json", back, error));
  EXPECT_NE(error.find("torque_constraints[0].P"), std::string::npos) << error;
}

TEST(TorqueLimits, ATargetTheActuatorCannotHoldIsRefused) {
  std::ifstream in(kSite);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find("torque: {u3: ");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, yaml.find('}', at) - at + 1, "torque: {u3: 70}");  // below the 75.8 N m at the start (105 deg)
  const std::string path = ::testing::TempDir() + "/torque_refused.yaml";
  std::ofstream(path) << yaml;
  CompileReport report;
  try {
    compile_site(load_site(path), report);
    ADD_FAILURE() << "compiled";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("limits.torque.u3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scenarios[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace boomgov
