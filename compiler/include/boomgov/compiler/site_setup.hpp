#pragma once
// What a site description implies for a run: the crane models, the designed inner loop and the
// limits a run is checked against.

#include "boomgov/compiler/loop_certificate.hpp"
#include "boomgov/compiler/site.hpp"
#include "boomgov/runtime/controller.hpp"
#include "boomgov/runtime/safety.hpp"

namespace boomgov {

CraneModel crane_model(const Site& site, PlantModel kinematics);
// The LQR at the design pitch (or the site's fixed gain), and the schedule when enabled, or,
// when the site leaves controller.gain_schedule.enabled unset and gives no K, when the fixed K
// does not certify [pitch_min, pitch_ceiling] (loop_certificate.hpp). Throws InputError when a
// design fails.
Controller design_controller(const Site& site);
// Whether that K is scheduled (the site's choice, or the nominal fixed K's certificate).
bool schedules_gain(const Site& site);
// The same design on the model with another payload [kg] (a load case), scheduled or not.
Controller design_controller(const Site& site, double payload, bool schedule);
// The highest pitch the load may take: limits.pitch's upper end, or lower where the load at rest
// would reach ground_z (L cos theta3 - l - r >= ground_z) [rad].
double pitch_ceiling(const Site& site);
// simulation.control_period [s].
double control_period(const Site& site);
// Whether the certificate is one interval spanning [lo, hi].
bool covers(const LoopCertificate& certificate, double lo, double hi);
SafetyLimits safety_limits(const Site& site);

}  // namespace boomgov
