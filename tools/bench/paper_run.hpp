#pragma once
// The paper's site compiled once per benchmark program, and the (x, v, r) of every recorded
// step of its governed run: benchmarks cycle through them, so their figures are those of the
// scenario, near the obstacles and far from them.

#include <string>
#include <vector>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"

namespace boomgov::bench {

inline const CompiledSite& paper_site() {
  static const CompiledSite site = [] {
    CompileReport report;
    return compile_site(load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml"), report);
  }();
  return site;
}
inline const Artifact& paper_artifact() { return paper_site().artifact; }

// The same site with integral action (controller.integral: {enabled: true}, docs/erg.md).
inline const CompiledSite& integral_paper_site() {
  static const CompiledSite site = [] {
    Site s = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
    s.controller.weights.integral = kDefaultIntegralWeights;
    CompileReport report;
    return compile_site(s, report);
  }();
  return site;
}

struct Sample {
  Vector8 x;
  Vector2 v, r, xi;
};

inline std::vector<Sample> governed_samples(const CompiledSite& site, const std::string& scenario = "paper") {
  const Artifact& a = site.artifact;
  const Controller controller = a.controller();
  ExplicitReferenceGovernor erg(a);
  const SimulationResult r = simulate(CraneModel{a.crane, PlantModel::exact}, controller, *site.find_scenario(scenario),
                                      a.limits, site.simulation, &erg);
  std::vector<Sample> out;
  for (const TrajectorySample& s : r.samples) out.push_back({s.x, s.applied, s.requested, s.xi});
  return out;
}

inline const std::vector<Sample>& paper_samples() {
  static const std::vector<Sample> samples = governed_samples(paper_site());
  return samples;
}
inline const std::vector<Sample>& integral_samples() {
  static const std::vector<Sample> samples = governed_samples(integral_paper_site());
  return samples;
}

}  // namespace boomgov::bench
