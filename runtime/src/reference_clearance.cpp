#include "boomgov/runtime/reference_clearance.hpp"

#include <algorithm>
#include <limits>

namespace boomgov {

ReferenceClearance reference_clearance(const Artifact& a, const Vector2& v) {
  ReferenceClearance out{std::numeric_limits<double>::infinity(), -1};
  auto consider = [&](double distance, std::size_t index) {
    if (distance < out.distance) out = {distance, static_cast<int>(index)};
  };
  for (std::size_t i = 0; i < a.constraints.size(); ++i) {
    const LinearConstraint& c = a.constraints[i];
    const Vector2 beta_v(c.beta(2), c.beta(3));
    if (beta_v.norm() == 0.0) continue;
    consider((c.d - beta_v.dot(v)) / beta_v.norm(), i);
  }
  for (std::size_t j = 0; j < a.polygons.size(); ++j) {
    double distance = -std::numeric_limits<double>::infinity();
    for (const int e : a.polygons[j].edges) {
      const LinearConstraint& c = a.edges[static_cast<std::size_t>(e)];
      distance = std::max(distance, c.d - c.beta(2) * v(0) - c.beta(3) * v(1));
    }
    consider(distance, a.constraints.size() + j);
  }
  return out;
}

}  // namespace boomgov
