#include "boomgov/compiler/loop_sweep.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "boomgov/runtime/closed_loop.hpp"

namespace boomgov {

const char* to_string(LoopStatus s) {
  switch (s) {
    case LoopStatus::stable: return "stable";
    case LoopStatus::marginal: return "marginal";
    case LoopStatus::unstable: return "unstable";
    case LoopStatus::no_lqr: return "no LQR";
  }
  return "?";
}

double SlowestMode::damping() const {
  if (!std::isfinite(slowest.real())) return std::nan("");
  return std::abs(slowest) > 0.0 ? -slowest.real() / std::abs(slowest) : 0.0;
}

std::vector<std::complex<double>> closed_loop_eigenvalues(const CraneModel& model, double theta3, const Matrix28& K) {
  const Linearization lin = linearize_at_equilibrium(model, Vector2(theta3, 0.0));
  const Eigen::EigenSolver<Matrix8> eig(closed_loop(lin.A, lin.B, K), false);
  return {eig.eigenvalues().data(), eig.eigenvalues().data() + 8};
}

SlowestMode slowest_mode(const CraneModel& model, double theta3, const Matrix28& K) {
  const std::vector<std::complex<double>> eigenvalues = closed_loop_eigenvalues(model, theta3, K);
  SlowestMode c;
  c.slowest = eigenvalues[0];
  for (int i = 1; i < 8; ++i)
    if (eigenvalues[i].real() > c.slowest.real()) c.slowest = eigenvalues[i];
  c.slowest = {c.slowest.real(), std::abs(c.slowest.imag())};
  c.status = c.max_real() < -kMarginalRealPart  ? LoopStatus::stable
             : c.max_real() <= kMarginalRealPart ? LoopStatus::marginal
                                                 : LoopStatus::unstable;
  return c;
}

std::vector<double> pitch_grid(double lo, double hi) {
  std::vector<double> grid;
  const double lo_deg = lo / kDeg, hi_deg = hi / kDeg;
  const long first = std::lround(std::ceil(lo_deg - 1e-9)), last = std::lround(std::floor(hi_deg + 1e-9));
  if (std::abs(lo_deg - static_cast<double>(first)) > 1e-9) grid.push_back(lo);
  for (long d = first; d <= last; ++d) grid.push_back(static_cast<double>(d) * kDeg);
  if (std::abs(hi_deg - static_cast<double>(last)) > 1e-9) grid.push_back(hi);
  return grid;
}

double stability_boundary(const CraneModel& model, const Matrix28& K, double a, double b) {
  const bool stable_at_a = slowest_mode(model, a, K).stable();
  for (int i = 0; i < 60 && std::abs(b - a) > 1e-9; ++i) {
    const double mid = 0.5 * (a + b);
    (slowest_mode(model, mid, K).stable() == stable_at_a ? a : b) = mid;
  }
  return 0.5 * (a + b);
}

FineCheck fine_check(const CraneModel& model, const GainSchedule& table, double lo, double hi) {
  FineCheck f;
  bool open = false;
  const long steps = std::lround(std::floor((hi - lo) / kFineStep + 1e-9));
  for (long i = 0; i <= steps; ++i) {
    const double theta3 = lo + static_cast<double>(i) * kFineStep;
    const SlowestMode c = slowest_mode(model, theta3, interpolate_gain(table, theta3));
    if (c.max_real() > f.worst_max_real && c.status != LoopStatus::marginal) {
      f.worst_max_real = c.max_real();
      f.worst_theta3 = theta3;
    }
    if (c.status == LoopStatus::unstable) {
      if (!open) f.unstable.emplace_back(theta3, theta3);
      f.unstable.back().second = theta3;
      open = true;
    } else {
      open = false;
    }
  }
  return f;
}

const SlowestMode& mode(const SweepPoint& p, SweepGain gain) {
  switch (gain) {
    case SweepGain::fixed: return p.fixed;
    case SweepGain::scheduled: return p.scheduled;
    case SweepGain::table: return p.table.value();
  }
  return p.fixed;
}

LoopSweep sweep_closed_loop(const CraneModel& model, const Matrix28& K, const LqrWeights& weights, const GainSchedule& table,
                            double pitch_min, double pitch_max) {
  LoopSweep out;
  for (const double theta3 : pitch_grid(pitch_min, pitch_max)) {
    SweepPoint p;
    p.theta3 = theta3;
    p.fixed = slowest_mode(model, theta3, K);
    const LqrDesign local = design_lqr(model, theta3, weights);
    if (local.ok) {
      p.scheduled = slowest_mode(model, theta3, local.K);
    } else {
      p.scheduled.status = LoopStatus::no_lqr;
      p.scheduled.message = local.message;
    }
    if (!table.empty()) p.table = slowest_mode(model, theta3, interpolate_gain(table, theta3));
    out.points.push_back(p);
  }
  if (!table.empty()) out.table_fine = fine_check(model, table, pitch_min, pitch_max);
  const std::vector<SweepPoint>& sweep = out.points;
  for (std::size_t i = 1; i < sweep.size(); ++i)
    if (sweep[i].fixed.stable() != sweep[i - 1].fixed.stable())
      out.fixed_boundaries.push_back(stability_boundary(model, K, sweep[i - 1].theta3, sweep[i].theta3));
  return out;
}

PitchRanges stable_ranges(const std::vector<SweepPoint>& points, SweepGain gain) {
  PitchRanges ranges;
  bool open = false;
  for (const SweepPoint& p : points) {
    if (mode(p, gain).stable()) {
      if (!open) ranges.emplace_back(p.theta3, p.theta3);
      ranges.back().second = p.theta3;
      open = true;
    } else {
      open = false;
    }
  }
  return ranges;
}

const SweepPoint* weakest_damped(const std::vector<SweepPoint>& points, SweepGain gain) {
  const SweepPoint* weakest = nullptr;
  for (const SweepPoint& p : points)
    if (mode(p, gain).stable() && (weakest == nullptr || mode(p, gain).damping() < mode(*weakest, gain).damping())) weakest = &p;
  return weakest;
}

}  // namespace boomgov
