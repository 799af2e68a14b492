#include "boomgov/compiler/swing_margin.hpp"

#include <cmath>
#include <stdexcept>

namespace boomgov {

SwingMargin swing_margin(double rope_length, double swing_limit, PlantModel kinematics) {
  if (!(rope_length >= 0.0) || !(swing_limit >= 0.0))
    throw std::invalid_argument("swing_margin: rope length and swing limit must be >= 0");
  // The box corner |theta1| = |theta2| = tm is the largest combined swing.
  const double combined_squared = 2.0 * swing_limit * swing_limit;
  SwingMargin margin;
  margin.horizontal = rope_length * std::sqrt(combined_squared);
  if (kinematics == PlantModel::exact) {
    if (!(combined_squared < 1.0))
      throw std::invalid_argument("swing_margin: 2 tm^2 must be < 1 for the exact pendulum");
    // 1 - sqrt(1 - s) written without cancellation for small s.
    margin.vertical_rise = rope_length * combined_squared / (1.0 + std::sqrt(1.0 - combined_squared));
  } else {
    margin.vertical_rise = rope_length * 0.5 * combined_squared;
  }
  return margin;
}

Box inflate(const Box& box, double horizontal, double vertical) {
  Box grown = box;
  const Vector3 by(horizontal, horizontal, vertical);
  grown.min -= by;
  grown.max += by;
  return grown;
}

}  // namespace boomgov
