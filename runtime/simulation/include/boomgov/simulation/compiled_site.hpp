#pragma once
// A compiled site as the simulator and the tools use it: the runtime's Artifact plus the
// sections of the same file that only a simulation reads (docs/formats.md, artifact
// "simulation" and "scenarios"). One file, one payload hash, one signature.

#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/simulation/scenario.hpp"
#include "boomgov/simulation/simulator.hpp"

namespace boomgov {

struct CompiledSite {
  Artifact artifact;
  SimulationSettings simulation;  // its timing is the artifact's (copied on load)
  std::vector<Scenario> scenarios;

  const Scenario* find_scenario(const std::string& name) const {
    for (const Scenario& s : scenarios)
      if (s.name == name) return &s;
    return nullptr;
  }
};

// The file's text, signed when given a secret key (serialize_artifact).
std::string serialize_compiled_site(const CompiledSite& site, const SecretKey* signing_key = nullptr);
// parse_artifact (integrity, signature, validation), then the simulator's sections: their
// fields are validated too (scenarios inside the limits, times that do not decrease). False
// with the one-line message "<path>: <field>: <problem>"; `out` is left as it was. Never throws.
bool parse_compiled_site(const std::string& text, const std::string& path, CompiledSite& out, std::string& error,
                         const PublicKey* trusted_key = nullptr);
bool load_compiled_site(const std::string& path, CompiledSite& out, std::string& error, const PublicKey* trusted_key = nullptr);

}  // namespace boomgov
