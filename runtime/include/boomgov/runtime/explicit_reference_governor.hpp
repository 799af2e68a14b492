#pragma once
// The Explicit Reference Governor of the paper's section 3.2, in discrete time with the one-step
// check of its ref [19] (docs/erg.md gives every equation as implemented and what changed).
// Built once from a compiled artifact; step() neither allocates nor throws.

#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/reference_governor.hpp"

namespace boomgov {

class ExplicitReferenceGovernor final : public ReferenceGovernor {
 public:
  // `prediction_model` is the model of the one-step prediction (the artifact's design kinematics).
  ExplicitReferenceGovernor(const Artifact& artifact, const Controller& controller, const CraneModel& prediction_model);

  GovernorOutput reset(const Vector8& x0, const Vector2& v0) noexcept override;
  GovernorOutput step(const Vector8& x, const Vector2& requested) noexcept override;

  // Dynamic safety margin Delta(x, v) = k min(min_i Delta_i, min_j max_l Delta_jl) (eqs 22, 24)
  // and the constraint that sets it: 0..n-1 a stand-alone constraint, n + j polygon j.
  double safety_margin(const Vector8& x, const Vector2& v, int& limiting) noexcept;
  // Navigation field rho(r, v) = attraction + repulsion (eqs 25-28), using the maximising
  // half-plane of each polygon from the last safety_margin() call.
  Vector2 navigation_field(const Vector2& requested, const Vector2& v) const noexcept;
  // Name of a constraint index as returned by safety_margin().
  std::string describe(int limiting) const;
  // True if the state lies inside no polygon and satisfies every stand-alone constraint.
  bool state_admissible(const Vector8& x) const noexcept;
  const Vector2& applied() const { return applied_; }

 private:
  struct HalfPlane {
    Vector8 beta;
    double d;
    Matrix8 P;
    Vector2 beta_v;       // the part of beta acting on v = (theta3, theta4)
    double beta_v_norm;   // 0 for constraints that do not involve v (swing)
  };
  struct Polygon {
    int first_edge, edge_count;
  };

  double half_plane_margin(const HalfPlane& h, const Vector8& x, const Vector2& v) const noexcept;
  bool predict(Vector8& x, const Vector2& v) const noexcept;

  std::vector<HalfPlane> constraints_, edges_;
  std::vector<Polygon> polygons_;
  std::vector<int> maximising_edge_;  // per polygon, from the last safety_margin()
  std::vector<std::string> names_;
  Controller controller_;
  CraneModel prediction_model_;
  ErgParameters erg_;
  double plant_step_;
  int prediction_steps_, control_every_;
  Vector2 applied_ = Vector2::Zero();
  double still_time_ = 0.0;
  bool infeasible_ = false;
};

}  // namespace boomgov
