#include "boomgov/runtime/explicit_reference_governor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "boomgov/runtime/integrator.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {

// Intervals less the uncertified ranges (both increasing and disjoint).
std::vector<std::array<double, 2>> subtract(const std::vector<std::array<double, 2>>& intervals,
                                            const std::vector<UncertifiedPitch>& holes) {
  std::vector<std::array<double, 2>> out;
  for (std::array<double, 2> r : intervals) {
    for (const UncertifiedPitch& h : holes) {
      if (h.pitch[1] <= r[0] || h.pitch[0] >= r[1]) continue;
      if (h.pitch[0] > r[0]) out.push_back({r[0], h.pitch[0]});
      r[0] = h.pitch[1];
      if (r[0] >= r[1]) break;
    }
    if (r[0] < r[1]) out.push_back(r);
  }
  return out;
}

}  // namespace

ExplicitReferenceGovernor::ExplicitReferenceGovernor(const Artifact& artifact)
    : ExplicitReferenceGovernor(artifact, artifact.design_model()) {}

ExplicitReferenceGovernor::ExplicitReferenceGovernor(const Artifact& artifact, const CraneModel& prediction_model)
    : constraints_(artifact),
      prediction_scratch_(constraints_),
      torque_(artifact),
      torque_max_(artifact.limits.torque_max),
      payload_accuracy_(artifact.payload_accuracy),
      payload_(artifact.crane.payload_mass),
      prediction_model_(prediction_model),
      erg_(artifact.erg),
      plant_step_(artifact.timing.plant_step),
      governor_period_(artifact.timing.governor_period()),
      prediction_steps_(artifact.timing.governor_every),
      control_every_(artifact.timing.control_every) {
  // The predictive margin's horizon in whole plant steps (validated: 1 .. kMaxHorizonSteps).
  if (erg_.margin == SafetyMarginKind::predictive)
    horizon_ = {plant_step_, control_every_,
                static_cast<int>(std::clamp(std::lround(erg_.horizon / plant_step_), 1L, static_cast<long>(kMaxHorizonSteps)))};
  for (std::size_t k = 0; k < artifact.load_cases.size(); ++k) {
    const LoadCase& lc = artifact.load_cases[k];
    // Where the case's Lyapunov table lists a range its nodes do not certify, no v is applied either.
    certified_pitch_.push_back(k < artifact.lyapunov_tables.size() ? subtract(lc.certified_pitch, artifact.lyapunov_tables[k].uncertified)
                                                                   : lc.certified_pitch);
    controllers_.push_back(artifact.controller(std::clamp(payload_, lc.payload[0], lc.payload[1])));
    LoadCase cell;
    cell.payload = lc.payload;
    cases_.push_back(std::move(cell));
  }
  if (controllers_.empty()) {  // built in code without load cases: zero gain, nothing restricted
    certified_pitch_.emplace_back();
    controllers_.push_back(artifact.controller());
  }
  for (std::size_t c = 0; c < controllers_.size(); ++c) {
    tracking_.emplace_back(artifact.limits.theta3_min, artifact.limits.theta3_max);
    tracking_.back().compute(controllers_[c]);
  }
  for (std::size_t i = 0; i < artifact.constraints.size(); ++i)
    if (artifact.constraints[i].kind == ConstraintKind::pitch_max) pitch_constraint_ = static_cast<int>(i);
  if (set_payload(payload_, 0.0) != PayloadStatus::ok) case_ = 0;
  for (const LinearConstraint& c : artifact.constraints) names_.push_back(std::string(to_string(c.kind)) + " (" + c.name + ")");
  for (std::size_t j = 0; j < artifact.polygons.size(); ++j) {
    std::string label = "polygon " + std::to_string(j) + " of";
    for (const std::string& o : artifact.polygons[j].obstacles) label += " " + o;
    if (artifact.polygons[j].family != ImageFamily::load) label += std::string(" (") + to_string(artifact.polygons[j].family) + ")";
    names_.push_back(label);
  }
  for (std::size_t i = 0; i < torque_.size(); ++i) {
    const TorqueConstraint& t = artifact.torque_constraints[i];
    names_.push_back(std::string("torque (") + (t.sign < 0.0 ? "-" : "") + (t.input == 0 ? "u3" : "u4") + " <= " +
                     (t.input == 0 ? "u3max" : "u4max") + ")");
  }
  first_torque_ = static_cast<int>(names_.size() - torque_.size());
  tracking_index_ = static_cast<int>(names_.size());
  names_.push_back("tracking bound (|theta3 - v3| within what the gain holds the load over)");
  gap_side_index_ = static_cast<int>(names_.size());
  names_.push_back("gap side (|theta3 - v3| short of the 90 deg gap's middle)");
}

std::string ExplicitReferenceGovernor::describe(int limiting) const {
  if (limiting < 0 || limiting >= static_cast<int>(names_.size())) return "none";
  return names_[static_cast<std::size_t>(limiting)];
}

std::string ExplicitReferenceGovernor::describe_gap(const Vector2& v, const Vector2& requested) const {
  const std::vector<std::array<double, 2>>& intervals = certified_pitch();
  for (std::size_t i = 0; i + 1 < intervals.size(); ++i) {
    const double lo = intervals[i][1], hi = intervals[i + 1][0];
    if ((std::abs(v(0) - lo) < 1e-6 && requested(0) > hi) || (std::abs(v(0) - hi) < 1e-6 && requested(0) < lo))
      return "gap crossing (" + number_text(lo * kDegPerRad, "%.2f") + " .. " + number_text(hi * kDegPerRad, "%.2f") + " deg)";
  }
  return {};
}

PayloadStatus ExplicitReferenceGovernor::set_payload(double mass, double accuracy) noexcept {
  PayloadStatus status = check_payload(cases_, payload_accuracy_, mass, accuracy);
  if (cases_.empty() && status == PayloadStatus::outside_range && mass == payload_) status = PayloadStatus::ok;
  if (status != PayloadStatus::ok) return status;
  const int found = find_load_case(cases_, mass);
  case_ = found < 0 ? 0 : static_cast<std::size_t>(found);
  constraints_.select_load_case(case_);  // the case's Lyapunov sets
  payload_ = mass;
  controllers_[case_].model.parameters.payload_mass = mass;  // u_eq
  tracking_[case_].compute(controllers_[case_]);
  prediction_model_.parameters.payload_mass = mass;          // the one-step prediction
  disturbance_.setZero();  // the integral disturbance estimate was of the previous load
  rest_time_ = 0.0, weighed_sum_ = 0.0, weighed_count_ = 0;
  weighed_ = std::numeric_limits<double>::quiet_NaN();
  return PayloadStatus::ok;
}

bool ExplicitReferenceGovernor::certified(double theta3v) const noexcept {
  const std::vector<std::array<double, 2>>& intervals = certified_pitch_[case_];
  if (intervals.empty()) return true;
  for (const auto& [lo, hi] : intervals)
    if (theta3v >= lo && theta3v <= hi) return true;
  return false;
}

namespace {

// The crane is at rest at applied pitch v3, to within what a crossing of the gap may start from.
// Nothing certifies the jump (the Lyapunov sets are designed at one pitch): the one-step check
// sees 10 ms ahead only, and a jump taken while the boom lags degrees behind v hands a state far
// from the new v to a gain scheduled for the other side of 90 deg, where the pitch/swing coupling
// has the other sign (issue 11's red team: an 8 kg payload jumping with the boom 23 deg behind
// diverged). So the jump is taken only from rest at the gap's edge.
bool crossing_settled(const Vector8& x, double v3) noexcept {
  constexpr double kPitch = 0.5 * kDeg, kSwing = 1.0 * kDeg, kRate = 1.0 * kDeg;  // [rad], [rad/s]
  return std::abs(x(2) - v3) <= kPitch && std::abs(x(0)) <= kSwing && std::abs(x(1)) <= kSwing &&
         std::abs(x(4)) <= 2.0 * kRate && std::abs(x(5)) <= 2.0 * kRate && std::abs(x(6)) <= kRate;
}

// At rest at v, pitch and yaw: where the integrator holds the torque the model misses.
bool at_rest(const Vector8& x, const Vector2& v) noexcept {
  return crossing_settled(x, v(0)) && std::abs(x(3) - v(1)) <= 0.5 * kDeg && std::abs(x(7)) <= 1.0 * kDeg;
}

}  // namespace

Vector2 ExplicitReferenceGovernor::integral_equilibrium(const Vector2& v) const noexcept {
  if (!controller().integral.enabled) return Vector2::Zero();
  // K_i is diagonal and positive (docs/erg.md: K_i^T R K_i = Q_xi).
  const Matrix2 gain = controller().integral_gain_at(v(0));
  return Vector2(disturbance_(0) / gain(0, 0), disturbance_(1) / gain(1, 1));
}

std::array<double, 2> ExplicitReferenceGovernor::v_side(double theta3v) const noexcept {
  constexpr double kOpen = std::numeric_limits<double>::infinity();
  std::array<double, 2> side{-kOpen, kOpen};
  const std::vector<std::array<double, 2>>& intervals = certified_pitch_[case_];
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    if (theta3v < intervals[i][0] || theta3v > intervals[i][1]) continue;
    if (i > 0) side[0] = 0.5 * (intervals[i - 1][1] + intervals[i][0]);
    if (i + 1 < intervals.size()) side[1] = 0.5 * (intervals[i][1] + intervals[i + 1][0]);
  }
  return side;
}

double ExplicitReferenceGovernor::gap_side(double theta3v) const noexcept {
  const auto [lo, hi] = v_side(theta3v);
  return std::min(theta3v - lo, hi - theta3v);
}

Vector2 ExplicitReferenceGovernor::across_gap(const Vector8& x, const Vector2& xi, const Vector2& from, const Vector2& candidate,
                                              bool& predicted_safe, bool& from_rest) const noexcept {
  Vector2 out = candidate;
  predicted_safe = false;
  from_rest = false;
  const std::vector<std::array<double, 2>>& intervals = certified_pitch_[case_];
  for (std::size_t i = 0; i + 1 < intervals.size(); ++i) {
    const double gap_lo = intervals[i][1], gap_hi = intervals[i + 1][0];
    // Into the gap, or over it in one step (a large margin can leap a 2 deg gap): either way a
    // crossing.
    const bool upward = candidate(0) > from(0);
    const bool crosses = upward ? (from(0) <= gap_lo && candidate(0) > gap_lo) : (from(0) >= gap_hi && candidate(0) < gap_hi);
    if (!crosses) continue;
    const double near = upward ? gap_lo : gap_hi, far = upward ? gap_hi : gap_lo;
    // From rest at the near edge: across. Otherwise: up to the near edge, and wait there. With
    // the predictive margin the jump needs no rest: the prediction from x with the far end held
    // is its certificate (the constraints along the horizon, the far side's level sets at its
    // end), and it refuses the jump that rest alone guarded against (the boom degrees behind).
    out(0) = near;
    predicted_safe = false;
    from_rest = false;
    if (from(0) != near) continue;
    if ((from_rest = crossing_settled(x, near))) out(0) = far;
    else if (int ignored = -1; (predicted_safe = predictive_safe(x, xi, Vector2(far, candidate(1)), ignored))) out(0) = far;
  }
  return out;
}

double ExplicitReferenceGovernor::safety_margin(const Vector8& x, const Vector2& v, int& limiting) const noexcept {
  return safety_margin(x, Vector2::Zero(), v, limiting);
}

double ExplicitReferenceGovernor::safety_margin(const Vector8& x, const Vector2& xi, const Vector2& v, int& limiting) const noexcept {
  return level_set_margin(x, xi, v, false, limiting);
}

double ExplicitReferenceGovernor::level_set_margin(const Vector8& x, const Vector2& xi, const Vector2& v, bool gap_side_term,
                                                   int& limiting) const noexcept {
  ConstraintSet::Evaluated evaluated;
  const double geometric = constraints_.margin(x, xi, v, limiting, evaluated);
  return with_torque(with_tracking(geometric, x, xi, v, gap_side_term, limiting), x, xi, v, limiting);
}

double ExplicitReferenceGovernor::with_tracking(double geometric, const Vector8& x, const Vector2& xi, const Vector2& v,
                                                bool gap_side_term, int& limiting) const noexcept {
  if (pitch_constraint_ < 0) return geometric;
  double m = geometric;
  const double pitch_form = constraints_.lyapunov_form(static_cast<std::size_t>(pitch_constraint_), x, xi, v);
  const double bound = tracking_[case_].at(v(0));
  if (bound * bound - pitch_form < m) {
    m = bound * bound - pitch_form;
    limiting = tracking_index_;
  }
  // The level sets certify the loop linearised at x_v, and near the gap around 90 deg that loop
  // describes the crane on v's side only: the pitch/swing coupling m l L cos theta3 changes sign
  // at 90 deg. A level set reaching past the gap's middle let the boom overshoot v at the gap's
  // edge into the other side, where the swing is undamped and grew past its limit (session 10:
  // 61 -> 92 deg, integral action, erg.k 100). So a candidate's set keeps |theta3 - v3| short of
  // the middle: s^2 - V_pitch, s the distance from v3 to it (V_pitch >= e^2, as for the tracking
  // bound). A check on the candidates, not a term of the step's margin: there it slowed v as s^2
  // near every gap (the paper's scenario 26 % slower), while as a check every applied v has the
  // same property.
  if (gap_side_term) {
    const double side = gap_side(v(0));
    if (side * side - pitch_form < m) {
      m = side * side - pitch_form;
      limiting = gap_side_index_;
    }
  }
  return m;
}

// k min(geometric, the torque constraints' margin), the latter on (x, xi) with the P of the node
// serving v, as the geometric one.
double ExplicitReferenceGovernor::with_torque(double geometric, const Vector8& x, const Vector2& xi, const Vector2& v,
                                              int& limiting) const noexcept {
  if (torque_.empty()) return erg_.k * geometric;
  int row = -1;
  const double torque = torque_.margin(controller(), x, xi, Vector2::Zero(), v, constraints_.node_of(v), row);
  if (torque < geometric) limiting = first_torque_ + row;
  return erg_.k * std::min(geometric, torque);
}

Vector2 ExplicitReferenceGovernor::navigation_field(const Vector2& requested, const Vector2& v, int& repelling) const noexcept {
  // Attraction (eq 26).
  const Vector2 to_goal = requested - v;
  Vector2 field = to_goal / std::max(to_goal.norm(), erg_.eta);
  // Repulsion (eqs 27-28) in v-space with weight max((zeta - dist)/(zeta - delta), 0): from each
  // stand-alone constraint that involves v, along its normal; from each obstacle group, away
  // from the nearest point of the union of its pieces, dist being the distance to that union
  // (one term per obstacle, not per convex piece: the field is the geometry's, not the
  // decomposition's; docs/erg.md).
  const double span = erg_.zeta - erg_.delta;
  double strongest = 0.0;
  repelling = -1;
  auto repel = [&](double distance, const Vector2& away, int index) {
    const double weight = std::max((erg_.zeta - distance) / span, 0.0);
    field += weight * away;
    if (weight > strongest) {
      strongest = weight;
      repelling = index;
    }
  };
  const std::vector<ConstraintSet::HalfPlane>& stand_alone = constraints_.constraints();
  for (std::size_t i = 0; i < stand_alone.size(); ++i) {
    const ConstraintSet::HalfPlane& h = stand_alone[i];
    if (h.beta_v_norm > 0.0) repel(ConstraintSet::distance(h, v), -h.beta_v / h.beta_v_norm, static_cast<int>(i));
  }
  // The polygons near v, a group's pieces one after another (the others are farther than zeta).
  // The weight takes the group's distance D_g = min_j D_j; the direction is the mean of the
  // pieces' directions weighted by w_j = exp(-(D_j - D_g) / kBlend) - exp(-kBlendReach / kBlend),
  // 0 from D_j = D_g + kBlendReach on (the nearest piece's direction alone would flip where two
  // pieces are equally near, and v would chatter there instead of coming to rest; pieces sharing
  // the nearest point share its direction, so the mean does not count pieces). The weights'
  // compact support spares the exact distance of every piece whose bound lies beyond the reach:
  // the step's cost follows the pieces near the group's nearest point, not the group's count
  // (issue 15 item 6; docs/erg.md eq 28).
  constexpr double kBlend = 1.0 * 3.14159265358979323846 / 180.0;  // [rad]
  constexpr double kBlendReach = 3.0 * kBlend;
  const double floor_weight = std::exp(-kBlendReach / kBlend);
  const int n = static_cast<int>(stand_alone.size());
  const ConstraintSet::Evaluated near = constraints_.near(v);
  auto bound_of = [&](const int* j) { return constraints_.polygon_distance_bound(static_cast<std::size_t>(*j), v); };
  for (const int* j = near.begin; j != near.end;) {
    const int group = constraints_.group(static_cast<std::size_t>(*j));
    // A group whose pieces all lie at least zeta away repels with weight 0: skipped on the
    // pieces' distance bounds before any exact distance.
    const int* begin = j;
    const int* least = j;
    double least_bound = std::numeric_limits<double>::infinity();
    for (; j != near.end && constraints_.group(static_cast<std::size_t>(*j)) == group; ++j)
      if (const double b = bound_of(j); b < least_bound) least_bound = b, least = j;
    if (least_bound >= erg_.zeta) continue;
    // The piece of least bound first (its distance is an upper bound of D_g), then every piece
    // whose bound lies within the reach of the nearest distance so far. Their distances are kept
    // for the weights, which need the final D_g; past kCached they are computed again.
    struct Piece {
      double distance;
      Vector2 direction;
    };
    constexpr int kCached = 32;
    Piece cache[kCached];
    int cached = 0;
    const int* uncached = nullptr;  // the first piece measured but not kept
    double nearest = constraints_.polygon_distance(static_cast<std::size_t>(*least), v, cache[0].direction);
    cache[cached++].distance = nearest;
    int piece = *least;
    for (const int* k = begin; k != j; ++k) {
      if (k == least || bound_of(k) >= nearest + kBlendReach) continue;
      Vector2 direction;
      const double distance = constraints_.polygon_distance(static_cast<std::size_t>(*k), v, direction);
      if (cached < kCached) cache[cached++] = {distance, direction};
      else if (uncached == nullptr) uncached = k;
      if (distance < nearest) nearest = distance, piece = *k;
    }
    double total = 0.0;
    Vector2 away = Vector2::Zero();
    auto blend = [&](double distance, const Vector2& direction) {
      const double w = std::exp((nearest - distance) / kBlend) - floor_weight;
      if (w > 0.0) total += w, away += w * direction;
    };
    for (int c = 0; c < cached; ++c) blend(cache[c].distance, cache[c].direction);
    for (const int* k = uncached; k != nullptr && k != j; ++k) {
      if (k == least || bound_of(k) >= nearest + kBlendReach) continue;
      Vector2 direction;
      blend(constraints_.polygon_distance(static_cast<std::size_t>(*k), v, direction), direction);
    }
    repel(nearest, away / total, n + piece);
  }
  // Torque limits: where the static need |u_eq(v)| approaches the limit, away from where it
  // would reach it (a constraint on v alone, like a pitch limit; docs/erg.md, "Torque limits").
  if (!torque_.empty()) {
    TorqueConstraintSet::StaticDistance statics[TorqueConstraintSet::kMaxRows];
    torque_.static_distances(controller(), v, statics);
    for (std::size_t t = 0; t < torque_.size(); ++t)
      if (statics[t].repels) repel(statics[t].distance, statics[t].away, first_torque_ + static_cast<int>(t));
  }
  return field;
}

// At rest (no acceleration) the commanded pitch torque is the plant's gravity torque at its
// state, which is affine in the payload: u3 = G3(q; 0) + m (G3(q; 1) - G3(q; 0)) on the model's
// geometry, so m = (u3 - G3(q; 0)) / (G3(q; 1) - G3(q; 0)). Read only where the load's lever is
// 5 cm or more (near a vertical boom the pitch torque hardly depends on the payload) and the
// actuator is not saturated; averaged over the rest, whose residual swing and rates (within the
// stillness bounds below) the mean smooths. Wind on the load adds its own torque, and a rope off
// its compiled length moves the lever: not told apart here (docs/erg.md, "The payload weighed
// at rest").
void ExplicitReferenceGovernor::weigh(const Vector8& x, const Vector2& xi) noexcept {
  // Still: swing under 1 deg and every rate under 0.1 deg/s, wherever the boom rests (a loop
  // without integral action rests off v by the payload's error). A boom drifting at 1 deg/s
  // (a proportional loop beyond 90 deg, 14 % lighter than told) read 1.4 % off.
  const bool still = x.head<2>().cwiseAbs().maxCoeff() <= 1.0 * kDeg && x.tail<4>().cwiseAbs().maxCoeff() <= 0.1 * kDeg;
  if (!still) {
    rest_time_ = 0.0, weighed_sum_ = 0.0, weighed_count_ = 0;  // weighed_ keeps the last rest's
    return;
  }
  rest_time_ += governor_period_;
  if (rest_time_ < kWeighSettle - 1e-9) return;
  const double commanded = controller().torque(x, applied_, xi)(0);
  if (std::abs(commanded) >= torque_max_(0)) return;
  CraneModel model = prediction_model_;
  model.parameters.payload_mass = 0.0;
  const Vector4 q = x.head<4>();
  const double unloaded = gravity_vector(model, q)(2);
  model.parameters.payload_mass = 1.0;
  const double per_kg = gravity_vector(model, q)(2) - unloaded;
  if (!(std::abs(per_kg) >= 0.05 * model.parameters.gravity)) return;
  weighed_sum_ += (commanded - unloaded) / per_kg;
  ++weighed_count_;
  weighed_ = weighed_sum_ / weighed_count_;
}

Vector2 ExplicitReferenceGovernor::actuator_torque(const Vector8& x, const Vector2& xi, const Vector2& v) const noexcept {
  // With integral action the model also gets the estimated disturbance (0 without).
  return (controller().torque(x, v, xi) + disturbance_).cwiseMax(-torque_max_).cwiseMin(torque_max_);
}

bool ExplicitReferenceGovernor::predict(Vector8& x, Vector2& xi, const Vector2& v) const noexcept {
  Vector2 u = Vector2::Zero();
  for (int i = 0; i < prediction_steps_; ++i) {
    if (i % control_every_ == 0) {
      // As the loop runs it: u from xi(k), then xi(k+1) from the same sample (Controller).
      u = actuator_torque(x, xi, v);
      xi = controller().integrate(xi, x, v);
    }
    if (!rk4_step(prediction_model_, x, u, plant_step_)) return false;
  }
  return true;
}

double ExplicitReferenceGovernor::step_margin(const Vector8& x, const Vector2& xi, const Vector2& v, int& limiting) const noexcept {
  const Vector2 xi_w = integral_equilibrium(v);
  if (erg_.margin != SafetyMarginKind::predictive) return safety_margin(x, xi - xi_w, v, limiting);
  PredictionLoop loop{constraints_, torque_, controller(), prediction_model_, torque_max_, disturbance_,
                      pitch_constraint_ < 0 ? nullptr : &tracking_[case_], pitch_constraint_, tracking_index_};
  const auto [side_lo, side_hi] = v_side(v(0));
  loop.side_lo = side_lo, loop.side_hi = side_hi;
  // A prediction that leaves the model's domain is no certificate: the lowest finite margin (the
  // trajectory CSV and its readers take finite numbers only).
  const double margin = erg_.k * predictive_margin(loop, horizon_, prediction_scratch_, x, xi, xi_w, v, limiting);
  return std::isfinite(margin) ? margin : std::numeric_limits<double>::lowest();
}

// With integral action the margin takes xi from the disturbance's equilibrium for v (eq I7). The
// check holds the gap side besides the margin (with_tracking); the jump across a gap from rest
// (across_gap) is checked without it: the boom rests on the near side, which the far end's set
// may not reach, and the candidates after the jump are refused until the boom has come over.
bool ExplicitReferenceGovernor::one_step_safe(const Vector8& x, const Vector2& xi, const Vector2& v, bool jump, int& refused) const noexcept {
  const Vector2 xi_w = integral_equilibrium(v);
  if (level_set_margin(x, xi - xi_w, v, !jump, refused) < 0.0) return false;
  Vector8 predicted = x;
  Vector2 predicted_xi = xi;
  if (!predict(predicted, predicted_xi, v)) return refused = -1, false;
  return level_set_margin(predicted, predicted_xi - xi_w, v, !jump, refused) >= 0.0;
}

// With the predictive margin a candidate the one-step check refuses is still safe to apply when
// the prediction from x with it held is: the constraints hold along the horizon and the terminal
// state lies in every level set, a certificate for all time by itself (docs/erg.md). One more
// prediction per refused candidate; never used with the Lyapunov margin (the paper's check alone).
bool ExplicitReferenceGovernor::predictive_safe(const Vector8& x, const Vector2& xi, const Vector2& v, int& refused) const noexcept {
  refused = -1;
  if (erg_.margin != SafetyMarginKind::predictive) return false;
  return step_margin(x, xi, v, refused) >= 0.0;
}

// With the predictive margin the prediction alone: the one-step check's level sets are not kept
// near the 90 deg gap by the nonlinear loop (session 10's red team: a jump the one-step check let
// through left the boom across the gap, the swing 7.6 deg).
bool ExplicitReferenceGovernor::candidate_safe(const Vector8& x, const Vector2& xi, const Vector2& v, bool jump, int& refused) const noexcept {
  return erg_.margin == SafetyMarginKind::predictive ? predictive_safe(x, xi, v, refused) : one_step_safe(x, xi, v, jump, refused);
}

// The start's margin as the step law takes it (xi = 0), with the gap side the candidates are held
// to: with the predictive margin the prediction's (the level sets accepted starts whose prediction
// crosses the gap: red team).
double ExplicitReferenceGovernor::start_margin(const Vector8& x0, const Vector2& v0, int& limiting) const noexcept {
  return erg_.margin == SafetyMarginKind::predictive ? step_margin(x0, Vector2::Zero(), v0, limiting)
                                                     : level_set_margin(x0, Vector2::Zero(), v0, true, limiting);
}

GovernorOutput ExplicitReferenceGovernor::reset(const Vector8& x0, const Vector2& v0) noexcept {
  applied_ = v0;
  disturbance_.setZero();
  still_time_ = 0.0;
  rest_time_ = 0.0, weighed_sum_ = 0.0, weighed_count_ = 0;
  weighed_ = std::numeric_limits<double>::quiet_NaN();
  int limiting = -1;
  const bool finite = x0.allFinite() && v0.allFinite();
  const double margin = finite ? start_margin(x0, v0, limiting) : -1.0;
  infeasible_ = !finite || !constraints_.admissible(x0) || !torque_.admissible(controller(), x0, Vector2::Zero(), v0) || margin < 0.0 ||
                !certified(v0(0));
  return {applied_, infeasible_ ? GovernorStatus::infeasible_start : GovernorStatus::ok, margin, limiting};
}

// reset()'s tests in the same order, each refusal in words.
std::string ExplicitReferenceGovernor::start_problem(const Vector8& x0, const Vector2& v0) const {
  if (!x0.allFinite() || !v0.allFinite()) return "the state or the applied reference is not finite";
  if (const int violated = constraints_.violated(x0); violated >= 0) return "the state violates " + describe(violated);
  if (!torque_.admissible(controller(), x0, Vector2::Zero(), v0))
    return "the torque the inner loop commands at the start exceeds limits.torque (the tightened limit)";
  if (!certified(v0(0))) {
    const auto [pitch, ranges] = refused_pitch_text(v0(0), certified_pitch());
    return "applied pitch " + pitch + " deg is not certified for the payload " + number_text(payload_) +
           " kg (its inner loop is certified for applied pitch in " + ranges + " deg)";
  }
  int limiting = -1;
  if (start_margin(x0, v0, limiting) < 0.0)
    return "the dynamic safety margin is negative (set by " + describe(limiting) + "): the start is too close to it to govern";
  return {};
}

GovernorOutput ExplicitReferenceGovernor::step(const Vector8& x, const Vector2& requested) noexcept {
  return step(x, Vector2::Zero(), requested);
}

GovernorOutput ExplicitReferenceGovernor::step(const Vector8& x, const Vector2& xi, const Vector2& requested) noexcept {
  if (infeasible_) return {applied_, GovernorStatus::infeasible_start, 0.0, -1};
  if (!x.allFinite() || !xi.allFinite() || !requested.allFinite()) return {applied_, GovernorStatus::invalid_input, 0.0, -1};
  weigh(x, xi);
  // At rest at v the integral torque is what the model misses: the disturbance estimate.
  if (controller().integral.enabled && at_rest(x, applied_)) disturbance_ = controller().integral_gain_at(applied_(0)) * xi;
  int limiting = -1, repelling = -1;
  const double margin = step_margin(x, xi, applied_, limiting);
  const Vector2 field = navigation_field(requested, applied_, repelling);
  const Vector2 before = applied_;
  const double remaining = (requested - applied_).norm();
  GovernorStatus status = GovernorStatus::ok;
  int halvings = -1;
  int refused_by = -1;  // the constraint whose check refused the last candidate tried
  bool waiting_at_gap = false;
  // r itself is applied from inside the eta-ball only where that is no crossing of a gap in the
  // certified pitch range: a crossing goes through across_gap, from the gap's edge (the red team
  // of issue 15: with eta = 1 rad, v leapt from 91.97 to 84 deg with the boom at 94.4).
  bool predicted = false;  // across_gap's jump already certified by the prediction (the candidate's own check)
  bool jump = false;       // across_gap's jump from rest
  if (remaining > 0.0 && remaining <= erg_.eta && across_gap(x, xi, applied_, requested, predicted, jump)(0) == requested(0) &&
      certified(requested(0)) && (predicted || candidate_safe(x, xi, requested, jump, refused_by))) {
    // Inside the eta-ball the attraction shrinks linearly while a nearby constraint's repulsion
    // does not, so the field's equilibrium lies short of r; apply r itself once it passes the
    // candidate's check (docs/erg.md).
    applied_ = requested;
    halvings = 0;
  } else if (remaining > 0.0) {
    // Euler step of vdot = Delta rho (eq 21; eq 29 with k only inside Delta), clamped so that v
    // never overshoots r: with eta = 1e-3 and Ts = 0.01 s a plain step would oscillate around r.
    Vector2 increment = governor_period_ * std::max(margin, 0.0) * field;
    if (increment.norm() > remaining) increment *= remaining / increment.norm();
    // A refused candidate is halved up to kMaxStepHalvings times before v holds: the check is a
    // sign test on a margin that passes near zero beside a constraint, and a shorter step there
    // is often safe (docs/erg.md). At most kMaxStepHalvings + 1 predictions per step.
    halvings = kStepHeld;
    Vector2 refused = applied_;
    for (int depth = 0; depth <= kMaxStepHalvings && increment.squaredNorm() > 0.0; ++depth, increment *= 0.5) {
      const Vector2 candidate = across_gap(x, xi, applied_, applied_ + increment, predicted, jump);
      // Waiting at a gap's edge for the crane to settle is a hold, not a stall: it ends by itself.
      if (depth == 0) waiting_at_gap = candidate(0) != applied_(0) + increment(0) && candidate(0) == applied_(0);
      // (A halved jump across a gap is the same jump: checked once.)
      if (depth > 0 && candidate == refused) continue;
      refused = candidate;
      if (!certified(candidate(0))) continue;
      if (predicted || candidate_safe(x, xi, candidate, jump, refused_by)) {
        applied_ = candidate;
        halvings = depth;
        break;
      }
    }
    if (halvings == kStepHeld) status = GovernorStatus::holding;
    if (waiting_at_gap && (applied_ - before).norm() <= erg_.stall_tolerance) status = GovernorStatus::holding;
  }
  if (!waiting_at_gap && remaining > erg_.stall_tolerance && (applied_ - before).norm() <= erg_.stall_tolerance)
    still_time_ += governor_period_;
  else
    still_time_ = 0.0;
  if (still_time_ >= erg_.stall_time) status = GovernorStatus::stalled;
  return {applied_, status, margin, limiting, halvings, repelling, halvings == kStepHeld ? refused_by : -1, weighed_};
}

}  // namespace boomgov
