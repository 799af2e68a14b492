#pragma once
// The inner loop per cell of the site's payload range (docs/compiler.md, "Load cases"): the gain
// designed on the model with the cell's payload, certified for every true payload the cell's
// measurements can stand for. The compiler writes them as the artifact's load cases.

#include <vector>

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/site.hpp"
#include "boomgov/runtime/load_case.hpp"

namespace boomgov {

struct CertifiedLoadCase {
  LoadCase load_case;           // payload cell and gain; certified_pitch left to the caller
  double design_payload = 0.0;  // the payload the gain was designed with [kg]
  std::vector<double> true_payloads;  // the plants it was certified on [kg]
  LoopCertificate certificate;  // where every one of them is certified
};

// Relative spacing of the true payloads sampled in a cell, and the pitch grid of a declared
// range's certificates (a site without a range keeps certify_loop's default grid).
inline constexpr double kPayloadSampleSpacing = 0.02;
inline constexpr double kLoadCasePitchStep = 0.2 * 3.14159265358979323846 / 180.0;  // [rad]

// The true payloads behind measurements in [lo, hi] [kg] with relative accuracy a (measured =
// true (1 + e), |e| <= a): [lo / (1 + a), hi / (1 - a)], both ends included, evenly spaced at most
// kPayloadSampleSpacing x lo / (1 + a) apart.
std::vector<double> true_payloads(double lo, double hi, double accuracy);

// The cells, in increasing payload, adjoining: the declared range cut geometrically into cells
// of relative width max(2 accuracy, 2 %), a cell halved (down to 1 %) while its certificate is
// empty or more than 1 deg narrower than the one of its design payload measured exactly. A site
// without crane.payload_range gets one case, at payload_mass, certified as before. Throws
// InputError when a design fails; a certificate that stays empty is left to the caller to refuse.
std::vector<CertifiedLoadCase> design_load_cases(const Site& site);

}  // namespace boomgov
