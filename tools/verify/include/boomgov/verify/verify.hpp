#pragma once
// boomgov verify (docs/verify.md): replay a trajectory and measure the load and the rope against
// the original geometry in Cartesian space. Written apart from the compiler on purpose: its own
// forward kinematics, no joint-space images, no inflation, so that a compiler bug shows up here.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "boomgov/report/trajectory_reader.hpp"
#include "boomgov/runtime/safety.hpp"

namespace boomgov::verify {

struct CraneGeometry {
  double boom_length = 0.0;  // L [m]
  double rope_length = 0.0;  // l [m]
  double load_radius = 0.0;  // [m]
  // The crane's bodies, measured as they are (radius only; the clearance is the compiler's margin):
  // the boom, the capsule from the pivot to the tip; the ballast arm, the capsule from the pivot to
  // L1 behind it; a hook block, a ball at the tip (hook_radius 0: none) [m].
  double boom_radius = 0.0;
  double ballast_length = 0.0, ballast_radius = 0.0;
  double hook_radius = 0.0;
};

// Forward kinematics of the physical crane (exact pendulum, docs/model.md): the boom tip
// L (sin theta3 e_r + cos theta3 e_z) and the load l (theta1 e_r + theta2 e_t - sqrt(1 - theta1^2 - theta2^2) e_z)
// below it, with e_r, e_t the radial and tangential directions of the yaw theta4.
Vector3 tip_position(const CraneGeometry& crane, const Vector4& q);
Vector3 load_point(const CraneGeometry& crane, const Vector4& q);
// The ballast arm's end, L1 along -(sin theta3 e_r + cos theta3 e_z).
Vector3 ballast_end(const CraneGeometry& crane, const Vector4& q);

// A body's closest approach to one obstacle over the run.
struct BodyClearance {
  double value = std::numeric_limits<double>::infinity();  // min of distance minus radius [m]
  double time = 0.0;
  Vector3 at = Vector3::Zero();  // nearest point of the body's axis then
};

// One named obstacle; a scan's is many boxes (merged voxels).
struct Obstacle {
  std::string name;
  std::vector<Box> parts;
};

struct Geometry {
  std::string source;  // for the report
  std::vector<Obstacle> obstacles;
  std::optional<double> ground_z;  // the load (minus its radius) must stay above it
};

constexpr double kNever = std::numeric_limits<double>::infinity();

struct Clearance {
  std::string name;
  double load = kNever;  // min over samples of signed distance minus load radius [m]
  double load_time = 0.0;
  Vector3 load_at = Vector3::Zero();
  double rope = kNever;  // min over samples of the rope segment's signed distance [m]
  double rope_time = 0.0;
  Vector3 rope_at = Vector3::Zero();  // nearest point of the rope then
  BodyClearance boom, ballast_arm, hook_block;  // hook_block only with a hook block
};

struct Intrusion {
  double time = 0.0;
  std::size_t row = 0;  // 0-based sample index
  std::string obstacle;
  std::string part;     // "load", "rope", "boom", "ballast arm" or "hook block"
  Vector3 point = Vector3::Zero();
  double depth = 0.0;   // > 0 [m]
};

struct Report {
  std::string trajectory;
  std::string geometry;
  std::size_t samples = 0;
  double start = 0.0, end = 0.0;      // [s]
  double max_load_step = 0.0;         // largest load displacement between two samples [m]
  double max_recorded_deviation = -1; // |own load - recorded load_x/y/z|, -1 without those columns [m]
  std::vector<Clearance> clearances;  // per obstacle, then "ground" when there is one
  std::optional<Intrusion> first_intrusion;
  std::size_t intruding_samples = 0;
  bool clear() const { return !first_intrusion; }
};

Report verify_trajectory(const report::TrajectoryTable& trajectory, const std::string& trajectory_name,
                         const CraneGeometry& crane, const Geometry& geometry);

std::string report_json(const Report& report);  // format boomgov-verify/1, docs/formats.md
std::string summary_line(const Report& report);

}  // namespace boomgov::verify
