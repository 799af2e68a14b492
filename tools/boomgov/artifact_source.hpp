#pragma once
// A command's input: a site file (compiled in memory) or a compiled artifact (refused when
// corrupt, of another schema, or stale against its site file).

#include <string>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/runtime/artifact.hpp"

namespace boomgov::cli {

struct LoadedInput {
  Artifact artifact;
  CompileReport report;  // when compiled here
  bool compiled = false;
};

// `site_override`, when not empty, is the site file the artifact must have been compiled from.
LoadedInput load_input(const std::string& input, const std::string& site_override);
bool is_site_file(const std::string& path);
// The scenario of that name, or an InputError that lists the ones there are.
const Scenario& find_scenario(const Artifact& artifact, const std::string& name, const std::string& input);

}  // namespace boomgov::cli
