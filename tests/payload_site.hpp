#pragma once
// The paper's site declaring the payload range 0.5 .. 1.5 x its 3.5 kg, measured to +-5 %
// (crane.payload_range, docs/erg.md "Payload"), compiled once per test program. Its second
// reference comes up from 88 to 76 deg: measured to 5 % the boom may rest several deg off v, and
// 88 deg is then not certified (the gap around 90 deg widens, docs/compiler.md "Load cases", and
// the tightening raises the stability margin); and it moves from -58 to -66 deg of yaw, away
// from the mason: the constraints are tightened for the payload's measurement error
// (docs/robustness.md), the load's radius grows by ~0.3 m.

#include <string>

#include "boomgov/compiler/compile_site.hpp"
#include "boomgov/compiler/site_loader.hpp"

namespace boomgov::testing {

inline constexpr double kPayloadLo = 1.75, kPayloadHi = 5.25, kPayloadAccuracy = 0.05;

inline constexpr double kSecondReferencePitch = 76.0 * 3.14159265358979323846 / 180.0;
inline constexpr double kSecondReferenceYaw = -66.0 * 3.14159265358979323846 / 180.0;

// With the paper's Lyapunov scheme (one node per case, compiler.lyapunov: design_pitch): what these
// tests check is the payload's handling, which the scheme does not change, and the 12 cases'
// chains of the default would cost 4 s of compile per test program (over a minute under the
// sanitizers). The default's chains per case: PitchTable.EveryLoadCasesChainCertifiesItsOwnLoops.
inline Site payload_paper_site_description() {
  Site site = load_site(std::string(BOOMGOV_SOURCE_DIR) + "/sites/mason_wall.yaml");
  site.compiler.pitch_table = false;
  site.payload = {kPayloadLo, kPayloadHi, kPayloadAccuracy, true};
  site.scenarios.at(0).references.at(1).target = Vector2(kSecondReferencePitch, kSecondReferenceYaw);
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
