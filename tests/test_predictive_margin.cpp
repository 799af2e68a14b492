// The predictive (trajectory-based) dynamic safety margin (docs/erg.md, "Predictive margin"):
// it agrees with the Lyapunov margin at rest, it is never larger than the margin of a
// prediction with a 10x finer step, and every shipped site runs with it without a violation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/integrator.hpp"
#include "boomgov/runtime/predictive_margin.hpp"
#include "boomgov/runtime/units.hpp"
#include "integral_site.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

Artifact predictive(Artifact a) {
  a.erg.margin = SafetyMarginKind::predictive;
  a.erg.horizon = 2.0;
  return a;
}

// The paper's site's prediction loop, built as the governor builds it (no integral action).
struct PaperLoop {
  const Artifact a = predictive(testing::paper_artifact());
  const ConstraintSet constraints{a};
  const TorqueConstraintSet torque{a};
  const Controller controller = a.controller();
  const CraneModel model = a.design_model();
  const PredictionLoop loop{constraints, torque, controller, model, a.limits.torque_max, Vector2::Zero()};
  PredictionScratch scratch{constraints};
};

// At rest at v the predicted trajectory stays at x_v: every slack is its Lyapunov threshold and V
// is 0, so the two margins agree (the normalisation that lets k and the step law carry over).
TEST(PredictiveMargin, AtRestItIsTheLyapunovMargin) {
  const Artifact a = predictive(testing::paper_artifact());
  const ExplicitReferenceGovernor erg(a);
  ASSERT_EQ(erg.prediction_grid().steps, 2000);
  for (const Vector2& v : {Vector2(59 * kDeg, 10 * kDeg), Vector2(105 * kDeg, 0.0), Vector2(70 * kDeg, 100 * kDeg)}) {
    int lyapunov_limit = -1, predictive_limit = -1;
    const Vector8 x = equilibrium_state(v);
    const double lyapunov = erg.safety_margin(x, v, lyapunov_limit);
    const double margin = erg.step_margin(x, Vector2::Zero(), v, predictive_limit);
    EXPECT_NEAR(margin, lyapunov, 1e-6 * std::abs(lyapunov)) << v.transpose();
    EXPECT_GT(margin, 0.0);
  }
}

// Away from rest the predictive margin counts only the excursion the loop really makes: it is
// larger than the level sets' bound of the whole tracking error (what makes v faster).
TEST(PredictiveMargin, MovingItIsAboveTheLevelSetsBound) {
  const Artifact a = predictive(testing::paper_artifact());
  const ExplicitReferenceGovernor erg(a);
  const Vector2 v(60 * kDeg, 20 * kDeg);
  Vector8 x = equilibrium_state(Vector2(66 * kDeg, 26 * kDeg));  // 6 deg behind v in both axes
  int limit = -1;
  const double lyapunov = erg.safety_margin(x, v, limit);
  const double margin = erg.step_margin(x, Vector2::Zero(), v, limit);
  std::printf("6 deg behind v: Lyapunov margin %.4g, predictive %.4g (limiting: %s)\n", lyapunov, margin, erg.describe(limit).c_str());
  EXPECT_GT(margin, lyapunov);
}

// The discretisation: the margin with the loop's step h is never larger than that of the same
// prediction at h / 10 (the controller still at its own period), over seeded random states. The
// allowance h/2 |g'| at each sample covers the slack's dip between samples to second order in h
// (docs/erg.md); what is left is the RK4 error of the terminal state, below kRk4 (rad^2).
TEST(PredictiveMargin, NeverAboveAPredictionWithATenTimesFinerStep) {
  PaperLoop paper;
  const Artifact& a = paper.a;
  const PredictionLoop& loop = paper.loop;
  const PredictionGrid coarse{a.timing.plant_step, a.timing.control_every, 2000};
  const PredictionGrid fine{a.timing.plant_step / 10, a.timing.control_every * 10, 20000};
  constexpr double kRk4 = 1e-12;  // measured: 9e-15
  std::mt19937 random(15);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int finite = 0, worst_index = -1;
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 60; ++i) {
    const Vector2 v(70 * kDeg + 25 * kDeg * unit(random), 40 * kDeg * unit(random));
    Vector8 x = equilibrium_state(v + Vector2(8 * kDeg * unit(random), 8 * kDeg * unit(random)));
    x(0) = 2 * kDeg * unit(random);
    x(1) = 2 * kDeg * unit(random);
    for (int k = 4; k < 8; ++k) x(k) = 5 * kDeg * unit(random);
    int limit = -1;
    const double m = predictive_margin(loop, coarse, paper.scratch, x, Vector2::Zero(), Vector2::Zero(), v, limit);
    const double f = predictive_margin(loop, fine, paper.scratch, x, Vector2::Zero(), Vector2::Zero(), v, limit);
    if (!std::isfinite(m) || !std::isfinite(f)) {
      EXPECT_EQ(m, f) << "state " << i;  // both leave the model's domain, or neither
      continue;
    }
    ++finite;
    EXPECT_LE(m, f + kRk4) << "state " << i << ": h " << m << ", h/10 " << f;
    if (m - f > worst) worst = m - f, worst_index = i;
  }
  std::printf("%d finite of 60; largest (h margin - h/10 margin): %.3g (state %d)\n", finite, worst, worst_index);
  EXPECT_GE(finite, 50);
}

// A scratch built for another constraint set is refused (no certificate) rather than read out of
// its bounds.
TEST(PredictiveMargin, AScratchOfAnotherConstraintSetGivesNoCertificate) {
  PaperLoop paper;
  Artifact fewer = paper.a;
  fewer.polygons.resize(fewer.polygons.size() / 2);
  const ConstraintSet other{fewer};
  PredictionScratch scratch{other};
  const PredictionGrid grid{paper.a.timing.plant_step, paper.a.timing.control_every, 2000};
  const Vector2 v(60 * kDeg, 0.0);
  int limiting = 7;
  EXPECT_GT(predictive_margin(paper.loop, grid, paper.scratch, equilibrium_state(v), Vector2::Zero(), Vector2::Zero(), v, limiting), 0.0);
  EXPECT_EQ(predictive_margin(paper.loop, grid, scratch, equilibrium_state(v), Vector2::Zero(), Vector2::Zero(), v, limiting),
            -std::numeric_limits<double>::infinity());
  EXPECT_EQ(limiting, -1);
}

// The step's shortcut changes no margin: evaluating a polygon again only once the path the boom
// has come since could bring its term down to the smallest so far gives the margin of eqs
// (P1)-(P2) over every sample, every constraint and every edge of every polygon, evaluated on
// the full half-plane records along the same prediction over the whole 2 s horizon (where the
// step stops early at rest, the later samples and the terminal state cannot lower its margin:
// checked too). A negative margin's sign is exact and its value no lower: once the smallest term
// is negative the early terminal state (a Lyapunov margin >= it, near rest at v) can end the
// prediction before a later sample lowers it further (session 19's red team). A horizon too short
// to reach rest leaves the terminal margin the smallest, and a polygon wrongly left out would not
// show.
TEST(PredictiveMargin, EqualsEveryConstraintAtEverySample) {
  PaperLoop paper;
  const Artifact& a = paper.a;
  const ConstraintSet& constraints = paper.constraints;
  const PredictionLoop& loop = paper.loop;
  const double h = a.timing.plant_step;
  const int every = a.timing.control_every, steps = 2000;
  auto term = [](double s, double s_v) {
    const double at_rest = std::max(s_v, 0.0), used = std::min(s, at_rest);
    return used * (2.0 * at_rest - used);
  };
  auto every_term = [&](const Vector8& x, const Vector2& v) {
    const Vector8 xv = equilibrium_state(v);
    auto slack = [&](const ConstraintSet::HalfPlane& c) { return c.d - c.beta.dot(x) - 0.5 * h * std::abs(c.beta.head<4>().dot(x.tail<4>())); };
    double least = std::numeric_limits<double>::infinity();
    for (const ConstraintSet::HalfPlane& c : constraints.constraints()) least = std::min(least, term(slack(c), c.d - c.beta.dot(xv)));
    for (const ConstraintSet::Polygon& p : constraints.polygons()) {
      double s = -std::numeric_limits<double>::infinity(), s_v = s;
      for (int l = 0; l < p.edge_count; ++l) {
        const ConstraintSet::HalfPlane& e = constraints.edges()[static_cast<std::size_t>(p.first_edge + l)];
        s = std::max(s, slack(e));
        s_v = std::max(s_v, e.d - e.beta.dot(xv));
      }
      least = std::min(least, term(s, s_v));
    }
    return least;
  };
  std::mt19937 random(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // v beside the obstacles' images (a random piece's vertex, 3-5 deg out), so that pieces set many
  // of the margins.
  int by_polygon = 0, drawn = 0, positive = 0;
  for (int i = 0; i < 900 && drawn < 40; ++i) {
    const PolygonConstraint& piece = a.polygons[static_cast<std::size_t>(random()) % a.polygons.size()];
    const Vector2 corner = piece.vertices[static_cast<std::size_t>(random()) % piece.vertices.size()];
    const double angle = 3.14159265358979 * unit(random);
    const Vector2 out(std::cos(angle), std::sin(angle));
    const Vector2 v = corner + (4.0 + unit(random)) * kDeg * out;
    // The boom 1-3 deg farther out (every other draw 8-12 deg, where it passes many pieces on its
    // way), coming in at 5-10 deg/s: it overshoots v towards the piece, so the piece's term falls
    // along the prediction and sets the margin part-way. v and the boom both lie outside every
    // piece and inside the stand-alone limits (no margin negative from the start).
    const Vector2 boom = v + ((drawn % 2 == 0 ? 2.0 : 10.0) + (drawn % 2 == 0 ? 1.0 : 2.0) * unit(random)) * kDeg * out;
    auto clear = [&](const Vector2& p) {
      Vector2 ignored;
      for (std::size_t j = 0; j < constraints.polygon_count(); ++j)
        if (constraints.polygon_distance(j, p, ignored) < 1.0 * kDeg) return false;
      return constraints.admissible(equilibrium_state(p)) && every_term(equilibrium_state(p), p) > 0.0;
    };
    if (!clear(v) || !clear(boom)) continue;
    Vector8 x = equilibrium_state(boom);
    ++drawn;
    x(0) = 0.3 * kDeg * unit(random);
    x(1) = 0.3 * kDeg * unit(random);
    x.segment<2>(6) = -(7.5 + 2.5 * unit(random)) * kDeg * out;
    int limit = -1;
    const double margin = predictive_margin(loop, PredictionGrid{h, every, steps}, paper.scratch, x, Vector2::Zero(), Vector2::Zero(), v, limit);
    // The same prediction, by hand: the loop as predict() runs it (no integral action here).
    Vector8 state = x;
    Vector2 u = Vector2::Zero();
    double expected = every_term(state, v);
    bool finite = true;
    for (int k = 0; k < steps && finite; ++k) {
      if (k % every == 0) u = paper.controller.torque(state, v).cwiseMax(-a.limits.torque_max).cwiseMin(a.limits.torque_max);
      finite = rk4_step(paper.model, state, u, h);
      expected = std::min(expected, every_term(state, v));
    }
    if (!finite) continue;
    ConstraintSet::Evaluated ignored;
    int terminal = -1;
    expected = std::min(expected, constraints.margin(state, Vector2::Zero(), v, terminal, ignored));
    if (expected < 0.0) {
      EXPECT_LT(margin, 0.0) << "state " << i;
      EXPECT_GE(margin, expected - 1e-12) << "state " << i;
      continue;
    }
    ASSERT_NEAR(margin, expected, 1e-12 * std::max(1.0, std::abs(expected))) << "state " << i;
    positive += margin > 0.0;
    by_polygon += margin > 0.0 && limit >= static_cast<int>(constraints.constraints().size());
  }
  // Positive margins set by a piece: where a piece wrongly left out shows.
  std::printf("%d states, %d margins positive, %d of them set by a polygon\n", drawn, positive, by_polygon);
  EXPECT_GE(by_polygon, 10);
}

// With integral action (the paper's site with controller.integral, docs/erg.md): the prediction
// advances xi and the terminal margin takes xi(T) - xi_w. At rest with xi = 0 the margins agree;
// the paper's scenario on a plant 10 % heavier than the model runs without a violation.
// Under the sanitizers a scenario's first 15 s only (v moving: every prediction path runs), about
// 1/8 of the work: the whole scenarios took 10 and 7 minutes there (CI's time budget).
Scenario as_long_as_the_build_allows(Scenario scenario) {
#ifdef BOOMGOV_SANITIZED
  scenario.duration = std::min(scenario.duration, 6.0);
#endif
  return scenario;
}

TEST(PredictiveMargin, WithIntegralAction) {
  const CompiledSite& site = testing::integral_site();
  const Artifact a = predictive(site.artifact);
  ASSERT_TRUE(a.integral.enabled);
  const ExplicitReferenceGovernor at_rest(a);
  const Vector2 v(59 * kDeg, 10 * kDeg);
  int limit = -1;
  const double lyapunov = at_rest.safety_margin(equilibrium_state(v), Vector2::Zero(), v, limit);
  EXPECT_NEAR(at_rest.step_margin(equilibrium_state(v), Vector2::Zero(), v, limit), lyapunov, 1e-6 * lyapunov);
  ExplicitReferenceGovernor erg(a);
  CraneModel plant{a.crane, PlantModel::exact};
  plant.parameters.payload_mass *= 1.1;
  const SimulationResult r =
      simulate(plant, a.controller(), as_long_as_the_build_allows(*site.find_scenario("paper")), a.limits, site.simulation, &erg);
  EXPECT_FALSE(r.plant_failed) << r.failure;
  for (const ViolationEvent& e : r.violations) ADD_FAILURE() << to_string(e.kind) << " " << e.name << " from " << e.start << " s";
  std::printf("integral action, payload +10 %%: peak swing %.2f / %.2f deg,", r.peak_theta1 / kDeg, r.peak_theta2 / kDeg);
  for (const ReferenceOutcome& o : r.references) std::printf(" %s %.2f s", o.reached ? "reached" : "NOT reached", o.time_to_within);
  std::printf("\n");
}

// Every shipped site, every scenario, governed with the predictive margin on the exact plant:
// no violation, the plant stays in its domain. Compiled as a site asking for it compiles (the
// pitch table: its terminal level sets certified at every applied pitch).
class PredictiveSite : public ::testing::TestWithParam<std::string> {};

TEST_P(PredictiveSite, RunsEveryScenarioWithoutAViolation) {
  CompileReport report;
  Site described = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/" + GetParam() + ".yaml");
  described.erg.margin = SafetyMarginKind::predictive;
  described.compiler.pitch_table = true;
  const CompiledSite site = compile_site(described, report);
  const Artifact& a = site.artifact;
  ASSERT_EQ(a.lyapunov_scheme, LyapunovScheme::pitch_table);
  for (const Scenario& scenario : site.scenarios) {
    const double payload = scenario.payload > 0.0 ? scenario.payload : a.crane.payload_mass;
    const Controller controller = a.controller(payload);
    CraneModel plant{a.crane, PlantModel::exact};
    plant.parameters.payload_mass = payload;
    ExplicitReferenceGovernor erg(a);
    ASSERT_EQ(erg.set_payload(payload, 0.0), PayloadStatus::ok);
    const SimulationResult r = simulate(plant, controller, as_long_as_the_build_allows(scenario), a.limits, site.simulation, &erg);
    EXPECT_FALSE(r.plant_failed) << scenario.name << ": " << r.failure;
    EXPECT_FALSE(r.infeasible_start) << scenario.name;
    for (const ViolationEvent& e : r.violations)
      ADD_FAILURE() << scenario.name << ": " << to_string(e.kind) << " " << e.name << " from " << e.start << " to " << e.end << " s";
    std::printf("%s / %s: peak swing %.2f / %.2f deg (limit %.2f),", GetParam().c_str(), scenario.name.c_str(),
                r.peak_theta1 / kDeg, r.peak_theta2 / kDeg, a.limits.swing_limit / kDeg);
    for (const ReferenceOutcome& o : r.references) std::printf(" %s %.2f s", o.reached ? "reached" : "NOT reached", o.time_to_within);
    std::printf("\n");
  }
}

// 86 s in all in the Release suite (a prediction of up to 2 s per governor step); under the sanitizers
// the paper's site only, its first 6 s (the boom on its way to the wall: 170 s with 15).
#ifdef BOOMGOV_SANITIZED
INSTANTIATE_TEST_SUITE_P(Shipped, PredictiveSite, ::testing::Values("mason_wall"));
#else
INSTANTIATE_TEST_SUITE_P(Shipped, PredictiveSite,
                         ::testing::Values("mason_wall", "mason_wall_torque", "building_corner", "screen_wall", "tower_mast",
                                           "yard_behind", "mason_wall_scan"));
#endif

}  // namespace
}  // namespace boomgov
