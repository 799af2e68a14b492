#pragma once
// What a site description implies for a run: the crane models, the designed inner loop and the
// limits a run is checked against.

#include "boomgov/compiler/site.hpp"
#include "boomgov/runtime/controller.hpp"
#include "boomgov/runtime/safety.hpp"

namespace boomgov {

CraneModel crane_model(const Site& site, PlantModel kinematics);
// The LQR at the design pitch (or the site's fixed gain), and the schedule when enabled.
// Throws InputError when a design fails.
Controller design_controller(const Site& site);
SafetyLimits safety_limits(const Site& site);

}  // namespace boomgov
