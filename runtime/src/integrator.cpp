#include "boomgov/runtime/integrator.hpp"

namespace boomgov {

bool rk4_step(const CraneModel& model, Vector8& x, const Vector2& u, double h) noexcept {
  Vector8 k1, k2, k3, k4;
  if (!state_derivative(model, x, u, k1)) return false;
  if (!state_derivative(model, x + 0.5 * h * k1, u, k2)) return false;
  if (!state_derivative(model, x + 0.5 * h * k2, u, k3)) return false;
  if (!state_derivative(model, x + h * k3, u, k4)) return false;
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return x.allFinite();
}

bool rk4_step(const CraneModel& model, Vector8& x, const Vector2& u, const Vector3& F, double h) noexcept {
  Vector8 k1, k2, k3, k4;
  if (!state_derivative(model, x, u, F, k1)) return false;
  if (!state_derivative(model, x + 0.5 * h * k1, u, F, k2)) return false;
  if (!state_derivative(model, x + 0.5 * h * k2, u, F, k3)) return false;
  if (!state_derivative(model, x + h * k3, u, F, k4)) return false;
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return x.allFinite();
}

}  // namespace boomgov
