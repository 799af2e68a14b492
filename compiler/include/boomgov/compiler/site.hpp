#pragma once
// A site description (docs/formats.md, "Site file"): the crane, its controller, the limits, the
// obstacles, the governor's tuning and named scenarios. Plain data; loaded by site_loader.hpp.

#include <optional>
#include <string>
#include <vector>

#include "boomgov/compiler/octree.hpp"
#include "boomgov/runtime/crane_parameters.hpp"
#include "boomgov/runtime/erg_parameters.hpp"
#include "boomgov/compiler/lqr.hpp"
#include "boomgov/runtime/safety.hpp"
#include "boomgov/runtime/uncertainty.hpp"
#include "boomgov/simulation/scenario.hpp"
#include "boomgov/simulation/simulator.hpp"

namespace boomgov {

struct ControllerDesign {
  double design_pitch = 1.0471975511965976;  // theta3v of the LQR design point [rad] (pi/3)
  LqrWeights weights;
  std::optional<Matrix28> gain;              // a given K instead of the LQR design
  // Gain scheduling: true / false when the site says so; unset, the compiler schedules K
  // wherever the fixed K does not certify the pitch range (docs/erg.md, "Certified pitch range").
  std::optional<bool> gain_schedule;
  int schedule_points = 57;                  // grid over the pitch range
  double schedule_exclusion = 0.0349065850398866;  // no design within this of pi/2 [rad] (2 deg)
  // controller.integral (LQI, docs/erg.md "Integral action"): on when weights.integral is set.
  double integral_limit = 1.0;               // anti-windup clamp |xi_i| [rad s]
};
inline const Vector2 kDefaultIntegralWeights = Vector2(1e3, 1e3);  // of xi3, xi4

// The payloads the artifact covers (docs/formats.md, crane.payload_range and payload_accuracy):
// the runtime is told each lift's payload as a load cell measures it, measured = true (1 + e)
// with |e| <= accuracy.
struct PayloadRange {
  double lo = 0.0, hi = 0.0;  // measured payloads [kg]; by default the nominal payload_mass alone
  double accuracy = 0.0;      // a fraction: 0.05 for +-5 %; 0 by default without a range, 0.05 with one
  bool declared = false;      // crane.payload_range given
};

struct SiteLimits {
  double pitch_min = 0.17453292519943295;  // pi/18 [rad]
  double pitch_max = 2.792526803190927;    // 8 pi/9 [rad]
  double swing = 0.08726646259971647;      // pi/36 [rad]
  std::optional<double> yaw_min, yaw_max;  // a yaw range makes two linear constraints
  std::optional<double> torque_u3, torque_u4;  // |u3| <= , |u4| <= [N m]
};

struct CompilerSettings {
  double tolerance = 0.008726646259971648;  // 0.5 deg: how far a polygon edge may stand outside its image [rad]
  double decay_rate = 0.0;                  // alpha of the Lyapunov LMI; 0 = a fraction of the slowest mode
  double q_max = 100.0;                     // Q = P^-1 <= q_max I (normalised directions), docs/compiler.md
  double stability_margin = 0.02;           // decay rate the inner loop must keep at every applied pitch [1/s]
  double yaw_span_min = -6.283185307179586; // yaw range the obstacle images must cover [rad]
  double yaw_span_max = 6.283185307179586;
  // Embed the images of the boom, hook block and ballast arm (docs/compiler.md s.1b). Off only to
  // show what the load's images alone let through.
  bool body_images = true;
  // Lyapunov sets over the applied pitch (pitch_table, the default; docs/erg.md "Lyapunov sets
  // over the pitch range"), or one P per constraint at controller.design_pitch (design_pitch: the
  // paper's scheme, certified only near the design pitch; heavy payloads break limits with it).
  bool pitch_table = true;
};

// A scanned site's octree (docs/formats.md, "scan"): its boxes are appended to Site::obstacles
// when the site is loaded.
struct SiteScan {
  std::string file;           // as written in the site file
  std::string resolved_path;  // relative to the site file's directory
  OctreeBoxSettings settings;
  OctreeBoxes result;         // what the octree gave (statistics; the boxes are in obstacles)
};

struct Site {
  std::string path;          // as given on the command line (for messages)
  std::string canonical_path;  // absolute, symlinks resolved, when read from a file: what an artifact records
  std::string content_hash;  // of the file's bytes
  std::string name;
  std::string description;
  CraneParameters crane;
  PayloadRange payload;
  PlantModel design_kinematics = PlantModel::exact;  // model of the governor's one-step prediction
  ControllerDesign controller;
  SiteLimits limits;
  DeclaredUncertainty uncertainty;  // the constraints are tightened for it (tightening.hpp)
  double load_radius = 0.0;  // [m]
  CraneBodies bodies;        // boom (and hook block, ballast arm) sizes; radius 0 by default
  std::optional<double> ground_z;  // [m]
  std::vector<Box> obstacles;  // the listed boxes, then the scan's
  std::optional<SiteScan> scan;
  ErgParameters erg;
  CompilerSettings compiler;
  SimulationSettings simulation;
  std::vector<Scenario> scenarios;

  const Scenario* find_scenario(const std::string& scenario_name) const {
    for (const Scenario& s : scenarios)
      if (s.name == scenario_name) return &s;
    return nullptr;
  }
};

}  // namespace boomgov
