#pragma once
// How far a reference v = (theta3, theta4) lies inside the artifact's constraints, in the plane
// of v: the least of each stand-alone constraint's signed distance (d - beta_v^T v) / |beta_v|
// (those whose beta has a (theta3, theta4) part; the swing bounds have none) and each polygon's
// largest d - beta^T v over its edges (outside the polygon across one edge; an edge's beta is a
// unit vector). Positive where v is admissible at rest. The compiler warns of a scenario target
// closer than erg.delta, where the navigation field stops short of it (docs/erg.md); the
// campaign draws its goals farther than that.

#include "boomgov/runtime/artifact.hpp"

namespace boomgov {

struct ReferenceClearance {
  double distance = 0.0;  // [rad]; +infinity with no constraint that bounds v
  // What sets it, numbered as ExplicitReferenceGovernor::describe() takes it: i the stand-alone
  // constraint i, constraints.size() + j polygon j; -1 with none. The first of equal distances.
  int nearest = -1;
};

ReferenceClearance reference_clearance(const Artifact& artifact, const Vector2& v);

}  // namespace boomgov
