#include "boomgov/runtime/gain_schedule.hpp"

#include <algorithm>

namespace boomgov {

Matrix28 interpolate_gain(const GainSchedule& schedule, double theta3) {
  const std::vector<double>& grid = schedule.theta3;
  if (grid.size() == 1 || theta3 <= grid.front()) return schedule.gains.front();
  if (theta3 >= grid.back()) return schedule.gains.back();
  const auto upper = std::upper_bound(grid.begin(), grid.end(), theta3);
  const std::size_t i = static_cast<std::size_t>(upper - grid.begin());
  const double w = (theta3 - grid[i - 1]) / (grid[i] - grid[i - 1]);
  return (1.0 - w) * schedule.gains[i - 1] + w * schedule.gains[i];
}

}  // namespace boomgov
