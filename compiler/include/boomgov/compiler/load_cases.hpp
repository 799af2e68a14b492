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
  double lightest = 0.0, heaviest = 0.0;  // the true payloads it was certified for [kg]
  LoopCertificate certificate;  // where every measured / true pair is certified
};

// How densely a cell is sampled (relative): its measured payloads at most kMeasuredSpacing apart,
// and per measurement the errors e in [-a, a] at most kErrorSpacing apart.
inline constexpr double kMeasuredSpacing = 0.1;
inline constexpr double kErrorSpacing = 0.025;
// The pitch grid of a declared range's certificates (a site without a range keeps
// certify_loop's default grid).
inline constexpr double kLoadCasePitchStep = 0.5 * 3.14159265358979323846 / 180.0;  // [rad]

struct Measurement {
  double measured = 0.0, truth = 0.0;  // [kg]
};
// The pairs a cell of measurements [lo, hi] [kg] with relative accuracy a is certified on:
// measured = true (1 + e), |e| <= a, so true = measured / (1 + e) covers [lo / (1 + a), hi / (1 - a)];
// measured and e evenly spaced as above, ends included (e = -a, 0, a always).
std::vector<Measurement> measurements(double lo, double hi, double accuracy);

// The cells, in increasing payload, adjoining: the declared range cut geometrically into cells
// of relative width max(2 accuracy, 2 %), a cell halved (down to 1 %) while its certificate is
// empty or more than 1 deg narrower than the one of its design payload measured exactly. A site
// without crane.payload_range gets one case, at payload_mass, certified as before. Throws
// InputError when a design fails; a certificate that stays empty is left to the caller to refuse.
std::vector<CertifiedLoadCase> design_load_cases(const Site& site);

}  // namespace boomgov
