// libFuzzer target: parse_compiled_site (the runtime's parse_artifact, then the simulator's
// sections) never throws; what it accepts serialises and parses again and
// is semantically valid by a check written independently of the loader's validator (P by its
// eigenvalues, polygons by where their vertices lie, not by the validator's turn test).
// Raw bytes almost never carry a matching payload_hash, so a JSON object is also re-sealed with
// its true hash and parsed again: that reaches the field checks and the semantic validation
// behind the integrity check.
#include <Eigen/Eigenvalues>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/content_hash.hpp"
#include "boomgov/runtime/parameter_ranges.hpp"
#include "boomgov/simulation/compiled_site.hpp"

namespace {

using namespace boomgov;

void require(bool ok) {
  if (!ok) std::abort();
}

// What the compiler writes (docs/formats.md, "What is validated on load"), restated.
void require_semantically_valid(const Artifact& a) {
  const SafetyLimits& l = a.limits;
  require(a.erg.k > 0 && a.erg.eta > 0 && a.erg.delta > 0 && a.erg.zeta > a.erg.delta);
  require(a.timing.plant_step >= ranges::kPlantStepMin && a.timing.plant_step <= ranges::kPlantStepMax);
  require(l.swing_limit > 0 && l.swing_limit < ranges::kSwingMax);
  require(l.theta3_min > 0 && l.theta3_max < ranges::kPitchMax && l.theta3_min < l.theta3_max);
  require(a.crane.boom_length > 0 && a.crane.rope_length > 0 && a.crane.payload_mass > 0 && a.crane.gravity > 0);
  for (const auto* list : {&a.constraints, &a.edges})
    for (const LinearConstraint& c : *list) {
      const Eigen::SelfAdjointEigenSolver<Matrix8> eigen(c.P);
      require(eigen.info() == Eigen::Success && eigen.eigenvalues().minCoeff() > 0.0);
    }
  // The limits' constraints: pitch both ways, yaw both ways, swing four ways.
  int pitch = 0, yaw = 0, swing = 0;
  for (const LinearConstraint& c : a.constraints) {
    pitch += (c.kind == ConstraintKind::pitch_min && c.beta(2) == -1.0 && c.d == -l.theta3_min) + (c.kind == ConstraintKind::pitch_max && c.beta(2) == 1.0 && c.d == l.theta3_max);
    yaw += c.kind == ConstraintKind::yaw_min || c.kind == ConstraintKind::yaw_max;
    swing += c.kind == ConstraintKind::swing && std::abs(c.d - l.swing_limit) <= 1e-9;
  }
  require(pitch == 2 && yaw == 2 && swing == 4);
  // A convex polygon lies on the inner side of each of its edges' lines: beta . v_j >= d.
  std::vector<int> uses(a.edges.size(), 0);
  for (const PolygonConstraint& p : a.polygons) {
    require(p.vertices.size() >= 3 && p.edges.size() == p.vertices.size());
    for (const int e : p.edges) {
      ++uses[static_cast<std::size_t>(e)];
      const LinearConstraint& c = a.edges[static_cast<std::size_t>(e)];
      for (const Vector2& v : p.vertices) require(c.beta(2) * v(0) + c.beta(3) * v(1) >= c.d - 1e-6);
    }
  }
  for (const int u : uses) require(u == 1);
  // Every box of the limits has its record, and a record within reach is embedded.
  require(a.obstacles.size() == l.boxes.size());
  for (const ObstacleRecord& o : a.obstacles) {
    if (o.dropped) continue;
    bool embedded = false;
    for (const PolygonConstraint& p : a.polygons)
      for (const std::string& name : p.obstacles) embedded = embedded || name == o.box.name;
    require(embedded);
  }
}

void parse_and_round_trip(const std::string& text) {
  CompiledSite site;
  std::string error;
  if (!parse_compiled_site(text, "fuzz.json", site, error)) {
    require(!error.empty());  // a refusal always says why
    return;
  }
  require_semantically_valid(site.artifact);
  CompiledSite again;
  require(parse_compiled_site(serialize_compiled_site(site), "again.json", again, error));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  parse_and_round_trip(text);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_object()) {
    j.erase("payload_hash");
    j.erase("signature");  // a re-sealed payload no longer carries its signature
    j["payload_hash"] = content_hash(j.dump());
    parse_and_round_trip(j.dump());
  }
  return 0;
}
