#pragma once
// A command's input: a site file (compiled in memory) or a compiled artifact (refused when
// corrupt, of another schema, semantically invalid, unsigned or wrongly signed against a trusted
// key, from another site, or stale against its site file; docs/formats.md, "Trust").

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/simulation/compiled_site.hpp"

namespace boomgov::cli {

struct InputOptions {
  std::string site;                 // --site: the site file the artifact must have been compiled from
  std::string trusted_key;          // --trusted-key: public key file; the artifact must be signed with it
  bool allow_missing_site = false;  // --allow-missing-site: run an artifact whose site file cannot be read
};
// The three options above, on a command that takes a site or an artifact.
void add_input_options(CLI::App& command, InputOptions& options);

struct LoadedInput {
  CompiledSite site;                  // the artifact and the simulator's settings and scenarios
  CompileReport report;               // when compiled here
  bool compiled = false;
  std::vector<std::string> warnings;  // what was not checked (for the run table and summary.json)
};

LoadedInput load_input(const std::string& input, const InputOptions& options);
bool is_site_file(const std::string& path);
// The scenario of that name, or an InputError that lists the ones there are.
const Scenario& find_scenario(const CompiledSite& site, const std::string& name, const std::string& input);

}  // namespace boomgov::cli
