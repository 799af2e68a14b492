#pragma once
// A compiled site (docs/formats.md, "Artifact"): everything the runtime needs to govern the
// crane, as plain data. Written by the compiler, loaded once by the runtime; no CGAL inside. The
// file's simulator settings and scenarios are not the runtime's: boomgov/simulation reads them.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "boomgov/runtime/constraint_kind.hpp"
#include "boomgov/runtime/controller.hpp"
#include "boomgov/runtime/erg_parameters.hpp"
#include "boomgov/runtime/image_family.hpp"
#include "boomgov/runtime/load_case.hpp"
#include "boomgov/runtime/loop_timing.hpp"
#include "boomgov/runtime/lyapunov_table.hpp"
#include "boomgov/runtime/safety.hpp"
#include "boomgov/runtime/signature.hpp"
#include "boomgov/runtime/uncertainty.hpp"

namespace boomgov {

// 2: the crane's bodies (boom, hook block, ballast arm) as constraint families (docs/formats.md).
// 3: the payload-dependent controller as load cases over crane.payload_range (controller.load_cases);
//    the declared uncertainty and the tightening compiled for it.
// 5: lyapunov.pitch_table (the nominal loop's Lyapunov shapes over the pitch range).
// 6: lyapunov.scheme and lyapunov.load_cases: the Lyapunov shapes per load case.
// 7: the torque rows' design normals among lyapunov.keys (their P from the node serving v), and
//    torque_constraints[].P 10 x 10 with integral action.
inline constexpr int kArtifactSchemaVersion = 7;

// beta^T x <= d, x the crane state (paper eqs 8-13 and the polygon edges' half-planes).
struct LinearConstraint {
  ConstraintKind kind = ConstraintKind::edge;  // the file's "kind": pitch_min, ..., swing, edge
  std::string name;
  Vector8 beta = Vector8::Zero();
  double d = 0.0;
  Matrix8 P = Matrix8::Identity();  // Lyapunov matrix, beta^T P^-1 beta = 1
  // With integral action (Artifact::integral): the Lyapunov matrix of the augmented error
  // (x - x_v, xi), [beta; 0]^T P^-1 [beta; 0] = 1, used instead of P (docs/erg.md, "Integral action").
  Matrix10 P_augmented = Matrix10::Identity();
  std::array<double, 2> certified_pitch = {0.0, 0.0};  // applied theta3v over which P certifies decrease
};

// An actuator limit as a governor constraint (docs/erg.md, "Torque limits"): sign * u_i <= limit,
// with u = -K(v3) (x - x_v) - K_i(v3) xi + u_eq(v) the inner loop's torque, affine in the state
// (x, xi) for a given v. Its normal and offset depend on v, so the runtime evaluates them through
// the Controller; only the Lyapunov matrix is compiled.
struct TorqueConstraint {
  int input = 0;      // 0: u3 (pitch), 1: u4 (yaw)
  double sign = 1.0;  // +1: u_i <= limit, -1: -u_i <= limit
  double limit = 0.0; // [N m], limits.torque's
  // Designed at design_pitch for the unit direction of the normal b = -sign K_i(design_pitch)
  // (design_torque_normal), normalised b^T P^-1 b = 1 as every other constraint's. With Lyapunov tables
  // the runtime takes the P of that direction at the node serving v instead.
  Matrix8 P = Matrix8::Identity();
  // With integral action (Artifact::integral), instead of P: of the augmented (x - x_v, xi), for
  // the normal b = -sign (K_i, K_i,xi) at design_pitch.
  Matrix10 P_augmented = Matrix10::Identity();
  std::array<double, 2> certified_pitch = {0.0, 0.0};
};

// One convex polygon of a tangent embedding: the load is safe while the reference lies in the
// union of its edges' outer half-planes.
struct PolygonConstraint {
  ImageFamily family = ImageFamily::load;  // whose image: the rope and load's, or a body's
  std::vector<std::string> obstacles;
  int yaw_copy = 0;
  std::vector<Vector2> vertices;  // (theta3, theta4), counter-clockwise
  std::vector<int> edges;         // indices into Artifact::edges
};

struct ImageOutlineData {
  std::vector<Vector2> outer;
  std::vector<std::vector<Vector2>> holes;
};

struct ObstacleRecord {
  Box box, inflated;
  std::vector<ImageOutlineData> outline;  // the true joint-space image
  double image_area = 0.0, polygon_area = 0.0, max_excess = 0.0;
  bool dropped = false;
};

// One obstacle's image for one of the crane's bodies (a family other than the load's): only those
// that are embedded (reached within the limits) are listed.
struct BodyImageRecord {
  ImageFamily family = ImageFamily::boom;  // a body: boom, hook_block, ballast_arm (never load)
  std::string obstacle;
  Box grown;           // the box grown by the body's radius and clearance (reflected for the ballast arm)
  std::vector<ImageOutlineData> outline;
  double image_area = 0.0, polygon_area = 0.0, max_excess = 0.0;
};

struct Artifact {
  int schema_version = kArtifactSchemaVersion;
  std::string compiler_version;
  std::string site_name, site_path, site_hash;
  CraneParameters crane;  // payload_mass: the nominal payload (the design point of P, a lift's default)
  PlantModel design_kinematics = PlantModel::exact;
  double design_pitch = 0.0;
  // The inner loop per cell of the declared payload range, in increasing, adjoining payload
  // cells (docs/erg.md, "Payload"); one case where the site declares no range. Each case's
  // certified_pitch holds at the control period (compiler/.../loop_certificate.hpp).
  std::vector<LoadCase> load_cases;
  double payload_accuracy = 0.0;  // the load cell's relative accuracy the cases are certified for
  IntegralAction integral;  // LQI: K_i fixed (each case's schedule has its own), limit; period from the timing
  double stability_margin = 0.0;  // the decay rate certified [1/s]
  ErgParameters erg;
  LoopTiming timing;    // plant step, inner-loop and governor periods
  SafetyLimits limits;  // what a run is checked against (original boxes)
  DeclaredUncertainty uncertainty;   // what the site declares it does not know
  ConstraintTightening tightening;   // what the constraints were tightened by for it
  double swing_margin_horizontal = 0.0, swing_margin_vertical = 0.0;
  double decay_rate = 0.0, q_max = 0.0;
  // The margin's Lyapunov sets per load case (docs/erg.md, "Lyapunov sets per load case"): one
  // table per case, in load_cases' order, its shapes designed and certified on that case's loops
  // (its gain, the true payloads of load_case_loop_payloads). design_pitch: one node
  // per table, at design_pitch, serving every pitch; pitch_table: the nodes over the pitch range.
  // No tables: every constraint's own P (designed at design_pitch on the nominal loop) at every v,
  // which is what a site without a payload range compiled with design_pitch gets (the paper).
  LyapunovScheme lyapunov_scheme = LyapunovScheme::design_pitch;
  std::vector<LyapunovTable> lyapunov_tables;
  std::vector<LinearConstraint> constraints;  // stand-alone linear constraints
  std::vector<LinearConstraint> edges;        // polygon edges' half-planes
  std::vector<PolygonConstraint> polygons;
  std::vector<TorqueConstraint> torque_constraints;  // both signs of each limit in limits.torque_max
  std::vector<ObstacleRecord> obstacles;
  CraneBodies bodies;
  bool body_images = true;  // compiled with the body families (compiler.body_images)
  std::vector<BodyImageRecord> body_images_list;

  // The limits the constraints embed: `limits` tightened for the declared uncertainty (the same
  // when none is declared). A run is judged against `limits`.
  SafetyLimits constrained_limits() const;
  // The model the controller and the governor's prediction are designed on (nominal payload).
  CraneModel design_model() const { return {crane, design_kinematics}; }
  // The declared payload range [kg]: the first case's lower end to the last one's upper end.
  std::array<double, 2> payload_range() const;
  // The load case of a measured payload [kg]; the nearest one outside the range (check first).
  const LoadCase& load_case(double payload) const;
  // Whether a lift with this measured payload [kg] and relative accuracy may be governed.
  PayloadStatus check_payload(double payload, double accuracy) const noexcept;
  // One line saying why not (empty when ok), for a message "<what>: <problem>".
  std::string payload_problem(double payload, double accuracy) const;
  // The inner loop for a measured payload [kg]: u_eq with that mass, the gain of its case.
  Controller controller(double payload) const;
  // The same at the nominal payload (crane.payload_mass).
  Controller controller() const { return controller(crane.payload_mass); }
  // The payload [kg] load case k's gain was designed with: the geometric middle of its measured
  // cell (its one mass for a point cell).
  double load_case_design_payload(std::size_t k) const;
  // The true payloads [kg] its Lyapunov sets are designed and certified for: the design payload,
  // then the lightest and the heaviest its measurements can stand for, lo / (1 + a) and
  // hi / (1 - a) (the design payload alone for a point cell measured exactly).
  std::vector<double> load_case_loop_payloads(std::size_t k) const;
  // The inner loop of load case k on a plant carrying `true_payload` [kg]: the case's gain, the
  // model with that mass (closed_loop then linearises the true plant at x_v).
  Controller load_case_loop(std::size_t k, double true_payload) const;
};

// JSON text <-> Artifact. serialize_artifact writes `other_sections` (a JSON object: the
// simulator's settings and scenarios) into the same payload, and signs it when given a secret key.
// parse_artifact returns false with a one-line message naming the file and the field on a wrong
// format, a newer schema, a corrupt or truncated file, a payload_hash that does not match, a
// field no compiler run could have written (semantic validation, docs/formats.md), and, given a
// trusted key, an unsigned artifact or one whose signature does not verify with that key. It
// never throws.
std::string serialize_artifact(const Artifact& artifact, const nlohmann::json& other_sections, const SecretKey* signing_key = nullptr);
bool parse_artifact(const std::string& text, const std::string& path, Artifact& out, std::string& error,
                    const PublicKey* trusted_key = nullptr);
bool load_artifact(const std::string& path, Artifact& out, std::string& error, const PublicKey* trusted_key = nullptr);

}  // namespace boomgov
