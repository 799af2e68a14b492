// The closed-loop analysis behind `boomgov design` (boomgov/compiler/loop_sweep.hpp), on the
// paper's crane (exact kinematics) with the LQR of the design point 60 deg: its grid, its slowest
// mode against the runtime's closed loop, and what the physics fixes: at theta3v = 90 deg the
// radial swing is an undamped pendulum whatever K is (docs/model.md), so the fixed K's stability
// changes there and no LQR exists there, and the least damped stable point is the grid's next
// to it.
#include <gtest/gtest.h>

#include <numbers>

#include "boomgov/compiler/loop_sweep.hpp"
#include "boomgov/runtime/closed_loop.hpp"

namespace boomgov {
namespace {

const CraneModel kModel{CraneParameters{}, PlantModel::exact};

Matrix28 design_gain() {
  const LqrDesign design = design_lqr(kModel, 60 * kDeg, LqrWeights{});
  EXPECT_TRUE(design.ok) << design.message;
  return design.K;
}

const LoopSweep& paper_sweep() {
  static const LoopSweep sweep = [] {
    GainSchedule table;
    std::string error;
    EXPECT_TRUE(design_gain_schedule(kModel, LqrWeights{}, 10 * kDeg, 160 * kDeg, 57, 2 * kDeg, table, error)) << error;
    return sweep_closed_loop(kModel, design_gain(), LqrWeights{}, table, 10 * kDeg, 160 * kDeg);
  }();
  return sweep;
}

TEST(LoopSweep, TheGridIsEveryWholeDegreeAndTheEnds) {
  const std::vector<double> whole = pitch_grid(10 * kDeg, 12 * kDeg);
  ASSERT_EQ(whole.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(whole[static_cast<std::size_t>(i)], (10 + i) * kDeg);
  const std::vector<double> ends = pitch_grid(10.5 * kDeg, 12.25 * kDeg);
  ASSERT_EQ(ends.size(), 4u);
  EXPECT_DOUBLE_EQ(ends.front(), 10.5 * kDeg);
  EXPECT_DOUBLE_EQ(ends[1], 11 * kDeg);
  EXPECT_DOUBLE_EQ(ends.back(), 12.25 * kDeg);
}

// The slowest mode is the runtime's A - B K (closed_loop.hpp) read by its largest real part; the
// upper one of a complex pair; zeta = -Re / |lambda|.
TEST(LoopSweep, TheSlowestModeIsTheClosedLoopsLargestRealPart) {
  const Matrix28 K = design_gain();
  for (const double deg : {10.0, 45.0, 60.0, 89.0, 91.0, 135.0}) {
    const Linearization lin = linearize_at_equilibrium(kModel, Vector2(deg * kDeg, 0.0));
    const SlowestMode m = slowest_mode(kModel, deg * kDeg, K);
    EXPECT_EQ(m.max_real(), largest_real_part(closed_loop(lin.A, lin.B, K))) << deg;
    EXPECT_GE(m.slowest.imag(), 0.0) << deg;
    EXPECT_DOUBLE_EQ(m.damping(), -m.slowest.real() / std::abs(m.slowest)) << deg;
    EXPECT_EQ(m.status, m.max_real() < -kMarginalRealPart ? LoopStatus::stable : LoopStatus::unstable) << deg;
    int at_max = 0;
    for (const std::complex<double> z : closed_loop_eigenvalues(kModel, deg * kDeg, K)) at_max += z.real() == m.max_real();
    EXPECT_GE(at_max, 1) << deg;
  }
  EXPECT_EQ(slowest_mode(kModel, 90 * kDeg, K).status, LoopStatus::marginal);
}

TEST(LoopSweep, TheFixedGainIsStableBelowNinetyDegreesOnly) {
  const LoopSweep& s = paper_sweep();
  ASSERT_EQ(s.points.size(), 151u);
  const PitchRanges fixed = stable_ranges(s.points, SweepGain::fixed);
  ASSERT_EQ(fixed.size(), 1u);
  EXPECT_DOUBLE_EQ(fixed[0].first, 10 * kDeg);
  EXPECT_DOUBLE_EQ(fixed[0].second, 89 * kDeg);
  // One change of stability, between 89 and 90 deg (90 is marginal, not stable), bisected onto 90.
  ASSERT_EQ(s.fixed_boundaries.size(), 1u);
  EXPECT_NEAR(s.fixed_boundaries[0], std::numbers::pi / 2, 1e-8);
  const Matrix28 K = design_gain();
  EXPECT_TRUE(slowest_mode(kModel, s.fixed_boundaries[0] - 1e-7, K).stable());
  EXPECT_FALSE(slowest_mode(kModel, s.fixed_boundaries[0] + 1e-7, K).stable());
  // The least damped stable point is the last before the boundary; brute force over the grid.
  const SweepPoint* weakest = weakest_damped(s.points, SweepGain::fixed);
  ASSERT_NE(weakest, nullptr);
  EXPECT_DOUBLE_EQ(weakest->theta3, 89 * kDeg);
  for (const SweepPoint& p : s.points) {
    if (!p.fixed.stable()) continue;
    EXPECT_GE(p.fixed.damping(), weakest->fixed.damping()) << p.theta3 / kDeg;
  }
}

TEST(LoopSweep, AnLqrAtEachPitchStabilisesAllButNinetyDegrees) {
  const LoopSweep& s = paper_sweep();
  for (const SweepPoint& p : s.points) {
    if (std::abs(p.theta3 - std::numbers::pi / 2) < 1e-9) {
      EXPECT_EQ(p.scheduled.status, LoopStatus::no_lqr);
      EXPECT_FALSE(p.scheduled.message.empty());
      EXPECT_TRUE(std::isnan(p.scheduled.damping()));
    } else {
      EXPECT_TRUE(p.scheduled.stable()) << p.theta3 / kDeg;
    }
  }
  const PitchRanges scheduled = stable_ranges(s.points, SweepGain::scheduled);
  ASSERT_EQ(scheduled.size(), 2u);
  EXPECT_DOUBLE_EQ(scheduled[0].second, 89 * kDeg);
  EXPECT_DOUBLE_EQ(scheduled[1].first, 91 * kDeg);
  // The interpolated table (no node within 2 deg of 90) is stable where the pointwise LQR is,
  // on the 1 deg grid and between its nodes.
  EXPECT_EQ(stable_ranges(s.points, SweepGain::table), scheduled);
  ASSERT_TRUE(s.table_fine.has_value());
  EXPECT_TRUE(s.table_fine->unstable.empty());
  EXPECT_LT(s.table_fine->worst_max_real, 0.0);
}

}  // namespace
}  // namespace boomgov
