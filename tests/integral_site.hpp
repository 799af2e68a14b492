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

// A shipped site's text (sites/NAME.yaml) with `controller.integral: {enabled: true}` added (or
// `integral`, YAML lines of the controller mapping, e.g. "  integral: {enabled: true, limit: 0.5}\n").
inline Site with_integral_action(const std::string& name, const std::string& integral = "  integral: {enabled: true}\n") {
  std::ifstream in(std::string(BOOMGOV_SOURCE_DIR) + "/sites/" + name + ".yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string anchor = "    input: [1, 1]\n";
  yaml.insert(yaml.find(anchor) + anchor.size(), integral);
  return parse_site(yaml, name + "_integral.yaml");
}

// The paper's site with integral action.
inline Site integral_paper_site(const std::string& integral = "  integral: {enabled: true}\n") {
  return with_integral_action("mason_wall", integral);
}

inline const CompiledSite& integral_site() {
  static const CompiledSite compiled = [] {
    CompileReport report;
    return compile_site(integral_paper_site(), report);
  }();
  return compiled;
}

}  // namespace boomgov::testing
