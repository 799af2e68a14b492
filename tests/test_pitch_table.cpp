// Lyapunov sets over the pitch range (compiler.lyapunov: pitch_table; docs/erg.md, issue 15 item
// 2) and per load case: every node's shapes certify a decrease over its interval (checked here on
// the full 8 x 8 P composed independently of the runtime), the nodes serve every pitch the loop
// is certified at, the runtime's margin is the one of the serving node's P (of the selected load
// case), an edited or stripped table is refused, and the paper's scenario stays safe with it.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/closed_loop.hpp"
#include "boomgov/runtime/constraint_set.hpp"
#include "boomgov/runtime/content_hash.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/units.hpp"
#include "boomgov/simulation/simulator.hpp"
#include "payload_site.hpp"

namespace boomgov {
namespace {

using nlohmann::json;

// Under the sanitizers (CI's time budget: each test compiles the table, about 20 s there) fewer
// nodes and pitches are checked, fewer states drawn, and the scenario runs without integral
// action for its first 15 s only (v moving across nodes), its references not awaited.
#ifdef BOOMGOV_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

std::string paper_text() {
  std::ifstream in(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The paper's site with the pitch table (and `controller`, lines inserted into its controller).
CompiledSite table_site(const std::string& controller = "") {
  std::string yaml = paper_text();
  const std::string anchor = "    input: [1, 1]\n";
  yaml.insert(yaml.find(anchor) + anchor.size(), controller);
  yaml += "\ncompiler:\n  lyapunov: pitch_table\n";
  CompileReport report;
  CompiledSite compiled = compile_site(parse_site(yaml, "mason_wall_pitch_table.yaml"), report);
  for (const std::string& w : report.warnings) EXPECT_EQ(w.find("compiler.lyapunov"), std::string::npos) << w;
  return compiled;
}

// The P of a constraint at a node, composed as docs/compiler.md s.5 says, independently of the
// runtime's evaluation: Q = blockdiag(s1 Q1, s2 Q2) scaled to beta^T Q beta = 1, P = Q^-1.
Eigen::MatrixXd node_P(const LyapunovTable& t, const LyapunovNode& n, const Vector8& beta, int size) {
  const int N = 2 * size;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(N);
  b.head<8>() = beta;
  double a[2], s[2];
  Eigen::MatrixXd Qb[2];
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd part = block_part(beta, k, size);
    const int key = t.key_of(k, shape_direction(part));
    EXPECT_GE(key, 0);
    Qb[k] = n.Q[static_cast<std::size_t>(std::max(key, 0))];
    a[k] = part.dot(Qb[k] * part);
  }
  block_scalings(a, beta.squaredNorm(), s);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(N, N);
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < size; ++i)
      for (int j = 0; j < size; ++j) Q(2 * i + k, 2 * j + k) = s[k] * Qb[k](i, j);
  Q /= b.dot(Q * b);
  return Q.inverse();
}

// The brute-force margin with each constraint's P given by `P_of`.
template <typename F>
double brute_force_margin(const Artifact& a, const Vector8& x, const Vector2& v, const F& P_of) {
  const Vector8 e = x - equilibrium_state(v);
  auto delta = [&](const LinearConstraint& c) {
    const double t = std::max(c.d - c.beta.dot(equilibrium_state(v)), 0.0);
    const Eigen::VectorXd ev = e;
    return t * t - ev.dot(P_of(c) * ev);
  };
  double expected = std::numeric_limits<double>::infinity();
  for (const LinearConstraint& c : a.constraints) expected = std::min(expected, delta(c));
  for (const PolygonConstraint& p : a.polygons) {
    double best = -std::numeric_limits<double>::infinity();
    for (const int k : p.edges) best = std::max(best, delta(a.edges[static_cast<std::size_t>(k)]));
    expected = std::min(expected, best);
  }
  return expected;
}

double largest_eigenvalue(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

// Each node's P certifies a decrease of the loop linearised at 11 pitches across its interval
// (the compiler's scan is per block on a 0.05 deg step; this is the full P), the node at the
// design pitch is the design-pitch P bit for bit in effect, and every pitch where the loop is
// certified (0.01 deg grid) is served by a node whose interval holds it.
TEST(PitchTable, EveryNodeCertifiesItsIntervalAndTheNodesServeTheWholeLoop) {
  const CompiledSite compiled = table_site();
  const Artifact& a = compiled.artifact;
  ASSERT_EQ(a.lyapunov_tables.size(), 1u);
  const LyapunovTable& t = a.lyapunov_tables.front();
  ASSERT_FALSE(t.empty());
  EXPECT_TRUE(t.uncertified.empty());
  EXPECT_GT(t.nodes.size(), 20u);
  const Controller controller = a.controller();
  std::vector<const LinearConstraint*> sample;
  for (const LinearConstraint& c : a.constraints) sample.push_back(&c);
  for (std::size_t i = 0; i < a.edges.size(); i += 50) sample.push_back(&a.edges[i]);
  const int pitches = kSanitized ? 2 : 10;
  for (std::size_t k = 0; k < t.nodes.size(); k += kSanitized ? 4 : 1) {
    const LyapunovNode& n = t.nodes[k];
    for (int j = 0; j <= pitches; ++j) {
      const double theta = n.certified[0] + (n.certified[1] - n.certified[0]) * j / pitches;
      const Eigen::MatrixXd A = closed_loop(controller, theta);
      for (const LinearConstraint* c : sample) {
        const Eigen::MatrixXd P = node_P(t, n, c->beta, 4);
        ASSERT_LT(largest_eigenvalue(A.transpose() * P + P * A), 0.0)
            << c->name << " at node " << n.pitch / kDeg << " deg, pitch " << theta / kDeg << " deg";
        ASSERT_NEAR(c->beta.dot(P.ldlt().solve(Eigen::VectorXd(c->beta))), 1.0, 1e-9);
      }
    }
  }
  bool design_node = false;
  for (const LyapunovNode& n : t.nodes) {
    if (n.pitch != a.design_pitch) continue;
    design_node = true;
    for (const LinearConstraint& c : a.constraints) {
      const Eigen::MatrixXd P = node_P(t, n, c.beta, 4);
      EXPECT_LE((P - Eigen::MatrixXd(c.P)).cwiseAbs().maxCoeff(), 1e-8 * c.P.cwiseAbs().maxCoeff()) << c.name;
    }
  }
  EXPECT_TRUE(design_node) << "the first node is the design pitch";
  for (const auto& [lo, hi] : a.load_cases.at(0).certified_pitch)
    for (double theta = lo; theta <= hi; theta += 0.01 * kDeg) {
      const LyapunovNode& n = t.nodes[static_cast<std::size_t>(t.node_of(theta))];
      ASSERT_TRUE(theta >= n.certified[0] - 1e-12 && theta <= n.certified[1] + 1e-12) << theta / kDeg << " deg";
    }
}

// The runtime's margin (ConstraintSet, its shapes and grid) equals the brute-force margin with
// the P of the node serving v's pitch; and the artifact round trip keeps the table.
TEST(PitchTable, TheMarginIsTheServingNodesAndEditsAreRefused) {
  const CompiledSite compiled = table_site();
  const Artifact& a = compiled.artifact;
  const ConstraintSet set(a);
  const LyapunovTable& table = a.lyapunov_tables.at(0);
  EXPECT_EQ(set.node_count(), static_cast<int>(table.nodes.size()));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), yaw(-2.0, 2.0);
  constexpr int kStates = kSanitized ? 200 : 5000;
  for (int n = 0; n < kStates; ++n) {
    std::normal_distribution<double> error(0.0, n % 10 == 0 ? 0.3 : 0.02);
    const Vector2 v(pitch(rng), yaw(rng));
    Vector8 x = equilibrium_state(v);
    for (int i = 0; i < 8; ++i) x(i) += error(rng);
    const LyapunovNode& node = table.nodes[static_cast<std::size_t>(table.node_of(v(0)))];
    const double expected = brute_force_margin(a, x, v, [&](const LinearConstraint& c) { return node_P(table, node, c.beta, 4); });
    int limiting = -1;
    ConstraintSet::Evaluated evaluated;
    const double got = set.margin(x, v, limiting, evaluated);
    ASSERT_NEAR(got, expected, 1e-8 * (1.0 + std::abs(expected))) << "v = " << v.transpose() / kDeg;
  }

  // Round trip, then hostile edits re-sealed with a true payload_hash.
  const std::string text = serialize_compiled_site(compiled);
  CompiledSite back;
  std::string error;
  ASSERT_TRUE(parse_compiled_site(text, "table.json", back, error)) << error;
  ASSERT_EQ(back.artifact.lyapunov_tables.size(), 1u);
  EXPECT_EQ(back.artifact.lyapunov_tables[0].nodes.size(), table.nodes.size());
  // `edit` gets the artifact's lyapunov object; t: its only case's table.
  auto refusal = [&](const std::function<void(json&, json&)>& edit) {
    json j = json::parse(text);
    edit(j["lyapunov"], j["lyapunov"]["load_cases"][0]);
    j.erase("payload_hash");
    j["payload_hash"] = content_hash(j.dump());
    CompiledSite out;
    std::string message;
    return parse_compiled_site(j.dump(1), "edited.json", out, message) ? std::string("accepted") : message;
  };
  // A Q that is positive definite and within its bound but proves nothing: 0.5 I.
  EXPECT_NE(refusal([](json&, json& t) {
              json& Q = t["nodes"][5]["Q"][0];
              for (std::size_t r = 0; r < Q.size(); ++r)
                for (std::size_t c = 0; c < Q.size(); ++c) Q[r][c] = r == c ? 0.5 : 0.0;
            }).find("edited.json: lyapunov.load_cases[0].nodes[5].Q[0]: does not certify a decrease"),
            std::string::npos);
  EXPECT_NE(refusal([](json&, json& t) { t["nodes"][3]["serves"][1] = t["nodes"][3]["serves"][1].get<double>() + 1e-3; })
                .find("edited.json: lyapunov.load_cases[0].nodes[4].serves: the nodes must be in increasing pitch and serve adjoining intervals"),
            std::string::npos);
  // Widening a node's serving interval beyond what it certifies.
  EXPECT_NE(refusal([](json&, json& t) {
              const double moved = t["nodes"][10]["certified"][1].get<double>() + 0.01;
              t["nodes"][10]["serves"][1] = moved;
              t["nodes"][11]["serves"][0] = moved;
            }).find("edited.json: lyapunov.load_cases[0].nodes[10].serves: reaches where the loop is certified but its shapes are not"),
            std::string::npos);
  EXPECT_NE(refusal([](json& l, json& t) { l["keys"].erase(l["keys"].begin()); for (json& n : t["nodes"]) n["Q"].erase(n["Q"].begin()); })
                .find("has no shape in lyapunov.keys"),
            std::string::npos);
  EXPECT_NE(refusal([](json&, json& t) {
              json& Q = t["nodes"][2]["Q"][1];
              for (json& row : Q)
                for (json& q : row) q = q.get<double>() * 1e12;
            }).find("edited.json: lyapunov.load_cases[0].nodes[2].Q[1]: exceeds"),
            std::string::npos);
  // The red team's waiver: one node serving every pitch, what it does not certify listed as
  // uncertified. It loads (the list is what the compiler writes where no node certifies), but
  // the governor applies no v where the list says no node certifies.
  json forged = json::parse(text);
  json& forged_table = forged["lyapunov"]["load_cases"][0];
  json node = forged_table["nodes"][0];
  const double lo = a.load_cases[0].certified_pitch.front()[0], hi = a.load_cases[0].certified_pitch.back()[1];
  node["serves"] = {lo, hi};
  forged_table["nodes"] = json::array({node});
  forged_table["uncertified"] = json::array({{{"pitch", {lo, node["certified"][0]}}, {"reason", "forged"}},
                                      {{"pitch", {node["certified"][1], hi}}, {"reason", "forged"}}});
  forged.erase("payload_hash");
  forged["payload_hash"] = content_hash(forged.dump());
  CompiledSite waived;
  ASSERT_TRUE(parse_compiled_site(forged.dump(1), "waived.json", waived, error)) << error;
  const ExplicitReferenceGovernor erg(waived.artifact);
  ASSERT_EQ(erg.certified_pitch().size(), 1u);
  EXPECT_GE(erg.certified_pitch()[0][0], node["certified"][0].get<double>());
  EXPECT_LE(erg.certified_pitch()[0][1], node["certified"][1].get<double>());
}

// The default scheme with a payload range: a chain of nodes per load case, each node's P
// certifying a decrease of every true payload's loop of its case across its serving interval
// (the full 8 x 8 P, five payloads between the lightest and the heaviest, three pitches), the
// serving intervals adjoining inside the certified ones; neighbouring cases share nodes (the
// compiler recertifies a neighbour's node before designing one, docs/compiler.md s.6b).
TEST(PitchTable, EveryLoadCasesChainCertifiesItsOwnLoops) {
  Site site = testing::payload_paper_site_description();
  site.compiler.pitch_table = true;  // the default
  if (kSanitized) site.payload.lo = 3.2, site.payload.hi = 3.8;  // fewer cases: each table's solves are ~20 x slower there
  CompileReport report;
  const CompiledSite compiled = compile_site(site, report);
  const Artifact& a = compiled.artifact;
  ASSERT_EQ(a.lyapunov_scheme, LyapunovScheme::pitch_table);
  ASSERT_GT(a.load_cases.size(), 1u);
  ASSERT_EQ(a.lyapunov_tables.size(), a.load_cases.size());
  std::vector<const LinearConstraint*> sample;
  for (const LinearConstraint& c : a.constraints) sample.push_back(&c);
  for (std::size_t i = 0; i < a.edges.size(); i += kSanitized ? 150 : 50) sample.push_back(&a.edges[i]);
  std::size_t shared = 0, nodes = 0;
  for (std::size_t k = 0; k < a.load_cases.size(); k += kSanitized ? 5 : 1) {
    const LyapunovTable& t = a.lyapunov_tables[k];
    EXPECT_TRUE(t.uncertified.empty()) << "case " << k;
    const std::vector<double> designed = a.load_case_loop_payloads(k);
    ASSERT_EQ(designed.size(), 3u);
    std::vector<double> payloads = designed;
    for (int i = 1; i <= 2; ++i) payloads.push_back(designed[1] + (designed[2] - designed[1]) * i / 3.0);
    for (std::size_t i = 0; i < t.nodes.size(); ++i) {
      const LyapunovNode& n = t.nodes[i];
      if (i > 0) {
        EXPECT_GT(n.pitch, t.nodes[i - 1].pitch) << "case " << k;
        EXPECT_EQ(n.serves[0], t.nodes[i - 1].serves[1]) << "case " << k;
      }
      EXPECT_LE(n.serves[0], n.serves[1]);
      for (const LyapunovNode& m : k > 0 ? a.lyapunov_tables[k - 1].nodes : std::vector<LyapunovNode>{})
        if (m.pitch == n.pitch && m.Q.front() == n.Q.front()) ++shared;
      ++nodes;
      // Where it serves inside the case's certified intervals (beyond them, in the gap and
      // past the ends, the governor applies no v).
      for (const auto& [certified_lo, certified_hi] : a.load_cases[k].certified_pitch) {
        const double lo = std::max(n.serves[0], certified_lo), hi = std::min(n.serves[1], certified_hi);
        if (lo > hi) continue;
        EXPECT_GE(lo, n.certified[0] - 1e-12) << "case " << k << ", node " << n.pitch / kDeg;
        EXPECT_LE(hi, n.certified[1] + 1e-12) << "case " << k << ", node " << n.pitch / kDeg;
        for (const double m : payloads) {
          const Controller loop = a.load_case_loop(k, m);
          for (int j = 0; j <= 2; ++j) {
            const double theta = lo + (hi - lo) * j / 2;
            const Eigen::MatrixXd A = closed_loop(loop, theta);
            for (const LinearConstraint* c : sample) {
              const Eigen::MatrixXd P = node_P(t, n, c->beta, 4);
              ASSERT_LT(largest_eigenvalue(A.transpose() * P + P * A), 0.0)
                  << c->name << ", case " << k << ", true payload " << m << " kg, node " << n.pitch / kDeg << " deg, pitch " << theta / kDeg;
            }
          }
        }
      }
    }
  }
  std::printf("%zu of %zu nodes are their neighbouring case's\n", shared, nodes);
  if (!kSanitized) {
    EXPECT_GT(shared, 0u);
  }
}

// Why the table is the default (docs/erg.md, "Why it is the default"; session 11's red team F1):
// the paper's site with a 10 kg payload and integral action, lifted from 95 to 120 deg at the
// paper's erg.k. The design pitch's P, not a level set of that loop at 120 deg, let the boom
// coast past v into the ground; the default's table keeps it clear and reaches the goal.
TEST(PitchTable, AHeavyLiftKeepsTheGroundWhereTheDesignPitchsPBrokeIt) {
  std::string yaml = paper_text();
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
  };
  replace("  payload_mass: 3.5", "  payload_mass: 10");
  replace("    input: [1, 1]\n", "    input: [1, 1]\n  integral: {enabled: true}\n");
  yaml.erase(yaml.find("scenarios:"));
  const std::string lift = "  - name: lift\n    initial_state: [0, 0, 95 deg, 180 deg, 0, 0, 0, 0]\n"
                           "    references:\n      - {target: [120 deg, 184.5 deg], at: 0}\n    duration: 30\n";
  for (const bool table : {true, false}) {
    if (kSanitized && !table) continue;
    const std::string text = yaml + (table ? "" : "compiler:\n  lyapunov: design_pitch\n") + "scenarios:\n" + lift;
    CompileReport report;
    const CompiledSite compiled = compile_site(parse_site(text, "heavy_lift.yaml"), report);
    const Artifact& a = compiled.artifact;
    EXPECT_EQ(a.lyapunov_scheme, table ? LyapunovScheme::pitch_table : LyapunovScheme::design_pitch);
    bool warned = false;
    for (const std::string& w : report.warnings) warned |= w.find("compiler.lyapunov: design_pitch") != std::string::npos;
    EXPECT_EQ(warned, !table) << "compile warns of the design pitch's P";
    ExplicitReferenceGovernor erg(a);
    const SimulationResult r = simulate(CraneModel{a.crane, PlantModel::exact}, a.controller(), *compiled.find_scenario("lift"), a.limits,
                                        compiled.simulation, &erg);
    ASSERT_FALSE(r.plant_failed) << r.failure;
    if (table) {
      EXPECT_TRUE(r.violations.empty()) << r.violations.size() << " violations with the table";
      EXPECT_TRUE(r.references.at(0).reached);
    } else {
      EXPECT_FALSE(r.violations.empty()) << "the design pitch's P kept the ground (the reason for the default is gone)";
    }
  }
}

// Per load case (docs/erg.md, "Lyapunov sets per load case"): the paper's site declaring 0.5 ..
// 1.5 x its payload measured to 5 % gets one design_pitch table per case, its node's P common to
// the case's loops (its gain with every true payload it stands for) and certified over its
// interval for each, where the nominal payload's P is not; the margin with a case selected is
// the one of that case's P; a stripped or edited table is refused.
TEST(LyapunovSets, EveryLoadCaseHasItsOwnCertifiedOnItsLoop) {
  Site site = testing::payload_paper_site_description();  // the scheme of one node per case
  CompileReport report;
  const CompiledSite compiled = compile_site(site, report);
  const Artifact& a = compiled.artifact;
  ASSERT_GT(a.load_cases.size(), 1u);
  ASSERT_EQ(a.lyapunov_tables.size(), a.load_cases.size());
  EXPECT_EQ(a.lyapunov_scheme, LyapunovScheme::design_pitch);
  std::vector<const LinearConstraint*> sample;
  for (const LinearConstraint& c : a.constraints) sample.push_back(&c);
  for (std::size_t i = 0; i < a.edges.size(); i += 25) sample.push_back(&a.edges[i]);
  int nominal_fails = 0;
  for (std::size_t k = 0; k < a.load_cases.size(); ++k) {
    const LyapunovTable& t = a.lyapunov_tables[k];
    ASSERT_EQ(t.nodes.size(), 1u);
    const LyapunovNode& n = t.nodes.front();
    EXPECT_EQ(n.pitch, a.design_pitch);
    EXPECT_GT(n.certified[1] - n.certified[0], 1.5 * kDeg) << "case " << k;
    // Every true payload of the case: the three the compiler designs and certifies for
    // (load_case_loop_payloads: design, lightest, heaviest), and six more between them.
    const std::vector<double> designed = a.load_case_loop_payloads(k);
    ASSERT_EQ(designed.size(), 3u);
    std::vector<double> payloads = designed;
    for (int i = 1; i <= 6; ++i) payloads.push_back(designed[1] + (designed[2] - designed[1]) * i / 7.0);
    for (const double m : payloads) {
      const Controller loop = a.load_case_loop(k, m);
      for (int j = 0; j <= 4; ++j) {
        const double theta = n.certified[0] + (n.certified[1] - n.certified[0]) * j / 4;
        const Eigen::MatrixXd A = closed_loop(loop, theta);
        for (const LinearConstraint* c : sample) {
          const Eigen::MatrixXd P = node_P(t, n, c->beta, 4);
          ASSERT_LT(largest_eigenvalue(A.transpose() * P + P * A), 0.0)
              << c->name << ", case " << k << ", true payload " << m << " kg, pitch " << theta / kDeg;
          ASSERT_NEAR(c->beta.dot(P.ldlt().solve(Eigen::VectorXd(c->beta))), 1.0, 1e-9);
        }
      }
    }
    // The nominal payload's P (the constraints' own) at the design pitch, on this case's loop.
    const Eigen::MatrixXd A = closed_loop(a.load_case_loop(k, designed[0]), a.design_pitch);
    for (const LinearConstraint* c : sample)
      if (!(largest_eigenvalue(A.transpose() * Eigen::MatrixXd(c->P) + Eigen::MatrixXd(c->P) * A) < 0.0)) ++nominal_fails;
  }
  std::printf("the nominal payload's P certify no decrease at the design pitch %d times of %zu (case, constraint)\n", nominal_fails,
              sample.size() * a.load_cases.size());
  EXPECT_GT(nominal_fails, 0);

  ConstraintSet set(a);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pitch(a.limits.theta3_min, a.limits.theta3_max), yaw(-2.0, 2.0);
  for (const std::size_t k : {std::size_t{0}, a.load_cases.size() / 2, a.load_cases.size() - 1}) {
    set.select_load_case(k);
    const LyapunovTable& t = a.lyapunov_tables[k];
    for (int s = 0; s < (kSanitized ? 50 : 500); ++s) {
      std::normal_distribution<double> error(0.0, s % 10 == 0 ? 0.3 : 0.02);
      const Vector2 v(pitch(rng), yaw(rng));
      Vector8 x = equilibrium_state(v);
      for (int i = 0; i < 8; ++i) x(i) += error(rng);
      const double expected = brute_force_margin(a, x, v, [&](const LinearConstraint& c) { return node_P(t, t.nodes.front(), c.beta, 4); });
      int limiting = -1;
      ConstraintSet::Evaluated evaluated;
      ASSERT_NEAR(set.margin(x, v, limiting, evaluated), expected, 1e-8 * (1.0 + std::abs(expected))) << "case " << k;
    }
  }

  const std::string text = serialize_compiled_site(compiled);
  // `edit` gets the artifact's lyapunov object and the whole artifact.
  auto refusal = [&](const std::function<void(json&, json&)>& edit) {
    json j = json::parse(text);
    edit(j["lyapunov"], j);
    j.erase("payload_hash");
    j["payload_hash"] = content_hash(j.dump());
    CompiledSite out;
    std::string message;
    return parse_compiled_site(j.dump(1), "edited.json", out, message) ? std::string("accepted") : message;
  };
  EXPECT_EQ(refusal([](json&, json&) {}), "accepted");
  EXPECT_NE(refusal([](json& l, json&) {
              l.erase("scheme");
              l.erase("keys");
              l.erase("load_cases");
            }).find("edited.json: lyapunov.load_cases: missing"),
            std::string::npos);
  EXPECT_NE(refusal([](json& l, json&) { l["load_cases"].erase(l["load_cases"].begin()); }).find("edited.json: lyapunov.load_cases: must have one table per"),
            std::string::npos);
  EXPECT_NE(refusal([](json& l, json&) {
              json& Q = l["load_cases"][3]["nodes"][0]["Q"][0];
              for (std::size_t r = 0; r < Q.size(); ++r)
                for (std::size_t c = 0; c < Q.size(); ++c) Q[r][c] = r == c ? 0.5 : 0.0;
            }).find("edited.json: lyapunov.load_cases[3].nodes[0].Q[0]: does not certify a decrease"),
            std::string::npos);
  EXPECT_NE(refusal([](json& l, json&) { l["load_cases"][2]["nodes"][0]["pitch"] = l["load_cases"][2]["nodes"][0]["certified"][1]; })
                .find("edited.json: lyapunov.load_cases[2].nodes: lyapunov.scheme design_pitch: must be one node, at controller.design_pitch"),
            std::string::npos);
  // A load cell claimed a little worse than compiled for (session 9's red team: accepted before
  // the tables were certified for each case's lightest and heaviest true payload).
  EXPECT_NE(refusal([](json&, json& j) { j["controller"]["payload_accuracy"] = 0.055; }).find("does not certify a decrease"),
            std::string::npos);
}

void expect_safe_and_reached(const SimulationResult& r, const Artifact& a) {
  EXPECT_FALSE(r.plant_failed) << r.failure;
  for (const ViolationEvent& v : r.violations) ADD_FAILURE() << v.name << " violated from " << v.start << " to " << v.end << " s";
  EXPECT_LE(r.peak_theta1, a.limits.swing_limit);
  EXPECT_LE(r.peak_theta2, a.limits.swing_limit);
  ASSERT_EQ(r.references.size(), 2u);
  for (const ReferenceOutcome& o : r.references) EXPECT_TRUE(o.reached) << o.target.transpose();
}

// The paper's scenario with the table: both references, no violation (33.41 s and 11.25 s
// measured, against 34.66 s and 11.61 s with the design-pitch P); with integral action too, whose
// shapes are the augmented loop's 5 x 5 blocks.
TEST(PitchTable, ThePaperScenarioIsSafeWithItWithAndWithoutIntegralAction) {
  for (const std::string& controller : {std::string(), std::string("  integral: {enabled: true}\n")}) {
    if (kSanitized && !controller.empty()) continue;
    const CompiledSite compiled = table_site(controller);
    const Artifact& a = compiled.artifact;
    ASSERT_EQ(a.lyapunov_tables.size(), 1u);
    EXPECT_EQ(a.lyapunov_tables[0].nodes.front().Q.front().rows(), controller.empty() ? 4 : 5);
    ExplicitReferenceGovernor erg(a);
    Scenario scenario = *compiled.find_scenario("paper");
    if (kSanitized) scenario.duration = std::min(scenario.duration, 15.0);
    const SimulationResult r = simulate(CraneModel{a.crane, PlantModel::exact}, a.controller(), scenario, a.limits, compiled.simulation, &erg);
    if (kSanitized) {
      EXPECT_FALSE(r.plant_failed) << r.failure;
      EXPECT_TRUE(r.violations.empty());
      continue;
    }
    expect_safe_and_reached(r, a);
    std::printf("%s: reference 1 after %.2f s, reference 2 after %.2f s, peak swing %.2f deg\n", controller.empty() ? "plain" : "integral",
                r.references[0].time_to_within, r.references[1].time_to_within, std::max(r.peak_theta1, r.peak_theta2) / kDeg);
  }
}

}  // namespace
}  // namespace boomgov
