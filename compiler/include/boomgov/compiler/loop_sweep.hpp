#pragma once
// The closed-loop analysis behind `boomgov design` (docs/model.md, sections 7 and 12): the
// inner loop A(theta3v) - B(theta3v) K linearised at every whole degree of the pitch range,
// summarised by its slowest mode, with the design point's fixed K, with K by LQR at each theta3v
// and with the interpolated schedule table; where the fixed K's stability changes (bisection);
// and the table between its nodes on a fine grid. Plain data in and out: the command only
// formats it. Eigen only (boomgov::design).

#include <cmath>
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "boomgov/compiler/lqr.hpp"
#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/runtime/gain_schedule.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {

// |max Re lambda| below this [1/s] is "marginal": at theta3v = pi/2 the radial swing is an
// undamped pendulum whatever K is, and rounding leaves a real part of order 1e-16 either sign.
inline constexpr double kMarginalRealPart = 1e-9;

enum class LoopStatus { stable, marginal, unstable, no_lqr };
const char* to_string(LoopStatus s);  // "stable", "marginal", "unstable", "no LQR"

// The closed loop at one theta3v summarised by its slowest mode (largest real part).
struct SlowestMode {
  LoopStatus status = LoopStatus::no_lqr;
  std::complex<double> slowest{std::nan(""), std::nan("")};  // the upper one of a complex pair
  std::string message;                                        // with no_lqr: why there is no LQR
  double max_real() const { return slowest.real(); }
  // zeta = -Re / |lambda|: 1 for a real stable mode, negative when it grows; NaN with no LQR.
  double damping() const;
  bool stable() const { return status == LoopStatus::stable; }
};

// The eigenvalues of A - B K, linearised at rest at theta3 (the solver's order).
std::vector<std::complex<double>> closed_loop_eigenvalues(const CraneModel& model, double theta3, const Matrix28& K);
SlowestMode slowest_mode(const CraneModel& model, double theta3, const Matrix28& K);

// theta3v over [lo, hi]: every whole degree, plus the ends when they are not whole degrees.
std::vector<double> pitch_grid(double lo, double hi);

// The pitch between a and b where the stability of the loop with K changes (bisection to 1e-9 rad).
double stability_boundary(const CraneModel& model, const Matrix28& K, double a, double b);

// The interpolated table between its nodes: a 1 deg sweep can miss where it goes wrong (the
// interpolated theta1 gain changes sign where the table says, not where m l L cos theta3 does).
inline constexpr double kFineStep = 0.01 * kDeg;
using PitchRanges = std::vector<std::pair<double, double>>;  // [theta3v first, theta3v last] [rad]
struct FineCheck {
  PitchRanges unstable;  // ranges of fine grid points with max Re > kMarginalRealPart
  double worst_theta3 = 0.0, worst_max_real = -1e300;  // the largest max Re of a point not marginal
};
FineCheck fine_check(const CraneModel& model, const GainSchedule& table, double lo, double hi);

struct SweepPoint {
  double theta3 = 0.0;              // theta3v [rad]
  SlowestMode fixed;                // the design point's K
  SlowestMode scheduled;            // K by LQR at theta3v
  std::optional<SlowestMode> table; // the interpolated schedule table, where there is one
};
enum class SweepGain { fixed, scheduled, table };
const SlowestMode& mode(const SweepPoint& p, SweepGain gain);

struct LoopSweep {
  std::vector<SweepPoint> points;        // over pitch_grid(pitch_min, pitch_max)
  std::vector<double> fixed_boundaries;  // where the fixed K's stability changes between two points [rad]
  std::optional<FineCheck> table_fine;   // with a table
};
// K the design point's gain, weights those of the LQR at each theta3v, table empty for none.
LoopSweep sweep_closed_loop(const CraneModel& model, const Matrix28& K, const LqrWeights& weights, const GainSchedule& table,
                            double pitch_min, double pitch_max);

// Intervals of consecutive points where the loop of `gain` is stable (the table's: only with one).
PitchRanges stable_ranges(const std::vector<SweepPoint>& points, SweepGain gain);
// The stable point whose slowest mode is least damped (the first of equals); nullptr if none.
const SweepPoint* weakest_damped(const std::vector<SweepPoint>& points, SweepGain gain);

}  // namespace boomgov
