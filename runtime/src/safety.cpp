#include "boomgov/runtime/safety.hpp"

#include <algorithm>
#include <cmath>

namespace boomgov {

double signed_distance(const Box& box, const Vector3& point) {
  const Vector3 centre = 0.5 * (box.min + box.max), half = 0.5 * (box.max - box.min);
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Vector3 d = point - centre;
  // Point in the box's own frame.
  const Vector3 local(c * d(0) + s * d(1), -s * d(0) + c * d(1), d(2));
  const Vector3 excess = local.cwiseAbs() - half;
  const double outside = excess.cwiseMax(0.0).norm();
  const double inside = std::min(excess.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace boomgov
