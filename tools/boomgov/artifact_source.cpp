#include "artifact_source.hpp"

#include "boomgov/runtime/files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/content_hash.hpp"

namespace boomgov::cli {
namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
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
  if (content_hash(site_text) == artifact.site_hash) return;  // a site without a scan: its hash is its bytes
  // A scanned site's hash covers its octree too (site_loader.cpp): whether the site has a scan
  // is known once it is parsed.
  if (load_site(site_path).content_hash == artifact.site_hash) return;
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
