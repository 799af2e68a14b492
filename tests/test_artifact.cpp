// The artifact: compile -> serialise -> load gives identical constraints; corrupt, truncated,
// foreign, newer-schema and stale artifacts are refused with a clear message.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cctype>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/content_hash.hpp"
#include "boomgov/simulation/compiled_site.hpp"

#include "paper_artifact.hpp"

namespace boomgov {
namespace {

using testing::paper_artifact;

void expect_same(const LinearConstraint& a, const LinearConstraint& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.d, b.d);
  EXPECT_EQ(a.P, b.P);
  EXPECT_EQ(a.certified_pitch, b.certified_pitch);
}

TEST(Artifact, RoundTripKeepsEveryConstraintExactly) {
  const CompiledSite& site = testing::paper_site();
  const Artifact& a = site.artifact;
  CompiledSite parsed;
  std::string error;
  ASSERT_TRUE(parse_compiled_site(serialize_compiled_site(site), "a.json", parsed, error)) << error;
  const Artifact& b = parsed.artifact;
  ASSERT_EQ(a.constraints.size(), b.constraints.size());
  for (std::size_t i = 0; i < a.constraints.size(); ++i) expect_same(a.constraints[i], b.constraints[i]);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) expect_same(a.edges[i], b.edges[i]);
  ASSERT_EQ(a.polygons.size(), b.polygons.size());
  for (std::size_t i = 0; i < a.polygons.size(); ++i) {
    EXPECT_EQ(a.polygons[i].edges, b.polygons[i].edges);
    EXPECT_EQ(a.polygons[i].vertices, b.polygons[i].vertices);
    EXPECT_EQ(a.polygons[i].obstacles, b.polygons[i].obstacles);
    EXPECT_EQ(a.polygons[i].family, b.polygons[i].family);
  }
  ASSERT_EQ(a.body_images_list.size(), b.body_images_list.size());
  for (std::size_t i = 0; i < a.body_images_list.size(); ++i) {
    EXPECT_EQ(a.body_images_list[i].family, b.body_images_list[i].family);
    EXPECT_EQ(a.body_images_list[i].obstacle, b.body_images_list[i].obstacle);
    EXPECT_EQ(a.body_images_list[i].grown.min, b.body_images_list[i].grown.min);
  }
  EXPECT_EQ(a.bodies.boom_radius, b.bodies.boom_radius);
  EXPECT_EQ(a.body_images, b.body_images);
  ASSERT_EQ(a.load_cases.size(), b.load_cases.size());
  for (std::size_t i = 0; i < a.load_cases.size(); ++i) {
    EXPECT_EQ(a.load_cases[i].payload, b.load_cases[i].payload);
    EXPECT_EQ(a.load_cases[i].gain, b.load_cases[i].gain);
    EXPECT_EQ(a.load_cases[i].gain_schedule.gains, b.load_cases[i].gain_schedule.gains);
    EXPECT_EQ(a.load_cases[i].certified_pitch, b.load_cases[i].certified_pitch);
  }
  EXPECT_EQ(a.payload_accuracy, b.payload_accuracy);
  EXPECT_EQ(a.site_hash, b.site_hash);
  EXPECT_EQ(site.scenarios.size(), parsed.scenarios.size());
  EXPECT_EQ(site.simulation.record_every, parsed.simulation.record_every);
  EXPECT_EQ(a.timing.governor_every, b.timing.governor_every);
  EXPECT_EQ(a.limits.boxes.size(), b.limits.boxes.size());
  EXPECT_EQ(serialize_compiled_site(site), serialize_compiled_site(parsed));
}

// The paper's site: the boom reaches the wall and the mason (1.30 m and 1.66 m from the pivot,
// L = 2 m), so their boom images are embedded as a family of their own; the ballast arm
// (L1 = 0.5 m) and the brick (2.14 m) are out of reach.
TEST(Artifact, PaperSiteHasTheBoomFamily) {
  const Artifact& a = paper_artifact();
  std::size_t load = 0, boom = 0;
  for (const PolygonConstraint& p : a.polygons) (p.family == ImageFamily::load ? load : boom) += 1;
  EXPECT_EQ(load, 56u);
  EXPECT_GT(boom, 0u);
  for (const PolygonConstraint& p : a.polygons) EXPECT_TRUE(p.family == ImageFamily::load || p.family == ImageFamily::boom) << to_string(p.family);
  std::vector<std::string> reached;
  for (const BodyImageRecord& r : a.body_images_list) reached.push_back(to_string(r.family) + (" " + r.obstacle));
  EXPECT_EQ(reached, (std::vector<std::string>{"boom wall", "boom mason"}));
}

// A re-sealed artifact (valid hash) with a wrong family or body field is refused by name.
TEST(Artifact, BadBodyFieldsAreRefused) {
  const nlohmann::json good = nlohmann::json::parse(serialize_compiled_site(testing::paper_site()));
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& field) {
    nlohmann::json j = good;
    edit(j);
    j.erase("payload_hash");
    j["payload_hash"] = content_hash(j.dump());
    Artifact out;
    std::string error;
    EXPECT_FALSE(parse_artifact(j.dump(), "a.json", out, error)) << field;
    EXPECT_NE(error.find("a.json: " + field), std::string::npos) << error;
  };
  refused([](nlohmann::json& j) { j["polygons"][0]["family"] = "crane"; }, "polygons[0].family");
  refused([](nlohmann::json& j) { j.erase("bodies"); }, "bodies");
  refused([](nlohmann::json& j) { j["bodies"]["boom_radius"] = -0.1; }, "bodies.boom_radius");
  refused([](nlohmann::json& j) { j["bodies"]["embedded"] = 1; }, "bodies.embedded");
  refused([](nlohmann::json& j) { j["body_images"][0]["family"] = "load"; }, "body_images[0].family");
  refused([](nlohmann::json& j) { j["body_images"][0].erase("grown"); }, "body_images[0].grown");
}

// erg.margin travels only where it is predictive (with erg.horizon): a Lyapunov artifact has
// neither field, so its bytes, hash and signature are those of before the field existed.
TEST(Artifact, SafetyMarginKindRoundTripsAndUnknownKindsAreRefused) {
  const std::string plain = serialize_compiled_site(testing::paper_site());
  EXPECT_FALSE(nlohmann::json::parse(plain)["erg"].contains("margin"));
  EXPECT_FALSE(nlohmann::json::parse(plain)["erg"].contains("horizon"));
  // The predictive margin needs the pitch table (artifact validation): the paper's site compiled
  // with both, as a site asking for the predictive margin compiles.
  Site described = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  described.erg.margin = SafetyMarginKind::predictive;
  described.erg.horizon = 2.5;
  described.compiler.pitch_table = true;
  CompileReport report;
  const std::string text = serialize_compiled_site(compile_site(described, report));
  Artifact out;
  std::string error;
  ASSERT_TRUE(parse_artifact(text, "a.json", out, error)) << error;
  EXPECT_EQ(out.erg.margin, SafetyMarginKind::predictive);
  EXPECT_EQ(out.erg.horizon, 2.5);
  ASSERT_TRUE(parse_artifact(plain, "a.json", out, error)) << error;
  EXPECT_EQ(out.erg.margin, SafetyMarginKind::lyapunov);
  const nlohmann::json good = nlohmann::json::parse(text);
  auto refused = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& field, const std::string& problem) {
    nlohmann::json j = good;
    edit(j);
    j.erase("payload_hash");
    j["payload_hash"] = content_hash(j.dump());
    Artifact bad;
    EXPECT_FALSE(parse_artifact(j.dump(), "a.json", bad, error)) << field;
    EXPECT_NE(error.find("a.json: " + field + ": " + problem), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  };
  refused([](nlohmann::json& j) { j["erg"]["margin"] = "trajectory"; }, "erg.margin", "must be 'lyapunov' or 'predictive'");
  refused([](nlohmann::json& j) { j["erg"].erase("horizon"); }, "erg.horizon", "");
  refused([](nlohmann::json& j) { j["erg"]["horizon"] = 0.0; }, "erg.horizon", "must be positive");
  refused([](nlohmann::json& j) { j["erg"]["horizon"] = 1e3; }, "erg.horizon", "must span 1 to 20000 plant steps");
}

TEST(Artifact, TruncatedIsRefused) {
  const std::string text = serialize_compiled_site(testing::paper_site());
  Artifact out;
  std::string error;
  EXPECT_FALSE(parse_artifact(text.substr(0, text.size() / 2), "a.json", out, error));
  EXPECT_NE(error.find("a.json: not a valid artifact"), std::string::npos) << error;
}

// Found by fuzz_artifact_loader: 10^5 nested arrays overflowed the stack in the recursive
// serialisation behind the payload hash.
TEST(Artifact, DeeplyNestedJsonIsRefusedNotAStackOverflow) {
  const std::string text = "{\"format\": \"boomgov-artifact\", \"schema_version\": 1, \"x\": " +
                           std::string(100000, '[') + std::string(100000, ']') + "}";
  Artifact out;
  std::string error;
  EXPECT_FALSE(parse_artifact(text, "deep.json", out, error));
  EXPECT_NE(error.find("deep.json: not a valid artifact: nested deeper than"), std::string::npos) << error;
  // A real artifact is well inside the limit.
  EXPECT_TRUE(parse_artifact(serialize_compiled_site(testing::paper_site()), "a.json", out, error)) << error;
}

TEST(Artifact, CorruptNumberIsRefused) {
  std::string text = serialize_compiled_site(testing::paper_site());
  auto at = text.find("\"d\": ");
  ASSERT_NE(at, std::string::npos);
  while (!std::isdigit(static_cast<unsigned char>(text[at]))) ++at;
  text[at] = text[at] == '7' ? '3' : '7';  // still valid JSON, a different number
  Artifact out;
  std::string error;
  EXPECT_FALSE(parse_artifact(text, "a.json", out, error));
  EXPECT_NE(error.find("payload_hash"), std::string::npos) << error;
}

TEST(Artifact, NewerSchemaIsRefused) {
  std::string text = serialize_compiled_site(testing::paper_site());
  const std::string current = "\"schema_version\": " + std::to_string(kArtifactSchemaVersion);
  const std::string next = std::to_string(kArtifactSchemaVersion + 1);
  const auto at = text.find(current);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, current.size(), "\"schema_version\": " + next);
  Artifact out;
  std::string error;
  EXPECT_FALSE(parse_artifact(text, "a.json", out, error));
  EXPECT_NE(error.find("schema_version: " + next + " is newer"), std::string::npos) << error;
}

// Schema 7 keys the torque rows' P in the Lyapunov tables, whose torque rows a schema-6 file
// lacks (its torque P certified only around the design pitch): an older file is refused with a
// line that says to recompile.
TEST(Artifact, OlderSchemaIsRefused) {
  std::string text = serialize_compiled_site(testing::paper_site());
  const auto at = text.find("\"schema_version\": 7");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 19, "\"schema_version\": 6");
  Artifact out;
  std::string error;
  EXPECT_FALSE(parse_artifact(text, "old.json", out, error));
  EXPECT_NE(error.find("old.json: schema_version: 6 is older than this runtime supports (7): recompile the site"), std::string::npos)
      << error;
}

TEST(Artifact, ForeignJsonIsRefused) {
  Artifact out;
  std::string error;
  EXPECT_FALSE(parse_artifact("{\"hello\": 1}", "a.json", out, error));
  EXPECT_NE(error.find("format"), std::string::npos) << error;
  EXPECT_FALSE(load_artifact("/nonexistent.json", out, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

TEST(Artifact, ConstraintsAreNormalisedAndCertified) {
  const Artifact& a = paper_artifact();
  for (const auto* list : {&a.constraints, &a.edges})
    for (const LinearConstraint& c : *list) {
      EXPECT_NEAR(c.beta.dot(c.P.ldlt().solve(c.beta)), 1.0, 1e-9) << c.name;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix8>(c.P).eigenvalues().minCoeff(), 0.0) << c.name;
      // With the paper's K every P certifies the design point and nothing beyond 90 deg.
      EXPECT_LE(c.certified_pitch[0], a.design_pitch) << c.name;
      EXPECT_GE(c.certified_pitch[1], a.design_pitch) << c.name;
      EXPECT_LT(c.certified_pitch[1], 1.5707963267948966) << c.name;
    }
}

TEST(Artifact, PitchLimitLyapunovMatrixFollowsTheDecoupling) {
  // The linearisation decouples (theta1, theta3) from (theta2, theta4): P has no cross-block
  // terms, and where beta does not reach a block (the pitch limit's and the radial swing's
  // (theta2, theta4) block) that block is the same unconstrained shape, up to scale.
  const Artifact& a = paper_artifact();
  const int block1[4] = {0, 2, 4, 6}, block2[4] = {1, 3, 5, 7};
  auto second_block = [&](const LinearConstraint& c) {
    Eigen::Matrix4d P2;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) P2(i, j) = c.P(block2[i], block2[j]);
    return Eigen::Matrix4d(P2 / P2.norm());
  };
  const LinearConstraint* swing = nullptr;
  for (const LinearConstraint& c : a.constraints)
    if (c.name == "theta1 <= swing") swing = &c;
  ASSERT_NE(swing, nullptr);
  int checked = 0;
  for (const LinearConstraint& c : a.constraints) {
    if (c.kind != ConstraintKind::pitch_min && c.kind != ConstraintKind::pitch_max) continue;
    for (const int i : block1)
      for (const int j : block2) EXPECT_EQ(c.P(i, j), 0.0) << c.name;
    EXPECT_LT((second_block(c) - second_block(*swing)).norm(), 1e-9) << c.name;
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

}  // namespace
}  // namespace boomgov
