#pragma once
// The paper's site declaring the payload range 0.5 .. 1.5 x its 3.5 kg, measured to +-5 %
// (crane.payload_range, docs/erg.md "Payload"), compiled once per test program. Its second
// reference comes up from 88 to 80 deg: measured to 5 % the boom may rest 2 deg off v, and 88 deg
// is then not certified (the gap around 90 deg widens, docs/compiler.md "Load cases").

#include <string>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"

namespace boomgov::testing {

inline constexpr double kPayloadLo = 1.75, kPayloadHi = 5.25, kPayloadAccuracy = 0.05;

inline constexpr double kSecondReferencePitch = 80.0 * 3.14159265358979323846 / 180.0;

inline Site payload_paper_site_description() {
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.payload = {kPayloadLo, kPayloadHi, kPayloadAccuracy, true};
  site.scenarios.at(0).references.at(1).target(0) = kSecondReferencePitch;
  return site;
}

inline const CompiledSite& payload_paper_site() {
  static const CompiledSite compiled = [] {
    CompileReport report;
    return compile_site(payload_paper_site_description(), report);
  }();
  return compiled;
}

}  // namespace boomgov::testing
