#include "boomgov/runtime/gain_schedule.hpp"

#include <algorithm>

namespace boomgov {
namespace {

template <typename Gain>
Gain interpolate(const std::vector<double>& grid, const std::vector<Gain>& gains, double theta3) {
  if (grid.size() == 1 || theta3 <= grid.front()) return gains.front();
  if (theta3 >= grid.back()) return gains.back();
  const auto upper = std::upper_bound(grid.begin(), grid.end(), theta3);
  const std::size_t i = static_cast<std::size_t>(upper - grid.begin());
  const double w = (theta3 - grid[i - 1]) / (grid[i] - grid[i - 1]);
  return (1.0 - w) * gains[i - 1] + w * gains[i];
}

}  // namespace

Matrix28 interpolate_gain(const GainSchedule& schedule, double theta3) {
  return interpolate(schedule.theta3, schedule.gains, theta3);
}

Matrix2 interpolate_integral_gain(const GainSchedule& schedule, double theta3) {
  return interpolate(schedule.theta3, schedule.integral_gains, theta3);
}

}  // namespace boomgov
