#include "boomgov/simulation/compiled_site.hpp"

#include <cstdio>
#include <set>
#include <utility>

#include "boomgov/runtime/artifact_fields.hpp"
#include "boomgov/runtime/files.hpp"
#include "boomgov/runtime/parameter_ranges.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

using nlohmann::json;
using namespace artifact_fields;

json scenario_json(const Scenario& s) {
  json refs = json::array();
  for (const ReferenceCommand& r : s.references) {
    json j = {{"target", vector_json<2>(r.target)}};
    if (r.trigger == ReferenceTrigger::at_time) j["at"] = r.time;
    else j["after_settled"] = true;
    refs.push_back(j);
  }
  json out = {{"name", s.name}, {"initial_state", vector_json<8>(s.initial_state)}, {"references", refs}, {"duration", s.duration}};
  if (s.payload > 0.0) out["payload"] = s.payload;  // absent: the nominal payload
  return out;
}

Scenario scenario(const json& j, const std::string& path) {
  Scenario s;
  s.name = text(j, "name", path);
  s.initial_state = vector<8>(at(j, "initial_state", path), join(path, "initial_state"));
  s.duration = number(j, "duration", path);
  if (j.contains("payload")) s.payload = number(j, "payload", path);
  const json& refs = array(j, "references", path);
  for (std::size_t i = 0; i < refs.size(); ++i) {
    const std::string rp = join(path, "references[" + std::to_string(i) + "]");
    ReferenceCommand r;
    r.target = vector<2>(at(refs[i], "target", rp), join(rp, "target"));
    if (refs[i].contains("at")) {
      r.trigger = ReferenceTrigger::at_time;
      r.time = number(refs[i], "at", rp);
    } else {
      r.trigger = ReferenceTrigger::after_settled;
    }
    s.references.push_back(r);
  }
  return s;
}

// ---- validation: what no compiler run could have written ----

void check_settings(const SimulationSettings& s) {
  positive(s.reach_tolerance, "simulation.reach_tolerance");
  positive(s.settle_swing, "simulation.settle_swing");
  nonnegative(s.settle_hold, "simulation.settle_hold");
}

// Every start and target inside the pitch limits and the yaw constraints (validated already).
void check_scenarios(const std::vector<Scenario>& scenarios, const Artifact& a) {
  double yaw_min = -1e300, yaw_max = 1e300;
  for (const LinearConstraint& c : a.constraints) {
    if (c.kind == ConstraintKind::yaw_min) yaw_min = -c.d;
    if (c.kind == ConstraintKind::yaw_max) yaw_max = c.d;
  }
  const SafetyLimits constrained = a.constrained_limits();  // the compiler admits no point outside them
  std::set<std::string> names;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const Scenario& sc = scenarios[s];
    const std::string field = indexed("scenarios", s);
    std::vector<std::pair<std::string, Vector2>> points{{".initial_state", sc.initial_state.segment<2>(2)}};
    for (std::size_t r = 0; r < sc.references.size(); ++r) points.push_back({indexed(".references", r) + ".target", sc.references[r].target});
    for (const auto& [where, p] : points)
      if (!within(p(0), constrained.theta3_min, constrained.theta3_max) || !within(p(1), yaw_min, yaw_max))
        refuse(field + where, "lies outside the pitch or yaw limits");
    if (sc.name.empty() || !names.insert(sc.name).second) refuse(field + ".name", "must be a non-empty, unique name");
    positive(sc.duration, field + ".duration");
    if (sc.payload != 0.0 && a.check_payload(sc.payload, 0.0) != PayloadStatus::ok)
      refuse(field + ".payload", "must lie inside the load cases' payload range");
    if (sc.references.empty() || sc.references.front().trigger != ReferenceTrigger::at_time)
      refuse(field + ".references", "must be a non-empty list whose first reference has a time");
    double last = 0.0;
    for (std::size_t r = 0; r < sc.references.size(); ++r) {
      const ReferenceCommand& ref = sc.references[r];
      if (ref.trigger != ReferenceTrigger::at_time) continue;
      if (ref.time < last || ref.time > sc.duration)
        refuse(field + indexed(".references", r) + ".at", "times must not decrease and lie within the duration");
      last = ref.time;
    }
  }
}

}  // namespace

std::string serialize_compiled_site(const CompiledSite& site, const SecretKey* signing_key) {
  const SimulationSettings& s = site.simulation;
  json sections;
  sections["simulation"] = {{"record_every", s.record_every}, {"reach_tolerance", s.reach_tolerance},
                            {"settle_swing", s.settle_swing}, {"settle_hold", s.settle_hold}};
  sections["scenarios"] = json::array();
  for (const Scenario& sc : site.scenarios) sections["scenarios"].push_back(scenario_json(sc));
  return serialize_artifact(site.artifact, sections, signing_key);
}

bool parse_compiled_site(const std::string& text_in, const std::string& path, CompiledSite& out, std::string& error,
                         const PublicKey* trusted_key) {
  CompiledSite parsed;
  if (!parse_artifact(text_in, path, parsed.artifact, error, trusted_key)) return false;
  try {
    // parse_artifact has checked the text: well formed, not too deep, its hash and signature.
    const json j = json::parse(text_in);
    const json& s = at(j, "simulation", "");
    SimulationSettings& settings = parsed.simulation;
    settings.timing = parsed.artifact.timing;
    settings.record_every = whole(s, "record_every", "simulation", 1, ranges::kMaxStepsPerPeriod);
    settings.reach_tolerance = number(s, "reach_tolerance", "simulation");
    settings.settle_swing = number(s, "settle_swing", "simulation");
    settings.settle_hold = number(s, "settle_hold", "simulation");
    const json& scenarios = array(j, "scenarios", "");
    for (std::size_t i = 0; i < scenarios.size(); ++i) parsed.scenarios.push_back(scenario(scenarios[i], indexed("scenarios", i)));
    check_settings(settings);
    check_scenarios(parsed.scenarios, parsed.artifact);
  } catch (const FieldError& e) {
    error = path + ": " + e.field + ": " + e.problem;
    return false;
  } catch (const std::exception& e) {
    error = path + ": not a valid artifact: " + e.what();
    return false;
  }
  out = std::move(parsed);
  return true;
}

bool load_compiled_site(const std::string& path, CompiledSite& out, std::string& error, const PublicKey* trusted_key) {
  std::string text;
  if (!read_regular_file(path, "artifact", kMaxArtifactBytes, text, error)) return false;
  return parse_compiled_site(text, path, out, error, trusted_key);
}

}  // namespace boomgov
