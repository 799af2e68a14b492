#include "artifact_source.hpp"

#include "boomgov/runtime/files.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/runtime/units.hpp"
#include "boomgov/runtime/content_hash.hpp"

namespace boomgov::cli {
namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

// The site's content is the compiled one (its hash): what the site declares and the compiler
// copies into the artifact unchanged must then be what the artifact holds. The artifact's own
// hash catches accidents only, so an artifact edited and re-sealed (a torque limit raised in
// limits and in its constraints alike, which validation cannot tell from a compiled one) is
// refused here; a signature catches every edit (docs/robustness.md, "Trust in artifacts").
void check_declared(const Artifact& a, const Site& site, const std::string& input, const std::string& site_path) {
  auto same = [&](const std::string& field, double in_artifact, double declared) {
    if (in_artifact == declared || (std::isnan(in_artifact) && std::isnan(declared))) return;
    throw InputError(input + ": " + field + ": " + number_text(in_artifact, "%.9g") + " here, " + number_text(declared, "%.9g") +
                     " in its site " + site_path + " (whose content is the compiled one): the artifact was edited after it was "
                     "compiled; run 'boomgov compile' again");
  };
  const SafetyLimits l = safety_limits(site);
  same("limits.theta3_min", a.limits.theta3_min, l.theta3_min);
  same("limits.theta3_max", a.limits.theta3_max, l.theta3_max);
  same("limits.swing", a.limits.swing_limit, l.swing_limit);
  same("limits.load_radius", a.limits.load_radius, l.load_radius);
  same("limits.ground_z", a.limits.ground_z, l.ground_z);
  same("limits.torque.u3", a.limits.torque_max(0), l.torque_max(0));
  same("limits.torque.u4", a.limits.torque_max(1), l.torque_max(1));
  same("limits.boxes (count)", static_cast<double>(a.limits.boxes.size()), static_cast<double>(l.boxes.size()));
  for (std::size_t i = 0; i < l.boxes.size(); ++i) {
    const std::string field = "limits.boxes[" + std::to_string(i) + "]";
    for (int k = 0; k < 3; ++k) {
      same(field + ".min", a.limits.boxes[i].min(k), l.boxes[i].min(k));
      same(field + ".max", a.limits.boxes[i].max(k), l.boxes[i].max(k));
    }
    same(field + ".yaw", a.limits.boxes[i].yaw, l.boxes[i].yaw);
  }
  const CraneParameters &c = a.crane, &d = site.crane;
  same("crane.boom_mass", c.boom_mass, d.boom_mass);
  same("crane.payload_mass", c.payload_mass, d.payload_mass);
  same("crane.ballast_mass", c.ballast_mass, d.ballast_mass);
  same("crane.boom_length", c.boom_length, d.boom_length);
  same("crane.rope_length", c.rope_length, d.rope_length);
  same("crane.ballast_length", c.ballast_length, d.ballast_length);
  same("crane.gravity", c.gravity, d.gravity);
  same("crane.inertia_x", c.inertia_x, d.inertia_x);
  same("crane.inertia_y", c.inertia_y, d.inertia_y);
  same("crane.inertia_z", c.inertia_z, d.inertia_z);
  same("crane.ballast_inertia", c.ballast_inertia, d.ballast_inertia);
  same("controller.payload_accuracy", a.payload_accuracy, site.payload.accuracy);
  same("erg.k", a.erg.k, site.erg.k);
  same("erg.eta", a.erg.eta, site.erg.eta);
  same("erg.zeta", a.erg.zeta, site.erg.zeta);
  same("erg.delta", a.erg.delta, site.erg.delta);
  same("erg.margin (0 lyapunov, 1 predictive)", static_cast<double>(a.erg.margin), static_cast<double>(site.erg.margin));
  if (site.erg.margin == SafetyMarginKind::predictive) same("erg.horizon", a.erg.horizon, site.erg.horizon);  // written only then
  same("simulation.plant_step", a.timing.plant_step, site.simulation.timing.plant_step);
  same("simulation.control_every", a.timing.control_every, site.simulation.timing.control_every);
  same("simulation.governor_every", a.timing.governor_every, site.simulation.timing.governor_every);
  same("uncertainty.wind_mean", a.uncertainty.wind_mean, site.uncertainty.wind_mean);
  same("uncertainty.wind_gust", a.uncertainty.wind_gust, site.uncertainty.wind_gust);
  same("uncertainty.noise_angle", a.uncertainty.noise_angle, site.uncertainty.noise_angle);
  same("uncertainty.noise_rate", a.uncertainty.noise_rate, site.uncertainty.noise_rate);
  same("uncertainty.rope_tolerance", a.uncertainty.rope_tolerance, site.uncertainty.rope_tolerance);
}

// Stale: the site the artifact names (or the one given) no longer has the compiled content.
void check_against_site(const std::string& input, const InputOptions& options, LoadedInput& loaded) {
  const Artifact& artifact = loaded.site.artifact;
  const std::string site_path = options.site.empty() ? artifact.site_path : options.site;
  // The one bounded, non-blocking reader: a site.path edited to a FIFO or /dev/zero is refused
  // at once instead of waited on or read without end.
  std::string site_text, read_error;
  if (!read_regular_file(site_path, "site file", kMaxSiteBytes, site_text, read_error)) {
    if (!options.site.empty()) throw InputError(read_error);
    if (!options.allow_missing_site)
      throw InputError(input + ": site.path: cannot read " + site_path +
                       ", the site it was compiled from, so it cannot be checked for staleness: pass --site FILE, or "
                       "--allow-missing-site to run it unchecked");
    loaded.warnings.push_back("site file " + site_path + " not read (--allow-missing-site): the artifact was not checked against its site");
    return;
  }
  // A site without a scan: its hash is its bytes. A scanned site's hash covers its octree too
  // (site_loader.cpp): whether the site has a scan is known once it is parsed.
  const Site site = load_site(site_path);
  if (content_hash(site_text) == artifact.site_hash || site.content_hash == artifact.site_hash) {
    check_declared(artifact, site, input, site_path);
    return;
  }
  if (!options.site.empty() && !same_file(options.site, artifact.site_path))
    throw InputError(input + ": site.path: the artifact comes from another site: it was compiled from " + artifact.site_path +
                     " (site '" + artifact.site_name + "'), not from " + options.site);
  throw InputError(input + ": site.content_hash: stale artifact: " + site_path +
                   " has changed since it was compiled; run 'boomgov compile' again");
}

}  // namespace

void add_input_options(CLI::App& command, InputOptions& options) {
  command.add_option("--site", options.site, "Site file the artifact must have been compiled from (stale check)");
  command.add_option("--trusted-key", options.trusted_key, "Public key file (boomgov keygen): refuse an artifact not signed with it");
  command.add_flag("--allow-missing-site", options.allow_missing_site,
                   "Run an artifact whose site file cannot be read (not checked for staleness; a warning in the report)");
}

bool is_site_file(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

LoadedInput load_input(const std::string& input, const InputOptions& options) {
  LoadedInput loaded;
  if (is_site_file(input)) {
    if (!options.trusted_key.empty())
      throw InputError(input + ": --trusted-key: a site file carries no signature: compile and sign it, then run the artifact");
    loaded.site = compile_site(load_site(input), loaded.report);
    loaded.compiled = true;
    return loaded;
  }
  std::string error;
  PublicKey trusted{};
  if (!options.trusted_key.empty() && !read_public_key(options.trusted_key, trusted, error)) throw InputError(error);
  if (!load_compiled_site(input, loaded.site, error, options.trusted_key.empty() ? nullptr : &trusted)) throw InputError(error);
  check_against_site(input, options, loaded);
  return loaded;
}

const Scenario& find_scenario(const CompiledSite& site, const std::string& name, const std::string& input) {
  const Scenario* scenario = site.find_scenario(name);
  if (scenario != nullptr) {
    // Its size before anything is allocated (an artifact's plant_step is not bounded on load).
    if (const std::string too_big = simulation_size_problem(site.simulation, scenario->duration); !too_big.empty())
      throw InputError(input + ": simulation.plant_step: " + std::to_string(site.simulation.timing.plant_step) + " s over scenario '" +
                       name + "' (" + std::to_string(scenario->duration) + " s) " + too_big);
    return *scenario;
  }
  std::string names;
  for (const Scenario& s : site.scenarios) names += (names.empty() ? "" : ", ") + s.name;
  throw InputError(input + ": scenarios: no scenario named '" + name + "' (have: " + names + ")");
}

}  // namespace boomgov::cli
