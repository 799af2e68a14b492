#pragma once
// What a site declares it does not know exactly (docs/formats.md, "uncertainty"), and what the
// compiler took off the constraints for it (compiler/.../tightening.hpp, docs/robustness.md,
// "Tightening for declared uncertainty"). Plain data: the artifact records both, so that what a
// compiled site is safe against can be read from the file.

namespace boomgov {

struct DeclaredUncertainty {
  double wind_mean = 0.0;       // [N] steady horizontal force on the load, any direction
  double wind_gust = 0.0;       // [N] bound on the gust on top of it
  double noise_angle = 0.0;     // [rad] bound on the error of every measured angle
  double noise_rate = 0.0;      // [rad/s] bound on the error of every measured rate
  double rope_tolerance = 0.0;  // the true rope length lies in l (1 +- rope_tolerance)
  bool declared() const {
    return wind_mean > 0.0 || wind_gust > 0.0 || noise_angle > 0.0 || noise_rate > 0.0 || rope_tolerance > 0.0;
  }
};

// What the compiler takes off the site's limits for the declared uncertainty.
struct ConstraintTightening {
  double swing = 0.0;        // [rad] off the swing limit
  double pitch = 0.0;        // [rad] off each end of the pitch range
  double yaw = 0.0;          // [rad] off each end of a declared yaw range
  double load_radius = 0.0;  // [m] added to the load's radius (obstacle inflation and the ground)
  double body_clearance = 0.0;  // [m] added to the boom's, hook block's and ballast arm's clearance
  double torque_u3 = 0.0;    // [N m] off limits.torque.u3 (0 without that limit)
  double torque_u4 = 0.0;    // [N m] off limits.torque.u4
  // [1/s] the decay rate the inner loop must keep where v is applied, raised above the site's
  // compiler.stability_margin when wind is declared (0: not raised): near 90 deg the loop is
  // lightly damped and a bounded force's effect is largest.
  double stability_margin = 0.0;
};

}  // namespace boomgov
