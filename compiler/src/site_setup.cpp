#include "boomgov/compiler/site_setup.hpp"

#include "boomgov/compiler/site_loader.hpp"

namespace boomgov {

CraneModel crane_model(const Site& site, PlantModel kinematics) { return {site.crane, kinematics}; }

Controller design_controller(const Site& site) {
  Controller c;
  c.model = crane_model(site, site.design_kinematics);
  if (site.controller.gain) {
    c.gain = *site.controller.gain;
  } else {
    const LqrDesign design = design_lqr(c.model, site.controller.design_pitch, site.controller.weights);
    if (!design.ok) throw InputError(site.path + ": controller: LQR design failed at design_pitch: " + design.message);
    c.gain = design.K;
  }
  if (site.controller.gain_schedule) {
    std::string error;
    if (!design_gain_schedule(c.model, site.controller.weights, site.limits.pitch_min, site.limits.pitch_max,
                              site.controller.schedule_points, site.controller.schedule_exclusion, c.schedule, error))
      throw InputError(site.path + ": controller.gain_schedule: " + error);
  }
  return c;
}

SafetyLimits safety_limits(const Site& site) {
  SafetyLimits l;
  l.theta3_min = site.limits.pitch_min;
  l.theta3_max = site.limits.pitch_max;
  l.swing_limit = site.limits.swing;
  l.load_radius = site.load_radius;
  l.ground_z = site.ground_z.value_or(-1e9);
  l.boxes = site.obstacles;
  return l;
}

}  // namespace boomgov
