#include "artifact_source.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/content_hash.hpp"

namespace boomgov::cli {

bool is_site_file(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

LoadedInput load_input(const std::string& input, const std::string& site_override) {
  LoadedInput loaded;
  if (is_site_file(input)) {
    loaded.artifact = compile_site(load_site(input), loaded.report);
    loaded.compiled = true;
    return loaded;
  }
  std::string error;
  if (!load_artifact(input, loaded.artifact, error)) throw InputError(error);
  // Stale: the site the artifact names (or the one given) no longer has the compiled content.
  const std::string site_path = site_override.empty() ? loaded.artifact.site_path : site_override;
  std::ifstream in(site_path, std::ios::binary);
  if (!in) {
    if (!site_override.empty()) throw InputError(site_override + ": cannot open the site file");
    return loaded;  // the artifact travels without its site: nothing to compare
  }
  std::ostringstream text;
  text << in.rdbuf();
  // A scanned site's hash covers its octree too (site_loader.cpp), so such a site is loaded.
  const bool scanned = text.str().find("scan:") != std::string::npos;
  const std::string hash = scanned ? load_site(site_path).content_hash : content_hash(text.str());
  if (hash != loaded.artifact.site_hash)
    throw InputError(input + ": site.content_hash: stale artifact: " + site_path +
                     " has changed since it was compiled; run 'boomgov compile' again");
  return loaded;
}

const Scenario& find_scenario(const Artifact& artifact, const std::string& name, const std::string& input) {
  const Scenario* scenario = artifact.find_scenario(name);
  if (scenario != nullptr) {
    // Its size before anything is allocated (an artifact's plant_step is not bounded on load).
    if (const std::string too_big = simulation_size_problem(artifact.simulation, scenario->duration); !too_big.empty())
      throw InputError(input + ": simulation.plant_step: " + std::to_string(artifact.simulation.plant_step) + " s over scenario '" +
                       name + "' (" + std::to_string(scenario->duration) + " s) " + too_big);
    return *scenario;
  }
  std::string names;
  for (const Scenario& s : artifact.scenarios) names += (names.empty() ? "" : ", ") + s.name;
  throw InputError(input + ": scenarios: no scenario named '" + name + "' (have: " + names + ")");
}

}  // namespace boomgov::cli
