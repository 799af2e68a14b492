#pragma once
// The margin the compiler takes off a site's constraints for the uncertainty the site declares
// (`uncertainty`: wind, measurement noise, rope length; docs/robustness.md, "Tightening for
// declared uncertainty"): the constraints are embedded for the tightened site, while a run is
// still judged against the declared limits.

#include "boomgov/compiler/site.hpp"
#include "boomgov/runtime/uncertainty.hpp"

namespace boomgov {

// All zero when the site declares nothing. Throws InputError (one line naming `uncertainty`)
// when the margin leaves no swing, pitch or yaw range.
ConstraintTightening tightening_for(const Site& site);
// The site with the tightening applied: the swing limit and the pitch (and yaw) range shrink,
// the load's radius grows (obstacle inflation and the ground).
Site tightened(const Site& site, const ConstraintTightening& tightening);

}  // namespace boomgov
