#include "boomgov/compiler/load_cases.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "boomgov/compiler/site_setup.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

constexpr double kMinCellWidth = 0.01;  // relative
constexpr double kMaxLoss = 1.0 * kDeg;  // certified pitch a cell may lose to its width [rad]
constexpr std::size_t kMaxCases = 64;

double measure(const LoopCertificate& c) {
  double total = 0.0;
  for (const PitchInterval& i : c.certified) total += i.hi - i.lo;
  return total;
}

struct Designer {
  const Site& site;
  bool schedule;
  double period, margin, ceiling, step;

  CertifiedLoadCase design(double lo, double hi) const {
    CertifiedLoadCase out;
    out.load_case.payload = {lo, hi};
    // The nominal payload designs the gain of its own (degenerate) cell exactly as without a range.
    out.design_payload = lo == hi ? lo : std::sqrt(lo * hi);  // (lo == hi: the nominal payload's own cell)
    const Controller designed = design_controller(site, out.design_payload, schedule);
    out.load_case.gain = designed.gain;
    out.load_case.gain_schedule = designed.schedule;
    std::vector<LoopPlant> plants;
    out.lightest = std::numeric_limits<double>::infinity();
    for (const Measurement& m : measurements(lo, hi, site.payload.accuracy)) {
      // u_eq from the measured payload, the plant linearised where it rests with the true one.
      Controller told = designed;
      told.model.parameters.payload_mass = m.measured;
      plants.push_back({std::move(told), m.truth});
      out.lightest = std::min(out.lightest, m.truth);
      out.heaviest = std::max(out.heaviest, m.truth);
    }
    out.certificate = certify_loop(plants, site.limits.pitch_min, ceiling, period, margin, step);
    return out;
  }
  // Whether halving the cell could certify more: its certificate is empty, or shorter by more
  // than kMaxLoss than that of its design payload alone, measured to the same accuracy (what
  // the width costs; what the accuracy costs no halving recovers).
  bool worth_splitting(const CertifiedLoadCase& c) const {
    const auto [lo, hi] = c.load_case.payload;
    if (!(hi > lo * (1.0 + kMinCellWidth))) return false;
    if (c.certificate.certified.empty()) return true;
    return measure(design(c.design_payload, c.design_payload).certificate) - measure(c.certificate) > kMaxLoss;
  }
};

}  // namespace

std::vector<Measurement> measurements(double lo, double hi, double accuracy) {
  auto even = [](double a, double b, double spacing) {
    const int n = b > a ? std::max(1, static_cast<int>(std::ceil((b - a) / spacing - 1e-9))) : 0;
    std::vector<double> out;
    for (int i = 0; i <= n; ++i) out.push_back(i == n ? b : a + (b - a) * i / n);
    return out;
  };
  std::vector<Measurement> out;
  const std::vector<double> errors = accuracy > 0.0 ? even(-accuracy, accuracy, kErrorSpacing) : std::vector<double>{0.0};
  for (const double measured : even(lo, hi, kMeasuredSpacing * lo))
    for (const double e : errors) out.push_back({measured, e == 0.0 ? measured : measured / (1.0 + e)});
  return out;
}

std::vector<CertifiedLoadCase> design_load_cases(const Site& site) {
  const PayloadRange& p = site.payload;
  if (!p.declared && p.accuracy == 0.0) {
    // One case, the nominal payload measured exactly: the design and certificate of a site
    // without a payload range, on certify_loop's own grid.
    CertifiedLoadCase c;
    const Controller controller = design_controller(site);
    c.load_case.payload = {site.crane.payload_mass, site.crane.payload_mass};
    c.load_case.gain = controller.gain;
    c.load_case.gain_schedule = controller.schedule;
    c.design_payload = c.lightest = c.heaviest = site.crane.payload_mass;
    c.certificate = certify_loop(controller, site.limits.pitch_min, pitch_ceiling(site), control_period(site),
                                 site.compiler.stability_margin);
    return {std::move(c)};
  }
  const Designer designer{site, schedules_gain(site), control_period(site), site.compiler.stability_margin, pitch_ceiling(site),
                          kLoadCasePitchStep};
  const double width = std::max(2.0 * p.accuracy, 0.02);
  const int n = p.hi > p.lo ? std::max(1, static_cast<int>(std::ceil(std::log(p.hi / p.lo) / std::log1p(width)))) : 1;
  std::vector<std::array<double, 2>> pending;  // cells still to design, the lowest last
  for (int i = n - 1; i >= 0; --i)
    pending.push_back({i == 0 ? p.lo : p.lo * std::pow(p.hi / p.lo, static_cast<double>(i) / n),
                       i == n - 1 ? p.hi : p.lo * std::pow(p.hi / p.lo, static_cast<double>(i + 1) / n)});
  std::vector<CertifiedLoadCase> out;
  while (!pending.empty()) {
    const auto [lo, hi] = pending.back();
    pending.pop_back();
    CertifiedLoadCase c = designer.design(lo, hi);
    if (out.size() + pending.size() + 2 <= kMaxCases && designer.worth_splitting(c)) {
      const double mid = std::sqrt(lo * hi);
      pending.push_back({mid, hi});
      pending.push_back({lo, mid});
      continue;
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace boomgov
