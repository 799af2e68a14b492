#pragma once
// The fixed-step RK4 integration of the crane model (docs/model.md): the governor's one-step
// prediction, and the simulator's plant.

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov {

// One RK4 step of length h [s] with u held. False if the state left the model's domain.
bool rk4_step(const CraneModel& model, Vector8& x, const Vector2& u, double h) noexcept;
// The same with a force on the payload held over the step (crane frame) [N].
bool rk4_step(const CraneModel& model, Vector8& x, const Vector2& u, const Vector3& load_force, double h) noexcept;

}  // namespace boomgov
