// Semantic validation on load and signatures (docs/formats.md, "Trust"): hostile edits that are
// re-sealed with a true payload_hash are refused with one line naming the file and the field; a
// signed artifact loads only with its key; whatever the compiler writes is accepted.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "boomgov/campaign/campaign.hpp"
#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/artifact.hpp"
#include "boomgov/simulation/compiled_site.hpp"
#include "boomgov/runtime/content_hash.hpp"
#include "boomgov/runtime/signature.hpp"
#include "boomgov/runtime/units.hpp"

#include "paper_artifact.hpp"

namespace boomgov {
namespace {

using nlohmann::json;
using testing::paper_artifact;

json paper_json() { return json::parse(serialize_compiled_site(testing::paper_site())); }

// What an attacker's ten lines do: edit, then recompute the FNV hash over the payload.
std::string reseal(json j) {
  j.erase("payload_hash");
  j.erase("signature");
  j["payload_hash"] = content_hash(j.dump());
  return j.dump(1);
}

// The refusal for a re-sealed edit: one line, naming the file and `field`.
std::string refusal(const std::string& text, const PublicKey* key = nullptr) {
  CompiledSite out;
  std::string error;
  if (parse_compiled_site(text, "edited.json", out, error, key)) return "accepted";
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_EQ(error.rfind("edited.json: ", 0), 0u) << error;
  return error;
}

#define EXPECT_REFUSED(text, what) EXPECT_NE(refusal(text).find(what), std::string::npos) << refusal(text)

TEST(ArtifactValidation, TheCompiledArtifactIsAccepted) {
  Artifact out;
  std::string error;
  EXPECT_TRUE(parse_artifact(reseal(paper_json()), "a.json", out, error)) << error;
}

// The validator must accept whatever the compiler writes: every site of sites/ (the scanned one
// is covered by test_artifact_trust_cli) and random campaign sites, as compiled and tightened
// (a load radius, a smaller swing and pitch range).
TEST(ArtifactValidation, EveryCompiledSiteIsAccepted) {
  std::vector<Site> sites;
  for (const char* name : {"mason_wall", "building_corner", "screen_wall", "yard_behind"})
    sites.push_back(load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/" + name + ".yaml"));
#ifdef BOOMGOV_SANITIZED
  const int random_sites = 2;
#else
  const int random_sites = 6;
#endif
  for (int seed = 1; seed <= random_sites; ++seed) {
    const Site site = campaign::random_site(static_cast<std::uint64_t>(seed), 1, 8);
    Site declared = site;  // half of them declare wind, noise and a rope tolerance: tightened constraints
    declared.uncertainty = {.wind_mean = 0.4, .wind_gust = 0.1, .noise_angle = 0.002, .rope_tolerance = 0.05};
    sites.push_back(seed % 2 ? site : declared);
  }
  int compiled = 0;
  for (const Site& site : sites) {
    CompileReport report;
    CompiledSite artifact;
    try {
      artifact = compile_site(site, report);
    } catch (const InputError&) {
      continue;  // a random site the compiler refuses has no artifact to load
    }
    ++compiled;
    CompiledSite out;
    std::string error;
    EXPECT_TRUE(parse_compiled_site(serialize_compiled_site(artifact), site.name + ".json", out, error)) << error;
  }
  EXPECT_GE(compiled, 4 + random_sites / 2);
}

// A site whose load cases leave the top of the pitch range uncertified: the compiler holds v
// inside with a stability_max constraint, which the validator must know (red team, session 6:
// such an artifact compiled and was then refused on load). Its bound is the highest certified
// pitch; moved, it is refused.
TEST(ArtifactValidation, TheCertifiedPitchConstraintsAreAccepted) {
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.obstacles.clear();
  site.payload = {3.5, 3.5, 0.2, true};  // measured to 20 %: the gap around 90 deg widens
  Scenario& scenario = site.scenarios.at(0);
  scenario.initial_state(2) = 50.0 * kDeg;
  scenario.references = {{Vector2(40.0 * kDeg, 90.0 * kDeg), ReferenceTrigger::at_time, 0.0}};
  CompileReport report;
  const CompiledSite compiled = compile_site(site, report);
  json j = json::parse(serialize_compiled_site(compiled));
  int index = -1;
  for (std::size_t i = 0; i < j["constraints"].size(); ++i)
    if (j["constraints"][i]["kind"] == "stability_max") index = static_cast<int>(i);
  ASSERT_GE(index, 0) << "the site no longer needs a stability_max constraint";
  EXPECT_EQ(refusal(reseal(j)), "accepted");
  j["constraints"][index]["d"] = j["constraints"][index]["d"].get<double>() + 0.05;
  EXPECT_REFUSED(reseal(j), ".d: must be");
}

TEST(ArtifactValidation, NegatedLyapunovMatricesAreRefused) {
  json j = paper_json();
  for (const char* list : {"constraints", "edges"})
    for (json& c : j[list])
      for (json& row : c["P"])
        for (json& v : row) v = -v.get<double>();
  EXPECT_REFUSED(reseal(j), "edited.json: constraints[0].P: must be positive definite");
  // Positive definite but not normalised (beta^T P^-1 beta = 1) is refused too.
  json k = paper_json();
  for (json& row : k["constraints"][0]["P"])
    for (json& v : row) v = 4.0 * v.get<double>();
  EXPECT_REFUSED(reseal(k), "constraints[0].P: must be normalised");
}

// Issue 12's red team: K negated (fixed and scheduled), re-sealed, was accepted and the plant
// left its domain 0.14 s into the run. The gain must stabilise its certified pitch range.
TEST(ArtifactValidation, ADestabilisingGainIsRefused) {
  json j = paper_json();
  auto negate = [](json& K) {
    for (json& row : K)
      for (json& v : row) v = -v.get<double>();
  };
  negate(j["controller"]["load_cases"][0]["K"]);
  for (json& node : j["controller"]["load_cases"][0]["gain_schedule"]) negate(node["K"]);
  EXPECT_REFUSED(reseal(j), "edited.json: controller.load_cases[0].certified_pitch[0]: the gain does not stabilise the loop at pitch");
}

TEST(ArtifactValidation, NumbersOutsideTheSiteRangesAreRefused) {
  auto edited = [](const char* section, const char* key, double value) {
    json j = paper_json();
    j[section][key] = value;
    return reseal(j);
  };
  EXPECT_REFUSED(edited("limits", "swing", 3.0), "edited.json: limits.swing: must lie in (0, 0.5) rad, got 3");
  EXPECT_REFUSED(edited("erg", "k", -30.0), "edited.json: erg.k: must be positive, got -30");
  EXPECT_REFUSED(edited("erg", "k", 400.0), "edited.json: erg.k: must be at most 100, got 400");
  EXPECT_REFUSED(edited("erg", "zeta", 0.05), "edited.json: erg.zeta: must exceed erg.delta");
  EXPECT_REFUSED(edited("simulation", "plant_step", 1e-9), "edited.json: simulation.plant_step: must lie in [1e-06, 0.1] s, got 1e-09");
  EXPECT_REFUSED(edited("simulation", "governor_every", 1e300), "simulation.governor_every: must be a whole number");
  EXPECT_REFUSED(edited("simulation", "control_every", 3.0), "simulation.governor_every: must be a whole multiple of control_every");
  EXPECT_REFUSED(edited("crane", "rope_length", 0.0), "crane.rope_length: must be positive");
  EXPECT_REFUSED(edited("limits", "theta3_max", 4.0), "limits.theta3_min: the pitch range");
}

// The predictive margin's terminal level sets certify the time after its horizon only where P
// certifies the loop at v (docs/erg.md, "Predictive margin"): an artifact of the design pitch's
// P switched to it is refused, as the compiler refuses the site (SiteLoader).
TEST(ArtifactValidation, ThePredictiveMarginNeedsThePitchTable) {
  json j = json::parse(serialize_compiled_site(testing::design_pitch_paper_site()));
  j["erg"]["margin"] = "predictive";
  j["erg"]["horizon"] = 2.5;
  EXPECT_REFUSED(reseal(j), "edited.json: erg.margin: predictive needs lyapunov.scheme pitch_table");
}

TEST(ArtifactValidation, StandardConstraintsMustMatchTheLimits) {
  json j = paper_json();
  // A wider swing limit written into the constraints only: the run checks one, the governor the other.
  for (json& c : j["constraints"])
    if (c["kind"] == "swing") c["d"] = 0.4;
  EXPECT_REFUSED(reseal(j), ".d: must be 0.0872665 (from limits), got 0.4");
  json k = paper_json();
  json kept = json::array();
  for (const json& c : k["constraints"])
    if (c["kind"] != "pitch_max") kept.push_back(c);
  k["constraints"] = kept;
  EXPECT_REFUSED(reseal(k), "edited.json: constraints: the 'pitch_max' constraint is missing");
  json g = paper_json();  // the paper site has a ground: its constraint follows from ground_z
  g["limits"]["ground_z"] = -2.0;
  EXPECT_REFUSED(reseal(g), "must be");
}

// The file spells a constraint's kind, the runtime reads it into ConstraintKind: a name it does not
// know is refused where it is read, with the field; one it knows in the wrong list is refused too.
TEST(ArtifactValidation, UnknownConstraintKindsAreRefused) {
  json j = paper_json();
  j["constraints"][2]["kind"] = "stability";
  EXPECT_REFUSED(reseal(j), "edited.json: constraints[2].kind: 'stability' is not a constraint kind (pitch_min, pitch_max, ground, "
                            "ballast_ground, yaw_min, yaw_max, swing, stability_min, stability_max, edge)");
  json e = paper_json();
  e["edges"][0]["kind"] = "Edge";
  EXPECT_REFUSED(reseal(e), "edited.json: edges[0].kind: 'Edge' is not a constraint kind");
  json w = paper_json();
  w["edges"][0]["kind"] = "swing";
  EXPECT_REFUSED(reseal(w), "edited.json: edges[0].kind: must be 'edge'");
  json s = paper_json();
  s["constraints"][0]["kind"] = "edge";
  EXPECT_REFUSED(reseal(s), "edited.json: constraints[0]: kind 'edge' with this beta is not a constraint the compiler writes");
}

TEST(ArtifactValidation, StrippedPolygonsAndBoxesAreRefused) {
  json j = paper_json();
  j["polygons"] = json::array();
  EXPECT_REFUSED(reseal(j), "edited.json: edges[0]: belongs to no polygon");
  j["edges"] = json::array();
  EXPECT_REFUSED(reseal(j), "' is within reach but no polygon embeds it");
  j["limits"]["boxes"] = json::array();
  EXPECT_REFUSED(reseal(j), "edited.json: obstacles: must hold one record per box of limits.boxes (0), has 3");
  // Everything stripped consistently is an artifact of a site without obstacles: semantically
  // valid, so only a signature tells it from the compiled one (SignedArtifactsLoadOnlyWithTheirKey).
  j["obstacles"] = json::array();
  EXPECT_EQ(refusal(reseal(j)), "accepted");
}

TEST(ArtifactValidation, PolygonsMustBeConvexAndCarryTheirEdges) {
  json j = paper_json();
  json& poly = j["polygons"][0];
  const std::size_t n = poly["vertices"].size();
  ASSERT_GE(n, 3u);
  // Pull vertex 1 to the centroid: a reflex vertex. Its two edges are rewritten to match, so
  // only the shape is wrong.
  double cx = 0, cy = 0;
  for (const json& v : poly["vertices"]) cx += v[0].get<double>() / n, cy += v[1].get<double>() / n;
  poly["vertices"][1] = {cx, cy};
  for (const std::size_t i : {std::size_t{0}, std::size_t{1}}) {
    const json& p = poly["vertices"][i];
    const json& q = poly["vertices"][(i + 1) % n];
    const double tx = q[0].get<double>() - p[0].get<double>(), ty = q[1].get<double>() - p[1].get<double>();
    const double norm = std::hypot(tx, ty);
    json& e = j["edges"][poly["edges"][i].get<std::size_t>()];
    e["beta"][2] = -ty / norm;
    e["beta"][3] = tx / norm;
    e["d"] = (-ty * p[0].get<double>() + tx * p[1].get<double>()) / norm;
  }
  EXPECT_REFUSED(reseal(j), "edited.json: polygons[0].vertices: not convex and counter-clockwise");
  // A half-plane moved off its edge (the polygon shrinks on the governor's side).
  json k = paper_json();
  const std::size_t e0 = k["polygons"][0]["edges"][0].get<std::size_t>();
  k["edges"][e0]["d"] = k["edges"][e0]["d"].get<double>() + 0.1;
  EXPECT_REFUSED(reseal(k), "edited.json: edges[" + std::to_string(e0) + "]: is not the half-plane of polygons[0]'s edge 0");
  // Reversed (clockwise) vertices.
  json r = paper_json();
  json reversed = json::array();
  for (auto it = r["polygons"][0]["vertices"].rbegin(); it != r["polygons"][0]["vertices"].rend(); ++it) reversed.push_back(*it);
  r["polygons"][0]["vertices"] = reversed;
  EXPECT_REFUSED(reseal(r), "polygons[0].vertices: not convex and counter-clockwise");
}

TEST(ArtifactValidation, InflatedBoxesFollowTheSwingMargin) {
  json j = paper_json();
  j["obstacles"][0]["inflated"]["max"][0] = j["obstacles"][0]["box"]["max"][0];  // no swing margin on the wall's far side
  EXPECT_REFUSED(reseal(j), "edited.json: obstacles[0].inflated: must be the box grown by the swing margin");
}

TEST(ArtifactValidation, SignedArtifactsLoadOnlyWithTheirKey) {
  KeyPair key, other;
  std::string error;
  ASSERT_TRUE(generate_key_pair(key, error) && generate_key_pair(other, error)) << error;
  const std::string signed_text = serialize_compiled_site(testing::paper_site(), &key.secret_key);
  Artifact out;
  EXPECT_TRUE(parse_artifact(signed_text, "a.json", out, error, &key.public_key)) << error;
  EXPECT_TRUE(parse_artifact(signed_text, "a.json", out, error)) << error;  // no key given: the hash and the validation only
  // The signed bytes are the payload the hash covers: an unsigned artifact is byte for byte the
  // same but for the signature block.
  json unsigned_json = json::parse(signed_text);
  unsigned_json.erase("signature");
  EXPECT_EQ(unsigned_json.dump(1) + "\n", serialize_compiled_site(testing::paper_site()));

  EXPECT_NE(refusal(serialize_compiled_site(testing::paper_site()), &key.public_key).find("edited.json: signature: missing: the artifact is unsigned"),
            std::string::npos);
  EXPECT_NE(refusal(signed_text, &other.public_key).find("edited.json: signature: made with key"), std::string::npos);
  // One bit of the signature flipped.
  json flipped = json::parse(signed_text);
  std::string value = flipped["signature"]["value"];
  value[5] = value[5] == '0' ? '1' : '0';
  flipped["signature"]["value"] = value;
  EXPECT_NE(refusal(flipped.dump(1), &key.public_key).find("edited.json: signature: does not verify with the trusted key"), std::string::npos);
  // The consistent strip of StrippedPolygonsAndBoxesAreRefused, re-sealed with the signature kept.
  json stripped = json::parse(signed_text);
  for (const char* list : {"polygons", "edges", "obstacles"}) stripped[list] = json::array();
  stripped["limits"]["boxes"] = json::array();
  const json signature = stripped["signature"];
  json resealed = json::parse(reseal(stripped));
  resealed["signature"] = signature;
  EXPECT_NE(refusal(resealed.dump(1), &key.public_key).find("signature: does not verify"), std::string::npos);
  // A malformed signature block is refused with or without a key.
  json bad = json::parse(signed_text);
  bad["signature"]["algorithm"] = "rsa";
  EXPECT_NE(refusal(bad.dump(1)).find("edited.json: signature: must be {algorithm: ed25519"), std::string::npos);
}

TEST(ArtifactValidation, KeysRoundTripThroughHex) {
  KeyPair key;
  std::string error;
  ASSERT_TRUE(generate_key_pair(key, error));
  PublicKey back{};
  const std::string text = public_key_text(key.public_key);
  EXPECT_EQ(text.rfind("boomgov-ed25519-public ", 0), 0u);
  EXPECT_TRUE(from_hex(text.substr(23, 64), back.data(), back.size()));
  EXPECT_EQ(back, key.public_key);
  EXPECT_FALSE(from_hex(text.substr(23, 63), back.data(), back.size()));
  EXPECT_FALSE(from_hex(std::string(64, 'g'), back.data(), back.size()));
}

}  // namespace
}  // namespace boomgov
