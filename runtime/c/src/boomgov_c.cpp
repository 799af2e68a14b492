// The C API of boomgov.h over ExplicitReferenceGovernor: every entry point is noexcept, so no
// C++ exception reaches a C caller; loading allocates, stepping does not.
#include "boomgov/boomgov.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "boomgov/runtime/artifact.hpp"
#include "boomgov/runtime/explicit_reference_governor.hpp"
#include "boomgov/runtime/signature.hpp"

struct boomgov_governor {
  boomgov::Artifact artifact;
  boomgov::ExplicitReferenceGovernor governor;  // its controller() is the inner loop of the current payload
  std::vector<std::string> names;  // of every constraint index, made at load: limiting() allocates nothing
  int limiting = -1;
  bool reset = false;
  // The inner loop's integrator state with integral action (docs/api_c.md): reset to 0 with the
  // governor, advanced by each torque call (one per control period), read by each step.
  mutable boomgov::Vector2 xi = boomgov::Vector2::Zero();

  explicit boomgov_governor(boomgov::Artifact a)
      : artifact(std::move(a)),
        governor(artifact) {
    const std::size_t count = artifact.constraints.size() + artifact.polygons.size() +
                              std::min(artifact.torque_constraints.size(), boomgov::TorqueConstraintSet::kMaxRows);
    for (std::size_t i = 0; i < count; ++i) names.push_back(governor.describe(static_cast<int>(i)));
  }
};

namespace {

void write_error(char* error, size_t size, const std::string& text) noexcept {
  if (!error || size == 0) return;
  const std::size_t n = std::min(size - 1, text.size());
  std::memcpy(error, text.data(), n);
  error[n] = '\0';
}

template <int N>
bool read_finite(const double* in, Eigen::Matrix<double, N, 1>& out) noexcept {
  if (!in) return false;
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(in[i])) return false;
    out(i) = in[i];
  }
  return true;
}

boomgov_status finish(boomgov_governor* g, const boomgov::GovernorOutput& out, double v[2], double* margin) noexcept {
  g->limiting = out.limiting_constraint;
  if (v) v[0] = out.applied(0), v[1] = out.applied(1);
  if (margin) *margin = out.safety_margin;
  return static_cast<boomgov_status>(out.status);
}

}  // namespace

static_assert(static_cast<int>(boomgov::GovernorStatus::ok) == BOOMGOV_OK);
static_assert(static_cast<int>(boomgov::GovernorStatus::holding) == BOOMGOV_HOLDING);
static_assert(static_cast<int>(boomgov::GovernorStatus::stalled) == BOOMGOV_STALLED);
static_assert(static_cast<int>(boomgov::GovernorStatus::infeasible_start) == BOOMGOV_INFEASIBLE_START);
static_assert(static_cast<int>(boomgov::GovernorStatus::invalid_input) == BOOMGOV_INVALID_INPUT);

extern "C" {

namespace {

boomgov_governor* load(const char* artifact_path, const char* trusted_key_path, char* error, size_t error_size) noexcept {
  try {
    if (!artifact_path) {
      write_error(error, error_size, "boomgov_governor_load: artifact_path is NULL");
      return nullptr;
    }
    std::string message;
    boomgov::PublicKey key{};
    if (trusted_key_path && !boomgov::read_public_key(trusted_key_path, key, message)) {
      write_error(error, error_size, message);
      return nullptr;
    }
    boomgov::Artifact artifact;
    if (!boomgov::load_artifact(artifact_path, artifact, message, trusted_key_path ? &key : nullptr)) {
      write_error(error, error_size, message);
      return nullptr;
    }
    auto* g = new boomgov_governor(std::move(artifact));
    write_error(error, error_size, "");
    return g;
  } catch (const std::bad_alloc&) {
    write_error(error, error_size, std::string(artifact_path) + ": out of memory while loading");
  } catch (const std::exception& e) {
    write_error(error, error_size, std::string(artifact_path) + ": " + e.what());
  } catch (...) {
    write_error(error, error_size, std::string(artifact_path) + ": unknown error while loading");
  }
  return nullptr;
}

}  // namespace

boomgov_governor* boomgov_governor_load(const char* artifact_path, char* error, size_t error_size) {
  return load(artifact_path, nullptr, error, error_size);
}

boomgov_governor* boomgov_governor_load_signed(const char* artifact_path, const char* trusted_key_path, char* error,
                                               size_t error_size) {
  if (!trusted_key_path) {
    write_error(error, error_size, "boomgov_governor_load_signed: trusted_key_path is NULL");
    return nullptr;
  }
  return load(artifact_path, trusted_key_path, error, error_size);
}

void boomgov_governor_free(boomgov_governor* governor) { delete governor; }

boomgov_status boomgov_governor_reset(boomgov_governor* g, const double x0[8], const double v0[2], double v[2], double* margin) {
  if (!g) return BOOMGOV_INVALID_INPUT;
  boomgov::Vector8 x;
  boomgov::Vector2 applied;
  if (!read_finite(x0, x) || !read_finite(v0, applied)) return BOOMGOV_INVALID_INPUT;
  const boomgov::GovernorOutput out = g->governor.reset(x, applied);
  g->xi.setZero();
  g->reset = out.status != boomgov::GovernorStatus::invalid_input;
  return finish(g, out, v, margin);
}

int boomgov_governor_start_problem(const boomgov_governor* g, const double x0[8], const double v0[2], char* text, size_t text_size) {
  if (!g || !x0 || !v0 || !text || text_size == 0) return -1;
  try {
    write_error(text, text_size, g->governor.start_problem(Eigen::Map<const boomgov::Vector8>(x0), Eigen::Map<const boomgov::Vector2>(v0)));
  } catch (...) {  // out of memory: nothing crosses the C boundary
    write_error(text, text_size, "out of memory");
  }
  return 0;
}

boomgov_status boomgov_governor_set_payload(boomgov_governor* g, double mass, double accuracy) {
  if (!g) return BOOMGOV_INVALID_INPUT;
  if (g->governor.set_payload(mass, accuracy) != boomgov::PayloadStatus::ok) return BOOMGOV_PAYLOAD_REFUSED;
  g->reset = false;  // a new lift starts with a reset
  return BOOMGOV_OK;
}

boomgov_status boomgov_governor_step(boomgov_governor* g, const double x_in[8], const double r[2], double v[2], double* margin) {
  if (!g) return BOOMGOV_INVALID_INPUT;
  if (!g->reset) return BOOMGOV_NOT_RESET;
  boomgov::Vector8 x;
  boomgov::Vector2 requested;
  if (!read_finite(x_in, x) || !read_finite(r, requested)) return BOOMGOV_INVALID_INPUT;
  return finish(g, g->governor.step(x, g->xi, requested), v, margin);
}

boomgov_status boomgov_governor_torque(const boomgov_governor* g, const double x_in[8], const double v_in[2], double u[2]) {
  if (!g || !u) return BOOMGOV_INVALID_INPUT;
  boomgov::Vector8 x;
  boomgov::Vector2 v;
  if (!read_finite(x_in, x) || !read_finite(v_in, v)) return BOOMGOV_INVALID_INPUT;
  const boomgov::Vector2 torque = g->governor.controller().torque(x, v, g->xi);
  g->xi = g->governor.controller().integrate(g->xi, x, v);
  u[0] = torque(0), u[1] = torque(1);
  return BOOMGOV_OK;
}

double boomgov_governor_period(const boomgov_governor* g) { return g ? g->artifact.timing.governor_period() : 0.0; }

double boomgov_control_period(const boomgov_governor* g) {
  return g ? g->artifact.timing.control_period() : 0.0;
}

int boomgov_governor_limits(const boomgov_governor* g, boomgov_limits* limits) {
  if (!g || !limits) return -1;
  const boomgov::SafetyLimits& l = g->artifact.limits;
  limits->pitch_min = l.theta3_min;
  limits->pitch_max = l.theta3_max;
  limits->swing = l.swing_limit;
  limits->ground_z = l.ground_z;
  limits->load_radius = l.load_radius;
  limits->obstacles = static_cast<int>(l.boxes.size());
  limits->polygons = static_cast<int>(g->artifact.polygons.size());
  return 0;
}

const char* boomgov_governor_limiting(const boomgov_governor* g) {
  if (!g || g->limiting < 0 || g->limiting >= static_cast<int>(g->names.size())) return "";
  return g->names[static_cast<std::size_t>(g->limiting)].c_str();
}

double boomgov_governor_payload_at_rest(const boomgov_governor* g) {
  return g ? g->governor.payload_at_rest() : std::numeric_limits<double>::quiet_NaN();
}

// An int, not the enum: a value outside the enum's range would be undefined behaviour in C++.
const char* boomgov_status_string(int status) {
  if (status == BOOMGOV_NOT_RESET) return "not_reset";
  if (status == BOOMGOV_PAYLOAD_REFUSED) return "payload_refused";
  if (status < BOOMGOV_OK || status > BOOMGOV_INVALID_INPUT) return "unknown";
  return boomgov::to_string(static_cast<boomgov::GovernorStatus>(status));
}

const char* boomgov_version(void) { return BOOMGOV_VERSION_STRING; }

}  // extern "C"
