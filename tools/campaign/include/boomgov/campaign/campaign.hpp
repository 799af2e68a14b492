#pragma once
// Randomised safety campaign (docs/robustness.md): seeded random sites around the crane, random
// feasible start/goal pairs on each, every maneuver compiled, governed and checked on the exact
// plant, optionally with payload/rope mismatch, wind and measurement noise. Deterministic for a
// given seed whatever the number of threads.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "boomgov/compiler/site.hpp"
#include "boomgov/simulation/disturbance.hpp"

namespace boomgov::campaign {

struct CampaignSettings {
  std::uint64_t seed = 1;
  int sites = 10;
  int first_site = 0;              // runs sites first_site .. first_site + sites - 1 (to replay one)
  int maneuvers_per_site = 10;
  int threads = 0;                 // 0: one per core
  // Runs only the sites i (0 <= i < sites) with i mod shard_count == shard_index
  // (campaign_shards.hpp): shards of one campaign merge into the unsharded result.
  int shard_index = 0, shard_count = 1;
  int min_boxes = 1, max_boxes = 8;
  double duration = 60.0;          // per maneuver at most [s]; a run ends once the goal is reached
  // Starts and goals are drawn over the site's whole pitch range (limits.pitch, up to where the
  // load at rest reaches the ground), narrowed to [pitch_min, pitch_max] [rad] (--pitch LO HI).
  double pitch_min = 0.0, pitch_max = 3.141592653589793;
  // Model mismatch: the plant's payload mass and rope length are the artifact's times a factor
  // drawn uniformly from [min, max] per maneuver.
  double mass_scale_min = 1.0, mass_scale_max = 1.0;
  // The runtime is told the payload as a load cell measures it: true (1 + e), e uniform in
  // [-payload_accuracy, payload_accuracy] per maneuver; every site declares a payload range
  // covering those measurements and is certified for this accuracy (docs/robustness.md). With 0
  // and no mass mismatch the sites declare no range (the nominal payload, exactly).
  double payload_accuracy = 0.05;
  // Instead, the runtime is told the nominal payload whatever the plant carries, on sites that
  // declare no range: the campaign as it was before the payload input (a baseline).
  bool payload_nominal = false;
  // Or robust mode: no measurement. The true payloads nominal x [mass_scale_min, mass_scale_max]
  // are one measurement, their harmonic mean m = 2 lo hi / (lo + hi) to +-(hi - lo) / (hi + lo)
  // (measured = true (1 + e) covers them all), which every site declares and every lift is told.
  bool payload_unknown = false;
  double rope_scale_min = 1.0, rope_scale_max = 1.0;
  // Disturbances, per maneuver: mean wind uniform in [0, wind] [N] towards a random azimuth, gust
  // bound `gust` [N]; noise bounds on the measured angles [rad] and rates [rad/s].
  double wind = 0.0, gust = 0.0;
  double gust_band_lo = WindSettings{}.band_lo, gust_band_hi = WindSettings{}.band_hi;  // the gust's frequencies [Hz]
  double noise_angle = 0.0, noise_rate = 0.0;
  // The random sites declare this uncertainty (`uncertainty` of a site file) and the compiler
  // tightens their constraints for it (docs/robustness.md); the same maneuvers also run on the
  // site compiled without it, for the cost in time to goal.
  double tighten_force = 0.0;      // wind bound [N] (mean + gust): uncertainty.wind.mean
  double tighten_noise = 0.0;      // angle noise bound [rad]: uncertainty.noise.angle
  double tighten_noise_rate = 0.0; // rate noise bound [rad/s]: uncertainty.noise.rate
  double tighten_rope = 0.0;       // rope length tolerance (fraction): uncertainty.rope_tolerance
  // Actuator limits of every random site (limits.torque.u3, .u4) [N m]; 0: none.
  double torque_u3 = 0.0, torque_u4 = 0.0;
  // Every site with integral action in its inner loop (controller.integral, default weights).
  bool integral = false;
  // Every site's dynamic safety margin (erg.margin, docs/erg.md "Predictive margin") and DSM
  // gain erg.k (0: the site's own, the paper's 30).
  bool predictive = false;
  double erg_k = 0.0;
  // Every site with the Lyapunov sets over the pitch range (compiler.lyapunov: pitch_table, the
  // sites' default, docs/erg.md); false: the design-pitch P (the paper's scheme).
  bool pitch_table = true;  // with `predictive` always on: uses_pitch_table
  // The planner-assisted governor (--governor assisted, campaign_assist.hpp): each maneuver
  // governed along a path planned for it, or by the plain ERG where no path was found (the
  // record says why). False: the plain ERG, the campaign as it was before (the same files).
  bool assisted = false;
};

// The predictive margin's terminal level sets must be certified at every applied pitch (docs/erg.md):
// its sites get the pitch table whatever `pitch_table` says.
inline bool uses_pitch_table(const CampaignSettings& s) { return s.pitch_table || s.predictive; }
// The gust band's default is not written to the summary and shard files (they stay as they were).
inline bool default_gust_band(const CampaignSettings& s) {
  return s.gust_band_lo == WindSettings{}.band_lo && s.gust_band_hi == WindSettings{}.band_hi;
}

// The site as the campaign's governed runs compile it: declaring the uncertainty the settings
// name (tighten_*), for which the compiler tightens the constraints (compiler/.../tightening.hpp).
Site declaring(const Site& site, const CampaignSettings& settings);
bool tightens(const CampaignSettings& settings);

// A random site: 1..8 boxes around the crane on the paper's crane, limits and governor.
Site random_site(std::uint64_t seed, int min_boxes, int max_boxes);
// The payload range a campaign's sites declare: the measurements of every payload the mass
// scales draw, and the nominal one (with payload_unknown: the one measurement above).
PayloadRange campaign_payload(const CampaignSettings& settings, double nominal);
// A random site as the campaign compiles it untightened: its payload range (and, in robust
// mode, crane.payload_mass the one measurement), torque limits, integral action, the margin.
Site campaign_site(const CampaignSettings& settings, Site random);

struct ManeuverRecord {
  int site = 0, maneuver = 0, boxes = 0;
  std::uint64_t seed = 0;
  double start_pitch = 0, start_yaw = 0, goal_pitch = 0, goal_yaw = 0;  // [rad]
  double mass_scale = 1, rope_scale = 1, wind = 0, gust = 0, wind_direction = 0;
  double payload = 0, payload_measured = 0;  // the plant's payload and what the runtime was told [kg]
  bool ran = false;           // false: the start was refused (infeasible start)
  bool reached = false;
  double time_to_goal = -1;   // to within the reach tolerance [s]; -1 if never
  double time_to_settled = -1;
  bool stalled = false;
  double stalled_at = -1, stalled_pitch = 0, stalled_yaw = 0;  // applied reference then [rad]
  std::string stalled_constraint;  // the constraint limiting the safety margin then
  // Why v stopped: "one-step check" (the candidate kept failing it), "gap crossing" (the jump
  // across an uncertified pitch gap kept failing it) or "field at rest" (the navigation field's
  // attraction balanced by a constraint's repulsion), with the constraint nearest to v.
  std::string stall_reason;
  bool plant_failed = false;
  int violations = 0;
  std::string violation_kinds;                 // "swing_radial;obstacle", ...
  double worst_swing = 0, worst_pitch = 0;     // largest excess [rad]
  double worst_obstacle = 0, worst_ground = 0; // largest penetration [m]
  double min_clearance = 1e300;                // over the boxes [m]
  double peak_swing = 0;                       // [rad]
  double peak_u3 = 0, peak_u4 = 0;             // commanded torque peaks [N m]
  double worst_torque = 0;                     // largest excess over a torque limit [N m]
  int negative_margin_steps = 0;               // governor steps with a negative safety margin (run's governor_negative_margin)
  // With tightening: the same maneuver on the untightened artifact.
  bool compared = false, reached_untightened = false;
  double time_to_goal_untightened = -1;
  int violations_untightened = 0;
  // With the assisted governor: "path" (governed along its planned path) or "fallback" (no path:
  // the plain ERG, assist_reason says why); "" with the plain governor.
  std::string assist, assist_reason;
  bool plan_retried = false;  // the path came from the planner's second try (campaign_assist.hpp)
  double escape = 0;        // the path's escape from a start closer than delta [rad]
  double path_length = 0;   // [rad]
  double plan_seconds = 0;  // planning wall time [s] (summary.json and shard.json, not the CSV: no two runs share it)
};

struct CampaignResult {
  CampaignSettings settings;
  std::vector<ManeuverRecord> maneuvers;
  int sites_compiled = 0, sites_rejected = 0;  // rejected: did not compile, or no feasible pair
  // Why the rejected draws were rejected: the compiler's message with the site's path, indices,
  // names and numbers taken out (rejection_reason), and how many draws each.
  std::map<std::string, int> rejections;
  int compile_warnings = 0;
  double seconds = 0.0;
  ConstraintTightening tightening;  // applied, when asked for (every site has the same crane and limits)
};

// progress(done, total) at the start (0 done) and after each site, from a worker thread
// (serialised). Precondition (docs/api.md "Errors"): 0 <= shard_index < shard_count, which the
// command checks (--shard K/N); a violation is a bug: std::invalid_argument.
using CampaignProgress = std::function<void(int done_sites, int total_sites, int violations)>;
CampaignResult run_campaign(const CampaignSettings& settings, const CampaignProgress& progress = {});

struct CampaignTotals {
  int maneuvers = 0, ran = 0, reached = 0, stalled = 0, plant_failed = 0, with_violation = 0, violation_events = 0;
  int with_negative_margin = 0;  // maneuvers with a governor step whose safety margin was negative
  long negative_margin_steps = 0;
  double worst_swing = 0, worst_pitch = 0, worst_obstacle = 0, worst_ground = 0, worst_torque = 0;
  double peak_u3 = 0, peak_u4 = 0;  // over every maneuver [N m]
  double mean_time_to_goal = 0, median_time_to_goal = 0;
  // Exact binomial bound on the rate of maneuvers with a violation, over the maneuvers that ran.
  double violation_rate_bound_95 = 1.0;
  // Tightening comparison over maneuvers reached both ways.
  int compared = 0, untightened_with_violation = 0;
  double mean_time_to_goal_untightened = 0, mean_time_to_goal_both = 0;
  // Assisted governor: maneuvers along a path (of them, with an escape; planned on the second
  // try; reached), fallen back to
  // the plain ERG (why, as rejection_reason words it, and how many each), planning wall time.
  int along_path = 0, escaped = 0, retried = 0, reached_along_path = 0, fell_back = 0;
  std::map<std::string, int> fallback_reasons;
  double plan_seconds = 0, plan_seconds_max = 0;
};
CampaignTotals totals(const CampaignResult& result);

// "obstacles[3] (box3): inflated ... 0.25 m" -> "obstacles[#] (box#): inflated ... # m": one
// reason for every draw the same check refused.
std::string rejection_reason(const std::string& message, const std::string& site_path);

std::string campaign_csv(const CampaignResult& result);
std::string campaign_json(const CampaignResult& result);
std::string campaign_table(const CampaignResult& result);

}  // namespace boomgov::campaign
