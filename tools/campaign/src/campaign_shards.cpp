#include "boomgov/campaign/campaign_shards.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "boomgov/runtime/artifact_fields.hpp"

namespace boomgov::campaign {
namespace {

using nlohmann::json;

// Every field of the settings but the shard: shards of one campaign agree on all of these.
json settings_json(const CampaignSettings& s) {
  json j = {{"seed", s.seed}, {"sites", s.sites}, {"first_site", s.first_site}, {"maneuvers_per_site", s.maneuvers_per_site},
          {"threads", s.threads}, {"min_boxes", s.min_boxes}, {"max_boxes", s.max_boxes}, {"duration", s.duration},
          {"pitch_min", s.pitch_min}, {"pitch_max", s.pitch_max}, {"mass_scale_min", s.mass_scale_min},
          {"mass_scale_max", s.mass_scale_max}, {"rope_scale_min", s.rope_scale_min}, {"rope_scale_max", s.rope_scale_max},
          {"wind", s.wind}, {"gust", s.gust}, {"noise_angle", s.noise_angle}, {"noise_rate", s.noise_rate},
          {"tighten_force", s.tighten_force}, {"tighten_noise", s.tighten_noise}, {"tighten_noise_rate", s.tighten_noise_rate}, {"tighten_rope", s.tighten_rope},
          {"torque_u3", s.torque_u3}, {"torque_u4", s.torque_u4},
          {"payload_accuracy", s.payload_accuracy}, {"payload_nominal", s.payload_nominal}, {"payload_unknown", s.payload_unknown},
          {"integral", s.integral}, {"predictive", s.predictive}, {"erg_k", s.erg_k}};
  // Only with the assisted governor: a plain campaign's shard file is the one it always was.
  if (s.assisted) j["governor"] = "assisted";
  if (!default_gust_band(s)) j["gust_band"] = {s.gust_band_lo, s.gust_band_hi};  // absent: the default band
  j["lyapunov"] = uses_pitch_table(s) ? "pitch_table" : "design_pitch";  // absent (before session 12): design_pitch
  return j;
}

// Threads change nothing in the rows (tests/test_campaign.cpp), so shards may differ in them.
json comparable(const CampaignSettings& s) {
  json j = settings_json(s);
  j.erase("threads");
  return j;
}

// Inside the reader a FieldError carries the field up to parse_shard_json (docs/api.md "Errors").
template <typename T>
T field(const json& j, const char* name, const char* where) {
  if (!j.is_object() || !j.contains(name)) throw FieldError{std::string(where) + "." + name, "missing"};
  try {
    return j.at(name).get<T>();
  } catch (const json::exception&) {
    throw FieldError{std::string(where) + "." + name, "not the expected type"};
  }
}

CampaignSettings parse_settings(const json& j) {
  CampaignSettings s;
  const char* w = "settings";
  s.seed = field<std::uint64_t>(j, "seed", w);
  s.sites = field<int>(j, "sites", w);
  s.first_site = field<int>(j, "first_site", w);
  s.maneuvers_per_site = field<int>(j, "maneuvers_per_site", w);
  s.threads = field<int>(j, "threads", w);
  s.min_boxes = field<int>(j, "min_boxes", w);
  s.max_boxes = field<int>(j, "max_boxes", w);
  s.duration = field<double>(j, "duration", w);
  s.pitch_min = field<double>(j, "pitch_min", w);
  s.pitch_max = field<double>(j, "pitch_max", w);
  s.mass_scale_min = field<double>(j, "mass_scale_min", w);
  s.mass_scale_max = field<double>(j, "mass_scale_max", w);
  s.rope_scale_min = field<double>(j, "rope_scale_min", w);
  s.rope_scale_max = field<double>(j, "rope_scale_max", w);
  s.wind = field<double>(j, "wind", w);
  s.gust = field<double>(j, "gust", w);
  s.noise_angle = field<double>(j, "noise_angle", w);
  s.noise_rate = field<double>(j, "noise_rate", w);
  s.tighten_force = field<double>(j, "tighten_force", w);
  s.tighten_noise = field<double>(j, "tighten_noise", w);
  s.tighten_noise_rate = field<double>(j, "tighten_noise_rate", w);
  s.tighten_rope = field<double>(j, "tighten_rope", w);
  s.torque_u3 = field<double>(j, "torque_u3", w);
  s.torque_u4 = field<double>(j, "torque_u4", w);
  s.payload_accuracy = field<double>(j, "payload_accuracy", w);
  s.payload_nominal = field<bool>(j, "payload_nominal", w);
  s.payload_unknown = field<bool>(j, "payload_unknown", w);
  s.integral = field<bool>(j, "integral", w);
  s.predictive = field<bool>(j, "predictive", w);
  s.erg_k = field<double>(j, "erg_k", w);
  if (j.contains("governor")) {
    if (field<std::string>(j, "governor", w) != "assisted") throw FieldError{"settings.governor", "expected \"assisted\" (absent: the plain ERG)"};
    s.assisted = true;
  }
  if (j.contains("gust_band")) {
    const auto band = field<std::vector<double>>(j, "gust_band", w);
    if (band.size() != 2) throw FieldError{"settings.gust_band", "expected [lo, hi] Hz"};
    s.gust_band_lo = band[0], s.gust_band_hi = band[1];
  }
  s.pitch_table = false;  // absent: a shard written before pitch_table was the default
  if (j.contains("lyapunov")) {
    const std::string scheme = field<std::string>(j, "lyapunov", w);
    if (scheme != "pitch_table" && scheme != "design_pitch")
      throw FieldError{"settings.lyapunov", "expected \"pitch_table\" or \"design_pitch\", got \"" + scheme + "\""};
    s.pitch_table = scheme == "pitch_table";
  }
  return s;
}

// One list of a record's fields, read and written alike; the assisted governor's only with it.
template <typename Record, typename Visit>
void each_field(Record& m, bool assisted, Visit&& visit) {
  visit("site", m.site), visit("maneuver", m.maneuver), visit("boxes", m.boxes), visit("seed", m.seed);
  visit("start_pitch", m.start_pitch), visit("start_yaw", m.start_yaw), visit("goal_pitch", m.goal_pitch);
  visit("goal_yaw", m.goal_yaw), visit("mass_scale", m.mass_scale), visit("rope_scale", m.rope_scale);
  visit("payload", m.payload), visit("payload_measured", m.payload_measured);
  visit("wind", m.wind), visit("gust", m.gust), visit("wind_direction", m.wind_direction), visit("ran", m.ran);
  visit("reached", m.reached), visit("time_to_goal", m.time_to_goal), visit("time_to_settled", m.time_to_settled);
  visit("stalled", m.stalled), visit("stalled_at", m.stalled_at), visit("stalled_pitch", m.stalled_pitch);
  visit("stalled_yaw", m.stalled_yaw), visit("stalled_constraint", m.stalled_constraint);
  visit("stall_reason", m.stall_reason);
  visit("plant_failed", m.plant_failed), visit("violations", m.violations), visit("violation_kinds", m.violation_kinds);
  visit("worst_swing", m.worst_swing), visit("worst_pitch", m.worst_pitch), visit("worst_obstacle", m.worst_obstacle);
  visit("worst_ground", m.worst_ground), visit("min_clearance", m.min_clearance), visit("peak_swing", m.peak_swing);
  visit("compared", m.compared), visit("reached_untightened", m.reached_untightened);
  visit("time_to_goal_untightened", m.time_to_goal_untightened), visit("violations_untightened", m.violations_untightened);
  visit("peak_u3", m.peak_u3), visit("peak_u4", m.peak_u4), visit("worst_torque", m.worst_torque);
  visit("negative_margin_steps", m.negative_margin_steps);
  if (assisted) {
    visit("assist", m.assist), visit("assist_reason", m.assist_reason), visit("plan_retried", m.plan_retried), visit("escape", m.escape);
    visit("path_length", m.path_length), visit("plan_seconds", m.plan_seconds);
  }
}

}  // namespace

std::string shard_json(const CampaignResult& r) {
  json j;
  j["format"] = "boomgov-campaign-shard/2";
  j["settings"] = settings_json(r.settings);
  j["shard"] = {{"index", r.settings.shard_index}, {"count", r.settings.shard_count}};
  j["sites_compiled"] = r.sites_compiled;
  j["sites_rejected"] = r.sites_rejected;
  j["rejections"] = r.rejections;
  j["compile_warnings"] = r.compile_warnings;
  j["seconds"] = r.seconds;
  j["tightening"] = {{"swing", r.tightening.swing}, {"load_radius", r.tightening.load_radius},
                     {"pitch", r.tightening.pitch}, {"yaw", r.tightening.yaw}};
  json rows = json::array();
  for (const ManeuverRecord& m : r.maneuvers) {
    json row;
    each_field(m, r.settings.assisted, [&row](const char* name, const auto& value) { row[name] = value; });
    rows.push_back(std::move(row));
  }
  j["maneuvers"] = std::move(rows);
  return j.dump() + "\n";
}

namespace {

CampaignResult read_shard(const json& j) {
  if (!j.is_object() || j.value("format", std::string()) != "boomgov-campaign-shard/2")
    throw FieldError{"format", "expected \"boomgov-campaign-shard/2\""};
  CampaignResult r;
  r.settings = parse_settings(j.contains("settings") ? j["settings"] : json());
  r.settings.shard_index = field<int>(j.value("shard", json()), "index", "shard");
  r.settings.shard_count = field<int>(j.value("shard", json()), "count", "shard");
  if (r.settings.shard_count < 1 || r.settings.shard_index < 0 || r.settings.shard_index >= r.settings.shard_count)
    throw FieldError{"shard", "index " + std::to_string(r.settings.shard_index) + " of " + std::to_string(r.settings.shard_count) + " shards"};
  r.sites_compiled = field<int>(j, "sites_compiled", "shard file");
  r.sites_rejected = field<int>(j, "sites_rejected", "shard file");
  const json rejections = j.value("rejections", json());
  if (!rejections.is_object()) throw FieldError{"rejections", "expected an object of reason: count"};
  int rejected = 0;
  for (const auto& [reason, n] : rejections.items()) {
    if (!n.is_number_integer() || n.get<int>() < 1) throw FieldError{"rejections." + reason, "expected a count >= 1"};
    r.rejections[reason] = n.get<int>();
    rejected += n.get<int>();
  }
  if (rejected != r.sites_rejected)
    throw FieldError{"rejections", "counts " + std::to_string(rejected) + " rejected draws, sites_rejected " + std::to_string(r.sites_rejected)};
  r.compile_warnings = field<int>(j, "compile_warnings", "shard file");
  r.seconds = field<double>(j, "seconds", "shard file");
  const json tightening = j.value("tightening", json());
  r.tightening.swing = field<double>(tightening, "swing", "tightening");
  r.tightening.yaw = field<double>(tightening, "yaw", "tightening");
  r.tightening.load_radius = field<double>(tightening, "load_radius", "tightening");
  r.tightening.pitch = field<double>(tightening, "pitch", "tightening");
  if (!j.contains("maneuvers") || !j["maneuvers"].is_array()) throw FieldError{"maneuvers", "missing"};
  for (const json& row : j["maneuvers"]) {
    ManeuverRecord m;
    each_field(m, r.settings.assisted, [&row](const char* name, auto& value) { value = field<std::decay_t<decltype(value)>>(row, name, "maneuvers[]"); });
    r.maneuvers.push_back(std::move(m));
  }
  return r;
}

}  // namespace

bool parse_shard_json(const std::string& text, const std::string& where, CampaignResult& out, std::string& error) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    error = where + ": not JSON";
    return false;
  }
  try {
    out = read_shard(j);
    return true;
  } catch (const FieldError& e) {
    error = where + ": " + e.field + ": " + e.problem;
    return false;
  } catch (const json::exception& e) {  // a field of another type than the reader asks of it
    error = where + ": " + e.what();
    return false;
  }
}

bool merge_shards(const std::vector<CampaignResult>& shards, CampaignResult& out, std::string& error) {
  auto refuse = [&error](std::string problem) {
    error = std::move(problem);
    return false;
  };
  if (shards.empty()) return refuse("no shard to merge");
  const int count = shards.front().settings.shard_count;
  const json settings = comparable(shards.front().settings);
  std::vector<int> seen(static_cast<std::size_t>(std::max(count, 0)), 0);
  CampaignResult merged;
  merged.settings = shards.front().settings;
  merged.settings.shard_index = 0;
  merged.settings.shard_count = 1;
  merged.tightening = shards.front().tightening;
  for (const CampaignResult& s : shards) {
    const int index = s.settings.shard_index;
    if (s.settings.shard_count != count)
      return refuse("shard " + std::to_string(index) + " is one of " + std::to_string(s.settings.shard_count) +
                    " shards, another one of " + std::to_string(count));
    if (comparable(s.settings) != settings)
      return refuse("shard " + std::to_string(index) + " has other settings than shard " +
                    std::to_string(shards.front().settings.shard_index) + ": not one campaign");
    if (index < 0 || index >= count || seen[static_cast<std::size_t>(index)]++ > 0)
      return refuse("shard " + std::to_string(index) + " of " + std::to_string(count) + " given twice or out of range");
    merged.sites_compiled += s.sites_compiled;
    merged.sites_rejected += s.sites_rejected;
    for (const auto& [reason, n] : s.rejections) merged.rejections[reason] += n;
    merged.compile_warnings += s.compile_warnings;
    merged.seconds = std::max(merged.seconds, s.seconds);
    merged.maneuvers.insert(merged.maneuvers.end(), s.maneuvers.begin(), s.maneuvers.end());
  }
  for (int i = 0; i < count; ++i)
    if (seen[static_cast<std::size_t>(i)] == 0)
      return refuse("shard " + std::to_string(i) + " of " + std::to_string(count) + " is missing");
  std::stable_sort(merged.maneuvers.begin(), merged.maneuvers.end(), [](const ManeuverRecord& a, const ManeuverRecord& b) {
    return a.site != b.site ? a.site < b.site : a.maneuver < b.maneuver;
  });
  out = std::move(merged);
  return true;
}

}  // namespace boomgov::campaign
