#pragma once
// The paper's site (sites/mason_wall.yaml), compiled once per test program.

#include <string>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"

namespace boomgov::testing {

inline const CompiledSite& paper_site() {
  static const CompiledSite site = [] {
    CompileReport report;
    return compile_site(load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml"), report);
  }();
  return site;
}
inline const Artifact& paper_artifact() { return paper_site().artifact; }

}  // namespace boomgov::testing
