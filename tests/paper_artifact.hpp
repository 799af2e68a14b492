#pragma once
// The paper's site (sites/mason_wall.yaml), compiled once per test program.

#include <string>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"

namespace boomgov::testing {

inline const Artifact& paper_artifact() {
  static const Artifact artifact = [] {
    CompileReport report;
    return compile_site(load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml"), report);
  }();
  return artifact;
}

}  // namespace boomgov::testing
