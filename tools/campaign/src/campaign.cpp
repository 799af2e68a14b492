#include "boomgov/campaign/campaign.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <thread>

#include "boomgov/campaign/campaign_assist.hpp"
#include "boomgov/campaign/confidence.hpp"
#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/compiler/swing_margin.hpp"
#include "boomgov/compiler/tightening.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/planned_path_governors.hpp"
#include "boomgov/runtime/reference_clearance.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov::campaign {
namespace {


std::string fixed(double v, int digits);

// Independent streams from one seed: SplitMix64 of a combination of seed and index.
std::uint64_t mix(std::uint64_t seed, std::uint64_t index) {
  SplitMix64 g(seed ^ (0xD1B54A32D192ED03ull * (index + 1)));
  return g.next();
}

double wrap(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

// Where a run that neither stalled nor reached its goal stood at its end: v still on its way, v
// at r with the crane not yet within the reach tolerance, or v held short of r (for less than the
// stall time). The kind is the text before " (", as for stalls.
std::string unreached_reason(const Artifact& a, const SimulationResult& r) {
  if (r.samples.empty()) return "not reached";
  const TrajectorySample& last = r.samples.back();
  auto apart = [](const Vector2& p, const Vector2& q) { return std::hypot(p(0) - q(0), wrap(p(1) - q(1))); };
  const Vector2 boom(last.x(2), last.x(3));
  double moved = 0.0;  // v's path over the last stall_time
  for (std::size_t i = r.samples.size() - 1; i > 0 && r.samples[i].time > last.time - a.erg.stall_time; --i)
    moved += apart(r.samples[i].applied, r.samples[i - 1].applied);
  const double to_r = apart(last.applied, last.requested);
  const std::string where = " (v " + fixed(to_r / kDeg, 2) + " deg from r, the boom " + fixed(apart(boom, last.applied) / kDeg, 2) +
                            " deg from v, swing " + fixed(std::hypot(last.x(0), last.x(1)) / kDeg, 2) + " deg at the end)";
  // At rest v moves less than 1e-6 rad in 6 s: held, not on its way, whatever the last samples' rounding.
  if (r.stopped_at_rest) return (to_r < 1e-6 ? "not reached: v at r, the crane at rest off it" : "not reached: v held short of r") + where;
  if (to_r < 1e-6) return "not reached: v at r, the crane still settling" + where;
  if (moved > 0.0) return "not reached: v still on its way" + where;
  return "not reached: v held short of r" + where;
}

// Why a stalled run stopped, from the samples of its last stall_time before the stall.
std::string stall_reason(const Artifact& a, const ExplicitReferenceGovernor& erg, const SimulationResult& r) {
  int holding = 0, samples = 0;
  Vector2 v = Vector2::Zero(), goal = Vector2::Zero();
  for (const TrajectorySample& s : r.samples)
    if (s.time <= r.stalled_at + 1e-9 && s.time >= r.stalled_at - a.erg.stall_time) {
      ++samples;
      holding += s.status == GovernorStatus::holding;
      v = s.applied, goal = s.requested;
    }
  if (std::string gap = erg.describe_gap(v, goal); !gap.empty()) return gap;  // of the lift's payload's certified range
  const ReferenceClearance clearance = reference_clearance(a, v);
  const std::string near = erg.describe(clearance.nearest) + " at " + fixed(clearance.distance / kDeg, 2) + " deg";
  if (2 * holding > samples) {
    // The refusing check is the one of the step the stall was declared at; most held samples
    // of the window may have held for another (or a step that halved may not name one).
    const std::string refusing = r.stalled_refused >= 0 ? "refusing on " + erg.describe(r.stalled_refused) + "; " : std::string();
    return "one-step check (" + refusing + "nearest: " + near + ")";
  }
  return "field at rest (nearest: " + near + ")";
}


struct SiteOutcome {
  int compiled = 0, rejected = 0, warnings = 0;
  std::map<std::string, int> rejections;
  std::vector<ManeuverRecord> records;
};

struct Pair {
  Vector2 start, goal;
};

bool certified_for_every_payload(const Artifact& a, double pitch) {
  return std::all_of(a.load_cases.begin(), a.load_cases.end(), [&](const LoadCase& c) {
    return std::any_of(c.certified_pitch.begin(), c.certified_pitch.end(),
                       [&](const std::array<double, 2>& i) { return pitch >= i[0] && pitch <= i[1]; });
  });
}

// Feasible pairs: the start at rest satisfies every constraint with a positive safety margin
// (the governor accepts it), the goal lies farther than erg.delta from every constraint (else
// the navigation field stops short of it, docs/erg.md) and the true load at both is clear of
// every box; both at pitches where the inner loop is certified stable for every payload the
// site declares (the governor applies no other), drawn over the site's whole pitch range up to
// the ground.
// `structural`: set when no layout of the site could give a pair (the pitch range the draw asks
// for is empty, or the inner loop is certified nowhere in it for every payload: the crane's and
// its payloads' doing, which every layout shares), empty otherwise.
std::vector<Pair> sample_pairs(const CampaignSettings& s, const Artifact& artifact, ExplicitReferenceGovernor& erg,
                               SplitMix64& random, std::string& structural) {
  std::vector<Pair> pairs;
  structural.clear();
  bool any_certified = false;
  const CraneModel model{artifact.crane, PlantModel::exact};
  auto clear_of_boxes = [&](const Vector2& v) {
    const Vector3 load = load_position(model, Vector4(0.0, 0.0, v(0), v(1)));
    for (const Box& b : artifact.limits.boxes)
      if (signed_distance(b, load) - artifact.limits.load_radius <= 0.05) return false;
    return load(2) - artifact.limits.load_radius > artifact.limits.ground_z + 0.05;
  };
  // Two draws in sequence (yaw first): as arguments of one call their order would be the
  // compiler's choice, and gcc and clang differ.
  double pitch_lo = std::max(s.pitch_min, artifact.limits.theta3_min);
  double pitch_hi = std::min(s.pitch_max, artifact.limits.theta3_max);
  for (const LinearConstraint& c : artifact.constraints)
    if (c.kind == ConstraintKind::ground) pitch_hi = std::min(pitch_hi, c.d);
  if (!(pitch_hi > pitch_lo)) {
    structural = "--pitch lies outside the site's pitch limits (up to the ground)";
    return pairs;
  }
  auto draw = [&] {
    const double yaw = random.uniform(-std::numbers::pi, std::numbers::pi);
    const double pitch = random.uniform(pitch_lo, pitch_hi);
    return Vector2(pitch, yaw);
  };
  const int tries = 200 * s.maneuvers_per_site;
  for (int t = 0; t < tries && static_cast<int>(pairs.size()) < s.maneuvers_per_site; ++t) {
    const Vector2 start = draw(), goal = draw();
    const bool certified[2] = {certified_for_every_payload(artifact, start(0)), certified_for_every_payload(artifact, goal(0))};
    any_certified = any_certified || certified[0] || certified[1];
    if (std::abs(goal(0) - start(0)) < 10 * kDeg && std::abs(wrap(goal(1) - start(1))) < 10 * kDeg) continue;
    if (!clear_of_boxes(start) || !clear_of_boxes(goal)) continue;
    if (!certified[0] || !certified[1]) continue;
    if (reference_clearance(artifact, goal).distance < 1.2 * artifact.erg.delta) continue;
    if (reference_clearance(artifact, start).distance <= 0.0) continue;
    int limiting = -1;
    if (erg.safety_margin(equilibrium_state(start), start, limiting) <= 0.0) continue;
    pairs.push_back({start, goal});
  }
  if (!any_certified) structural = "no pitch drawn in the range is certified for every payload: --pitch lies where the inner loop is not";
  return pairs;
}

struct StallNames {
  std::string constraint, reason;
};

// One lift: the runtime is told `measured` [kg] at `accuracy`; governed along the path of
// `assist` where it has one (else by the plain ERG).
SimulationResult run_one(const Artifact& artifact, const CraneModel& plant, double measured, double accuracy, const Scenario& scenario,
                         const SimulationSettings& settings, const PlantConditions& conditions, const AssistPath* assist,
                         StallNames& stalled_name) {
  const Controller controller = artifact.controller(measured);
  ExplicitReferenceGovernor erg(artifact);
  if (erg.set_payload(measured, accuracy) != PayloadStatus::ok)
    throw std::logic_error("campaign: " + artifact.payload_problem(measured, accuracy));
  SimulationResult r;
  if (assist != nullptr && assist->planned) {
    // The assisted governor's own ERG has this artifact and payload: `erg` names its stalls.
    AssistedGovernor assisted(artifact, assist->legs, assist->lookahead);
    if (assisted.set_payload(measured, accuracy) != PayloadStatus::ok)
      throw std::logic_error("campaign: " + artifact.payload_problem(measured, accuracy));
    r = simulate(plant, controller, scenario, artifact.limits, settings, &assisted, conditions);
  } else {
    r = simulate(plant, controller, scenario, artifact.limits, settings, &erg, conditions);
  }
  stalled_name = {};
  if (r.stalled_at >= 0.0) {
    stalled_name = {erg.describe(r.stalled_constraint), stall_reason(artifact, erg, r)};
  } else if (!r.infeasible_start && !r.plant_failed && !r.references.empty() && r.references.front().time_to_within < 0.0) {
    stalled_name.reason = unreached_reason(artifact, r);
  }
  return r;
}

void fill(ManeuverRecord& m, const SimulationResult& r, const StallNames& stalled_name) {
  m.ran = !r.infeasible_start;
  m.plant_failed = r.plant_failed;
  if (!r.references.empty()) {
    m.time_to_goal = r.references.front().time_to_within;
    m.time_to_settled = r.references.front().time_to_settled;
    m.reached = m.time_to_goal >= 0.0;
  }
  m.stalled = r.stalled_at >= 0.0;
  m.stall_reason = stalled_name.reason;  // a stall's, or an unreached run's end (unreached_reason)
  if (m.stalled) {
    m.stalled_at = r.stalled_at;
    m.stalled_constraint = stalled_name.constraint;
    for (const TrajectorySample& sample : r.samples)
      if (sample.time <= r.stalled_at + 1e-9) m.stalled_pitch = sample.applied(0), m.stalled_yaw = sample.applied(1);
  }
  m.violations = static_cast<int>(r.violations.size());
  for (const ViolationEvent& e : r.violations) {
    const std::string kind = to_string(e.kind);
    if (m.violation_kinds.find(kind) == std::string::npos) m.violation_kinds += (m.violation_kinds.empty() ? "" : ";") + kind;
    switch (e.kind) {
      case ViolationKind::pitch: m.worst_pitch = std::max(m.worst_pitch, e.worst); break;
      case ViolationKind::ground: m.worst_ground = std::max(m.worst_ground, e.worst); break;
      case ViolationKind::obstacle: m.worst_obstacle = std::max(m.worst_obstacle, e.worst); break;
      case ViolationKind::torque: m.worst_torque = std::max(m.worst_torque, e.worst); break;
      case ViolationKind::swing_radial:
      case ViolationKind::swing_tangential: m.worst_swing = std::max(m.worst_swing, e.worst); break;
    }
  }
  for (const double c : r.min_clearance) m.min_clearance = std::min(m.min_clearance, c);
  m.peak_swing = std::max(r.peak_theta1, r.peak_theta2);
  m.peak_u3 = r.peak_u3, m.peak_u4 = r.peak_u4;
  m.negative_margin_steps = r.governor_negative_margin_steps;
}

SiteOutcome run_site(const CampaignSettings& s, int site_index) {
  SiteOutcome out;
  const std::uint64_t site_seed = mix(s.seed, static_cast<std::uint64_t>(site_index));
  for (int attempt = 0; attempt < 20; ++attempt) {
    const std::uint64_t seed = mix(site_seed, static_cast<std::uint64_t>(attempt));
    const Site drawn = random_site(seed, s.min_boxes, s.max_boxes);
    const Site site = campaign_site(s, drawn);
    // What mass_scale multiplies: the drawn site's payload (in robust mode not the compiled one).
    const double nominal_payload = drawn.crane.payload_mass;
    const bool tighten = tightens(s);
    Artifact nominal, governed;
    try {
      CompileReport report;
      nominal = compile_site(site, report).artifact;
      out.warnings += static_cast<int>(report.warnings.size());
      governed = tighten ? compile_site(declaring(site, s), report).artifact : nominal;
    } catch (const std::exception& e) {
      ++out.rejected;  // e.g. a box that, inflated, contains the pivot
      ++out.rejections[rejection_reason(e.what(), site.path)];
      continue;
    }
    SplitMix64 random(mix(seed, 77));
    ExplicitReferenceGovernor sampler(governed);
    std::string structural;
    const std::vector<Pair> pairs = sample_pairs(s, governed, sampler, random, structural);
    if (pairs.empty()) {
      ++out.rejected;
      // Another layout would fail the same way, after another compile (session 13's red team:
      // --pitch 80 126 at 2-6 x the payload ran 20 compiles a site and printed nothing for minutes).
      if (!structural.empty()) {
        ++out.rejections[structural];
        break;
      }
      ++out.rejections["no start and goal pair drawn that the governor accepts"];
      continue;
    }
    ++out.compiled;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      ManeuverRecord m;
      m.site = site_index;
      m.maneuver = static_cast<int>(k);
      m.boxes = static_cast<int>(site.obstacles.size());
      m.seed = mix(seed, 1000 + k);
      m.start_pitch = pairs[k].start(0), m.start_yaw = pairs[k].start(1);
      m.goal_pitch = pairs[k].goal(0), m.goal_yaw = pairs[k].goal(1);
      SplitMix64 g(m.seed);
      m.mass_scale = g.uniform(s.mass_scale_min, s.mass_scale_max);
      m.rope_scale = g.uniform(s.rope_scale_min, s.rope_scale_max);
      m.wind = g.uniform(0.0, s.wind);
      m.gust = s.gust;
      m.wind_direction = g.uniform(-std::numbers::pi, std::numbers::pi);
      PlantConditions conditions;
      conditions.wind = {m.wind, m.gust, m.wind_direction, g.next(), s.gust_band_lo, s.gust_band_hi};
      conditions.noise = {s.noise_angle, s.noise_rate, g.next()};
      CraneParameters p = nominal.crane;
      p.payload_mass = nominal_payload * m.mass_scale;
      // Drawn last, so that the earlier draws stay those of the campaigns before it.
      const double error = s.payload_accuracy > 0.0 && !s.payload_nominal ? g.uniform(-s.payload_accuracy, s.payload_accuracy) : 0.0;
      m.payload = p.payload_mass;
      m.payload_measured = s.payload_nominal || s.payload_unknown
                               ? nominal.crane.payload_mass
                               : std::clamp(p.payload_mass * (1.0 + error), governed.payload_range()[0], governed.payload_range()[1]);
      const double told_accuracy = s.payload_nominal ? 0.0 : s.payload_unknown ? site.payload.accuracy : s.payload_accuracy;
      p.rope_length *= m.rope_scale;
      const CraneModel plant{p, PlantModel::exact};
      Scenario scenario;
      scenario.name = "campaign";
      scenario.initial_state = equilibrium_state(pairs[k].start);
      scenario.references = {{pairs[k].goal, ReferenceTrigger::at_time, 0.0}};
      scenario.duration = s.duration;
      SimulationSettings settings = site.simulation;
      settings.stop_when_reached = true;
      // A lift at rest short of its goal ends too (a payload error without integral action leaves
      // the boom off r for good: the rest of `duration` would repeat that state); after the stall
      // time, so that a stall is declared first.
      settings.stop_at_rest = governed.erg.stall_time + settings.settle_hold;
      // A steady wind holds the load deflected by atan(F / (m g)): "settled" allows for it.
      const double deflection = std::atan((s.wind + s.gust) / (p.payload_mass * p.gravity));
      settings.settle_swing = std::max(settings.settle_swing, 1.5 * deflection + 2.0 * s.noise_angle);
      // The path is planned on the governed artifact: with tightening its constraints lie inside
      // the untightened ones, so the same path is at least as clear for the comparison run.
      AssistPath assist;
      if (s.assisted) {
        assist = assist_path(governed, pairs[k].start, pairs[k].goal, m.seed);
        m.assist = assist.planned ? "path" : "fallback";
        m.assist_reason = assist.reason;
        m.plan_retried = assist.retried;
        m.escape = assist.escape;
        m.path_length = assist.length;
        m.plan_seconds = assist.seconds;
      }
      const AssistPath* along = s.assisted ? &assist : nullptr;
      StallNames stalled_name;
      fill(m, run_one(governed, plant, m.payload_measured, told_accuracy, scenario, settings, conditions, along, stalled_name), stalled_name);
      if (tighten) {
        ManeuverRecord u;
        fill(u, run_one(nominal, plant, m.payload_measured, told_accuracy, scenario, settings, conditions, along, stalled_name), stalled_name);
        m.compared = true;
        m.reached_untightened = u.reached;
        m.time_to_goal_untightened = u.time_to_goal;
        m.violations_untightened = u.violations;
      }
      out.records.push_back(std::move(m));
    }
    return out;
  }
  return out;
}

// Constraint names may hold commas ("polygon 3 (box0, box1)"): quote them as RFC 4180 says.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

// "0 violations in 240 maneuvers run: rate < 1.24e-02 at 95 % ...": what the campaign shows.
std::string confidence_statement(const CampaignTotals& t) {
  char buffer[200];
  if (t.with_violation == 0 && t.ran >= 100)  // the rule of three holds for large n only
    std::snprintf(buffer, sizeof buffer, "0 violations in %d maneuvers run: violation rate < %.2e at 95 %% (exact binomial; 3/n = %.2e)",
                  t.ran, t.violation_rate_bound_95, 3.0 / t.ran);
  else if (t.with_violation == 0)
    std::snprintf(buffer, sizeof buffer, "0 violations in %d maneuvers run: violation rate < %.2e at 95 %% (exact binomial)",
                  t.ran, t.violation_rate_bound_95);
  else
    std::snprintf(buffer, sizeof buffer, "%d maneuvers with a violation in %d run: violation rate < %.2e at 95 %% (exact binomial)",
                  t.with_violation, t.ran, t.violation_rate_bound_95);
  return buffer;
}

}  // namespace

bool tightens(const CampaignSettings& s) {
  return s.tighten_force > 0.0 || s.tighten_noise > 0.0 || s.tighten_noise_rate > 0.0 || s.tighten_rope > 0.0;
}

Site declaring(const Site& site, const CampaignSettings& s) {
  Site out = site;
  out.uncertainty.wind_mean = s.tighten_force;
  out.uncertainty.noise_angle = s.tighten_noise;
  out.uncertainty.noise_rate = s.tighten_noise_rate;
  out.uncertainty.rope_tolerance = s.tighten_rope;
  return out;
}

PayloadRange campaign_payload(const CampaignSettings& s, double nominal) {
  if (s.payload_unknown) {
    const double lo = nominal * s.mass_scale_min, hi = nominal * s.mass_scale_max;
    const double measured = 2.0 * lo * hi / (lo + hi);
    return {measured, measured, (hi - lo) / (hi + lo), true};
  }
  const double a = s.payload_accuracy;
  if (s.payload_nominal || (a == 0.0 && s.mass_scale_min == 1.0 && s.mass_scale_max == 1.0)) return {nominal, nominal, 0.0, false};
  return {std::min(nominal, nominal * s.mass_scale_min * (1.0 - a)), std::max(nominal, nominal * s.mass_scale_max * (1.0 + a)), a, true};
}

Site campaign_site(const CampaignSettings& s, Site site) {
  site.payload = campaign_payload(s, site.crane.payload_mass);
  if (s.payload_unknown) site.crane.payload_mass = site.payload.lo;  // the nominal is what it is told
  if (s.torque_u3 > 0.0) site.limits.torque_u3 = s.torque_u3;
  if (s.torque_u4 > 0.0) site.limits.torque_u4 = s.torque_u4;
  if (s.integral) site.controller.weights.integral = kDefaultIntegralWeights;
  if (s.predictive) site.erg.margin = SafetyMarginKind::predictive;
  if (s.erg_k > 0.0) site.erg.k = s.erg_k;
  site.compiler.pitch_table = uses_pitch_table(s);
  return site;
}

Site random_site(std::uint64_t seed, int min_boxes, int max_boxes) {
  SplitMix64 random(seed);
  Site site;
  site.name = "campaign_" + std::to_string(seed);
  site.path = "campaign site " + std::to_string(seed);
  site.description = "random boxes around the crane";
  site.ground_z = -2.2;
  site.load_radius = 0.05;
  const int count = min_boxes + static_cast<int>(random.next() % static_cast<std::uint64_t>(std::max(1, max_boxes - min_boxes + 1)));
  for (int i = 0; i < count; ++i) {
    // Centres 0.7..3.2 m from the mast (the load reaches 0.5..3 m), any azimuth; from the
    // ground up to 0.2..1.9 m; footprints 0.2..1.2 m, any yaw.
    const double radius = random.uniform(0.7, 3.2), azimuth = random.uniform(-std::numbers::pi, std::numbers::pi);
    const double hx = random.uniform(0.1, 0.6), hy = random.uniform(0.1, 0.6), height = random.uniform(0.2, 1.9);
    Box b;
    b.name = "box" + std::to_string(i);
    const Vector3 centre(radius * std::cos(azimuth), radius * std::sin(azimuth), 0.0);
    b.min = Vector3(centre(0) - hx, centre(1) - hy, -2.2);
    b.max = Vector3(centre(0) + hx, centre(1) + hy, -2.2 + height);
    b.yaw = random.uniform(0.0, 0.5 * std::numbers::pi);
    site.obstacles.push_back(b);
  }
  return site;
}

CampaignResult run_campaign(const CampaignSettings& settings, const CampaignProgress& progress) {
  const auto begin = std::chrono::steady_clock::now();
  CampaignResult result;
  result.settings = settings;
  if (tightens(settings)) result.tightening = tightening_for(declaring(campaign_site(settings, random_site(settings.seed, 1, 1)), settings));
  if (settings.shard_count < 1 || settings.shard_index < 0 || settings.shard_index >= settings.shard_count)
    throw std::invalid_argument("shard " + std::to_string(settings.shard_index) + " of " + std::to_string(settings.shard_count));
  std::vector<int> mine;  // this shard's sites, in campaign order
  for (int i = settings.shard_index; i < settings.sites; i += settings.shard_count) mine.push_back(i);
  const int count = static_cast<int>(mine.size());
  std::vector<SiteOutcome> outcomes(mine.size());
  std::atomic<int> next{0};
  std::mutex mutex;
  int done = 0, violations = 0;
  auto worker = [&] {
    for (int k = next++; k < count; k = next++) {
      SiteOutcome o = run_site(settings, settings.first_site + mine[static_cast<std::size_t>(k)]);
      const std::lock_guard lock(mutex);
      for (const ManeuverRecord& m : o.records) violations += m.violations > 0;
      outcomes[static_cast<std::size_t>(k)] = std::move(o);
      ++done;
      if (progress) progress(done, count, violations);
    }
  };
  // At once too: a heavy site's tables can take minutes before its first maneuver (session 13's
  // red team saw nothing at all for 400 s).
  if (progress) progress(0, count, 0);
  int threads = settings.threads > 0 ? settings.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, std::max(1, count));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  for (SiteOutcome& o : outcomes) {
    result.sites_compiled += o.compiled;
    result.sites_rejected += o.rejected;
    for (const auto& [reason, n] : o.rejections) result.rejections[reason] += n;
    result.compile_warnings += o.warnings;
    for (ManeuverRecord& m : o.records) result.maneuvers.push_back(std::move(m));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return result;
}

CampaignTotals totals(const CampaignResult& result) {
  CampaignTotals t;
  std::vector<double> times;
  double both = 0.0, both_untightened = 0.0;
  for (const ManeuverRecord& m : result.maneuvers) {
    ++t.maneuvers;
    t.ran += m.ran;
    t.reached += m.reached;
    t.stalled += m.stalled;
    t.plant_failed += m.plant_failed;
    t.with_violation += m.violations > 0;
    t.violation_events += m.violations;
    t.with_negative_margin += m.negative_margin_steps > 0;
    t.negative_margin_steps += m.negative_margin_steps;
    t.worst_swing = std::max(t.worst_swing, m.worst_swing);
    t.worst_pitch = std::max(t.worst_pitch, m.worst_pitch);
    t.worst_obstacle = std::max(t.worst_obstacle, m.worst_obstacle);
    t.worst_ground = std::max(t.worst_ground, m.worst_ground);
    t.worst_torque = std::max(t.worst_torque, m.worst_torque);
    t.peak_u3 = std::max(t.peak_u3, m.peak_u3);
    t.peak_u4 = std::max(t.peak_u4, m.peak_u4);
    if (m.reached) times.push_back(m.time_to_goal);
    if (m.assist == "path") {
      ++t.along_path;
      t.escaped += m.escape > 0.0;
      t.retried += m.plan_retried;
      t.reached_along_path += m.reached;
    } else if (m.assist == "fallback") {
      ++t.fell_back;
      ++t.fallback_reasons[rejection_reason(m.assist_reason, "")];
    }
    t.plan_seconds += m.plan_seconds;
    t.plan_seconds_max = std::max(t.plan_seconds_max, m.plan_seconds);
    if (m.compared) {
      t.untightened_with_violation += m.violations_untightened > 0;
      if (m.reached && m.reached_untightened) {
        ++t.compared;
        both += m.time_to_goal;
        both_untightened += m.time_to_goal_untightened;
      }
    }
  }
  if (!times.empty()) {
    double sum = 0.0;
    for (const double x : times) sum += x;
    t.mean_time_to_goal = sum / static_cast<double>(times.size());
    std::nth_element(times.begin(), times.begin() + static_cast<long>(times.size() / 2), times.end());
    t.median_time_to_goal = times[times.size() / 2];
  }
  t.violation_rate_bound_95 = binomial_upper_bound(t.with_violation, t.ran);
  if (t.compared > 0) {
    t.mean_time_to_goal_both = both / t.compared;
    t.mean_time_to_goal_untightened = both_untightened / t.compared;
  }
  return t;
}

std::string rejection_reason(const std::string& message, const std::string& site_path) {
  std::string text = message;
  if (!site_path.empty() && text.rfind(site_path + ": ", 0) == 0) text = text.substr(site_path.size() + 2);
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool digit = c >= '0' && c <= '9';
    if (!digit) {
      out += c;
      continue;
    }
    // A number (its sign, digits, decimals, exponent) becomes '#'.
    if (!out.empty() && out.back() == '-') out.pop_back();
    while (i + 1 < text.size() && (std::isdigit(static_cast<unsigned char>(text[i + 1])) || text[i + 1] == '.' ||
                                   ((text[i + 1] == 'e' || text[i + 1] == 'E') && i + 2 < text.size() &&
                                    (std::isdigit(static_cast<unsigned char>(text[i + 2])) || text[i + 2] == '-' || text[i + 2] == '+'))))
      i += (text[i + 1] == 'e' || text[i + 1] == 'E') ? 2 : 1;
    out += '#';
  }
  return out;
}

std::string campaign_csv(const CampaignResult& result) {
  std::ostringstream out;
  out << "site,maneuver,boxes,seed,start_pitch_rad,start_yaw_rad,goal_pitch_rad,goal_yaw_rad,mass_scale,payload_kg,payload_measured_kg,rope_scale,"
         "wind_n,gust_n,wind_direction_rad,ran,reached,time_to_goal_s,time_to_settled_s,stalled,stalled_at_s,"
         "stalled_pitch_rad,stalled_yaw_rad,stalled_constraint,plant_failed,violations,violation_kinds,"
         "worst_swing_rad,worst_pitch_rad,worst_obstacle_m,worst_ground_m,min_clearance_m,peak_swing_rad,"
         "reached_untightened,time_to_goal_untightened_s,violations_untightened,stall_reason,peak_u3_nm,peak_u4_nm,"
         "worst_torque_nm,negative_margin_steps";
  // The assisted governor's columns, last and only with it: the plain campaign's file is as it was.
  const bool assisted = result.settings.assisted;
  out << (assisted ? ",assist,assist_reason,plan_retried,escape_rad,path_length_rad\n" : "\n");
  for (const ManeuverRecord& m : result.maneuvers) {
    out << m.site << ',' << m.maneuver << ',' << m.boxes << ',' << m.seed << ',' << fixed(m.start_pitch, 5) << ','
        << fixed(m.start_yaw, 5) << ',' << fixed(m.goal_pitch, 5) << ',' << fixed(m.goal_yaw, 5) << ','
        << fixed(m.mass_scale, 4) << ',' << fixed(m.payload, 5) << ',' << fixed(m.payload_measured, 5) << ',' << fixed(m.rope_scale, 4) << ',' << fixed(m.wind, 4) << ',' << fixed(m.gust, 4) << ','
        << fixed(m.wind_direction, 4) << ',' << m.ran << ',' << m.reached << ',' << fixed(m.time_to_goal, 3) << ','
        << fixed(m.time_to_settled, 3) << ',' << m.stalled << ',' << fixed(m.stalled_at, 3) << ','
        << fixed(m.stalled_pitch, 5) << ',' << fixed(m.stalled_yaw, 5) << ',' << csv_field(m.stalled_constraint) << ','
        << m.plant_failed << ',' << m.violations << ',' << m.violation_kinds << ',' << fixed(m.worst_swing, 7) << ','
        << fixed(m.worst_pitch, 7) << ',' << fixed(m.worst_obstacle, 6) << ',' << fixed(m.worst_ground, 6) << ','
        << fixed(m.min_clearance > 1e299 ? -1.0 : m.min_clearance, 5) << ',' << fixed(m.peak_swing, 6) << ','
        << m.reached_untightened << ',' << fixed(m.time_to_goal_untightened, 3) << ',' << m.violations_untightened << ','
        << csv_field(m.stall_reason) << ',' << fixed(m.peak_u3, 4) << ',' << fixed(m.peak_u4, 4) << ',' << fixed(m.worst_torque, 6) << ','
        << m.negative_margin_steps;
    if (assisted)
      out << ',' << m.assist << ',' << csv_field(m.assist_reason) << ',' << m.plan_retried << ',' << fixed(m.escape, 5) << ','
          << fixed(m.path_length, 5);
    out << '\n';
  }
  return out.str();
}

std::string campaign_json(const CampaignResult& result) {
  const CampaignSettings& s = result.settings;
  const CampaignTotals t = totals(result);
  nlohmann::json j;
  j["format"] = "boomgov-campaign/1";
  if (s.shard_count > 1) j["shard"] = {{"index", s.shard_index}, {"count", s.shard_count}};
  j["settings"] = {{"seed", s.seed}, {"sites", s.sites}, {"first_site", s.first_site}, {"maneuvers_per_site", s.maneuvers_per_site},
                   {"boxes", {s.min_boxes, s.max_boxes}}, {"duration_s", s.duration},
                   {"pitch_rad", {s.pitch_min, s.pitch_max}},
                   {"mass_scale", {s.mass_scale_min, s.mass_scale_max}}, {"payload_accuracy", s.payload_accuracy}, {"payload_nominal", s.payload_nominal}, {"payload_unknown", s.payload_unknown}, {"rope_scale", {s.rope_scale_min, s.rope_scale_max}},
                   {"wind_n", s.wind}, {"gust_n", s.gust}, {"noise_angle_rad", s.noise_angle},
                   {"noise_rate_rad_s", s.noise_rate}, {"tighten_force_n", s.tighten_force},
                   {"tighten_noise_rad", s.tighten_noise}, {"tighten_noise_rate_rad_s", s.tighten_noise_rate}, {"tighten_rope", s.tighten_rope},
                   {"torque_limit_nm", {{"u3", s.torque_u3 > 0.0 ? nlohmann::json(s.torque_u3) : nlohmann::json(nullptr)},
                                        {"u4", s.torque_u4 > 0.0 ? nlohmann::json(s.torque_u4) : nlohmann::json(nullptr)}}},
                   {"integral", s.integral}, {"margin", s.predictive ? "predictive" : "lyapunov"},
                   {"erg_k", s.erg_k > 0.0 ? nlohmann::json(s.erg_k) : nlohmann::json()}};
  // Only with the assisted governor (absent: the plain ERG), so that a plain campaign's summary
  // is the one it always was.
  if (s.assisted) j["settings"]["governor"] = "assisted";
  if (!default_gust_band(s)) j["settings"]["gust_band_hz"] = {s.gust_band_lo, s.gust_band_hi};
  j["settings"]["lyapunov"] = uses_pitch_table(s) ? "pitch_table" : "design_pitch";
  j["sites_compiled"] = result.sites_compiled;
  j["sites_rejected"] = result.sites_rejected;
  j["rejections"] = result.rejections;
  j["compile_warnings"] = result.compile_warnings;
  j["seconds"] = result.seconds;
  j["maneuvers"] = t.maneuvers;
  j["ran"] = t.ran;
  j["reached"] = t.reached;
  j["stalled"] = t.stalled;
  j["plant_failed"] = t.plant_failed;
  j["maneuvers_with_violation"] = t.with_violation;
  j["violation_events"] = t.violation_events;
  j["negative_margin"] = {{"maneuvers", t.with_negative_margin}, {"steps", t.negative_margin_steps}};
  j["violation_rate"] = t.maneuvers > 0 ? static_cast<double>(t.with_violation) / t.maneuvers : 0.0;
  j["violation_rate_bound"] = {{"confidence", 0.95}, {"upper", t.violation_rate_bound_95}, {"trials", t.ran},
                               {"method", "exact binomial (Clopper-Pearson), one-sided"},
                               {"statement", confidence_statement(t)}};
  j["worst"] = {{"swing_rad", t.worst_swing}, {"pitch_rad", t.worst_pitch},
                {"obstacle_m", t.worst_obstacle}, {"ground_m", t.worst_ground}, {"torque_nm", t.worst_torque}};
  j["peak_torque_nm"] = {{"u3", t.peak_u3}, {"u4", t.peak_u4}};
  // No goal reached: no mean to state (null), rather than a mean of 0 s.
  if (t.reached > 0)
    j["time_to_goal_s"] = {{"mean", t.mean_time_to_goal}, {"median", t.median_time_to_goal}};
  else
    j["time_to_goal_s"] = {{"mean", nullptr}, {"median", nullptr}};
  if (tightens(s))
    j["tightening"] = {{"swing_rad", result.tightening.swing}, {"load_radius_m", result.tightening.load_radius},
                       {"pitch_rad", result.tightening.pitch}, {"yaw_rad", result.tightening.yaw}, {"compared", t.compared}, {"mean_time_to_goal_s", t.mean_time_to_goal_both},
                       {"mean_time_to_goal_untightened_s", t.mean_time_to_goal_untightened},
                       {"untightened_maneuvers_with_violation", t.untightened_with_violation}};
  if (s.assisted)
    j["assist"] = {{"along_path", t.along_path}, {"escaped", t.escaped}, {"retried", t.retried}, {"reached_along_path", t.reached_along_path},
                   {"fell_back", t.fell_back}, {"fallback_reasons", t.fallback_reasons},
                   {"planning_s", {{"total", t.plan_seconds},
                                   {"mean", t.maneuvers > 0 ? t.plan_seconds / t.maneuvers : 0.0},
                                   {"max", t.plan_seconds_max}}}};
  nlohmann::json stalls = nlohmann::json::array(), violating = nlohmann::json::array();
  for (const ManeuverRecord& m : result.maneuvers) {
    if (m.stalled)
      stalls.push_back({{"site", m.site}, {"maneuver", m.maneuver}, {"at_s", m.stalled_at},
                        {"applied_rad", {m.stalled_pitch, m.stalled_yaw}}, {"constraint", m.stalled_constraint},
                        {"reason", m.stall_reason}});
    if (m.violations > 0)
      violating.push_back({{"site", m.site}, {"maneuver", m.maneuver}, {"payload_kg", m.payload}, {"payload_measured_kg", m.payload_measured},
                           {"kinds", m.violation_kinds},
                           {"worst_swing_rad", m.worst_swing}, {"worst_obstacle_m", m.worst_obstacle}});
  }
  j["stalls"] = stalls;
  j["violations"] = violating;
  return j.dump(2) + "\n";
}

std::string campaign_table(const CampaignResult& result) {
  const CampaignTotals t = totals(result);
  std::ostringstream out;
  out << "  campaign seed " << result.settings.seed << ": " << result.sites_compiled << " sites (" << result.sites_rejected
      << " drawn and rejected), " << fixed(result.seconds, 1) << " s\n";
  if (!result.rejections.empty()) {
    // The most frequent reasons first.
    std::vector<std::pair<int, std::string>> reasons;
    for (const auto& [reason, n] : result.rejections) reasons.emplace_back(-n, reason);
    std::sort(reasons.begin(), reasons.end());
    out << "  rejected:";
    for (std::size_t i = 0; i < reasons.size() && i < 3; ++i) out << (i ? ";" : "") << " " << -reasons[i].first << " " << reasons[i].second;
    if (reasons.size() > 3) out << "; " << reasons.size() - 3 << " other reasons (summary.json)";
    out << "\n";
  }
  out << "  maneuvers " << t.maneuvers << "  ran " << t.ran << "  reached " << t.reached << "  stalled " << t.stalled
      << "  plant failed " << t.plant_failed << "\n";
  out << "  violations: " << t.with_violation << " maneuvers (" << t.violation_events << " events)";
  if (t.with_violation > 0)
    out << ", worst swing " << fixed(t.worst_swing / kDeg, 3) << " deg, pitch " << fixed(t.worst_pitch / kDeg, 3)
        << " deg, obstacle " << fixed(t.worst_obstacle * 1000.0, 1) << " mm, ground " << fixed(t.worst_ground * 1000.0, 1) << " mm, torque "
        << fixed(t.worst_torque, 2) << " N m";
  std::map<std::string, int> reasons;  // stalls by the kind of reason (the text before " (")
  for (const ManeuverRecord& m : result.maneuvers)
    if (m.stalled) ++reasons[m.stall_reason.substr(0, m.stall_reason.find(" ("))];
  if (!reasons.empty()) {
    out << "\n  stalls:";
    for (const auto& [reason, count] : reasons) out << " " << count << " " << reason << ";";
  }
  std::map<std::string, int> unreached;  // neither stalled nor reached, by how the run ended
  for (const ManeuverRecord& m : result.maneuvers)
    if (!m.stalled && !m.reached && !m.stall_reason.empty()) ++unreached[m.stall_reason.substr(0, m.stall_reason.find(" ("))];
  if (!unreached.empty()) {
    out << "\n  unreached without a stall:";
    for (const auto& [reason, count] : unreached) out << " " << count << " " << reason << ";";
  }
  if (t.with_negative_margin > 0)
    out << "\n  safety margin negative in " << t.with_negative_margin << " maneuvers (" << t.negative_margin_steps
        << " governor steps): where the governor's argument does not hold (no limit need break)";
  out << "\n  " << confidence_statement(t) << "\n";
  if (result.settings.assisted) {
    out << "  assisted: " << t.along_path << " along a planned path (" << t.escaped << " with an escape from a start nearer than delta, "
        << t.retried << " planned on the second try, " << t.reached_along_path << " reached), " << t.fell_back << " fell back to the plain ERG";
    for (const auto& [reason, count] : t.fallback_reasons) out << "; " << count << " " << reason;
    out << "\n  planning: " << fixed(t.plan_seconds, 1) << " s in all, mean " << fixed(t.maneuvers > 0 ? t.plan_seconds / t.maneuvers : 0.0, 2)
        << " s, longest " << fixed(t.plan_seconds_max, 2) << " s a maneuver\n";
  }
  const CampaignSettings& cs = result.settings;
  out << "  peak |u3| " << fixed(t.peak_u3, 1) << " N m" << (cs.torque_u3 > 0.0 ? " (limit " + fixed(cs.torque_u3, 1) + ")" : std::string())
      << ", |u4| " << fixed(t.peak_u4, 1) << " N m" << (cs.torque_u4 > 0.0 ? " (limit " + fixed(cs.torque_u4, 1) + ")" : std::string()) << "\n";
  if (t.reached > 0)
    out << "  time to goal: mean " << fixed(t.mean_time_to_goal, 2) << " s, median " << fixed(t.median_time_to_goal, 2) << " s\n";
  else
    out << "  time to goal: no maneuver reached its goal\n";
  if (tightens(result.settings))
    out << "  tightened by: swing " << fixed(result.tightening.swing / kDeg, 3) << " deg, load radius +"
        << fixed(result.tightening.load_radius * 1000.0, 1) << " mm, pitch " << fixed(result.tightening.pitch / kDeg, 3)
        << " deg off each end\n"
        << "  tightened vs untightened (" << t.compared << " reached both ways): "
        << (t.compared > 0 ? "mean time to goal " + fixed(t.mean_time_to_goal_both, 2) + " s vs " + fixed(t.mean_time_to_goal_untightened, 2) + " s"
                           : std::string("no mean time to compare"))
        << "; untightened maneuvers with a violation: " << t.untightened_with_violation << "\n";
  return out.str();
}

}  // namespace boomgov::campaign
