#pragma once
// The compiler's pipeline: site description in, certified constraint artifact out
// (inflate -> map into joint space -> tangent embedding -> half-planes -> Lyapunov matrices ->
// certify). Throws InputError for bad input; warnings are returned, not printed.

#include <functional>
#include <string>
#include <vector>

#include "boomgov/compiler/input_error.hpp"
#include "boomgov/compiler/site.hpp"
#include "boomgov/simulation/compiled_site.hpp"

namespace boomgov {

// The compile-time period check (docs/performance.md): a governor step's worst cost on the
// reference machine is kGovernorEvaluationsPerStep x kSecondsPerHalfPlane x half-planes
// (BM_MarginEveryPolygon); compile warns when that exceeds this share of the governor period.
inline constexpr double kSecondsPerHalfPlane = 20e-9;
inline constexpr double kGovernorEvaluationsPerStep = 3.0;
inline constexpr double kGovernorShareOfPeriod = 0.25;

struct CompileReport {
  std::vector<std::string> warnings;
  int max_det_solves = 0;
  bool decoupled = false;
  double column_width = 0.0;  // of the joint-space images [rad]
  double seconds_embedding = 0.0, seconds_lyapunov = 0.0, seconds_certify = 0.0, seconds_total = 0.0;
  double seconds_pitch_table = 0.0;  // the Lyapunov shapes per load case (artifact.lyapunov_tables)
  double worst_lyapunov_eigenvalue = 0.0;  // max over constraints (<= 0)
  double worst_duality_gap = 0.0;
};

// progress(stage, done, total) is called during the long stages.
using CompileProgress = std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

CompiledSite compile_site(const Site& site, CompileReport& report, const CompileProgress& progress = {});

// The version string the compiler writes into artifacts.
const char* compiler_version();

}  // namespace boomgov
