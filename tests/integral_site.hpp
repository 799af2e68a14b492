#pragma once
// The paper's site (sites/mason_wall.yaml) with integral action in its inner loop
// (controller.integral, docs/erg.md "Integral action"), compiled once per test program.

#include <fstream>
#include <sstream>
#include <string>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"
#include "boomgov/simulation/compiled_site.hpp"

namespace boomgov::testing {

// The paper's site text with `controller.integral: {enabled: true}` added (and `extra`, YAML
// lines of the controller mapping, e.g. "  integral: {enabled: true, limit: 0.5}\n" instead).
inline Site integral_paper_site(const std::string& integral = "  integral: {enabled: true}\n") {
  const std::string path = std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string anchor = "    input: [1, 1]\n";
  yaml.insert(yaml.find(anchor) + anchor.size(), integral);
  return parse_site(yaml, "mason_wall_integral.yaml");
}

inline const CompiledSite& integral_site() {
  static const CompiledSite compiled = [] {
    CompileReport report;
    return compile_site(integral_paper_site(), report);
  }();
  return compiled;
}

}  // namespace boomgov::testing
