#pragma once
// Reading back the trajectory.csv that run_report.hpp's trajectory_csv writes (docs/formats.md).
// A pure function of the text: no I/O, so that it can be fuzzed. Bad input throws
// TrajectoryFormatError with one line "SOURCE:LINE: COLUMN: problem".

#include <stdexcept>
#include <string>
#include <vector>

#include "boomgov/runtime/crane_model.hpp"

namespace boomgov::report {

class TrajectoryFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrajectoryRow {
  double time = 0.0;                        // t [s]
  Vector4 q = Vector4::Zero();              // theta1..theta4 [rad]
  Vector3 recorded_load = Vector3::Zero();  // load_x, load_y, load_z as the simulator wrote them [m]
  Vector2 u = Vector2::Zero();              // u3, u4 as applied [N m]
};

struct TrajectoryTable {
  std::vector<TrajectoryRow> rows;
  bool has_recorded_load = false;  // the load_x/y/z columns are optional
  bool has_torque = false;         // so are u3, u4
};

// Required columns: t, theta1, theta2, theta3, theta4 (any order, by header name); optional:
// load_x, load_y, load_z (all three or none); u3, u4 (both or none). Other columns are ignored but every row must have
// as many cells as the header. The cells read must be finite numbers; t must increase.
TrajectoryTable parse_trajectory_csv(const std::string& text, const std::string& source);

}  // namespace boomgov::report
