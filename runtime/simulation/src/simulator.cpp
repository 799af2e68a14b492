#include "boomgov/simulation/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "boomgov/runtime/integrator.hpp"

namespace boomgov {

namespace {

// Tracks open violation intervals per monitored limit (a slot) and closes them when the
// limit holds again. Slots are fixed up front so the per-step check does no string work.
class ViolationLog {
 public:
  int add_slot(ViolationKind kind, std::string name) {
    slots_.push_back({kind, std::move(name), -1});
    return static_cast<int>(slots_.size()) - 1;
  }
  void check(int slot, double excess, double time) {
    Slot& s = slots_[static_cast<std::size_t>(slot)];
    if (excess > 1e-12) {
      if (s.open < 0) {
        s.open = static_cast<long>(events_.size());
        events_.push_back({s.kind, s.name, time, time, excess});
      } else {
        ViolationEvent& e = events_[static_cast<std::size_t>(s.open)];
        e.end = time;
        e.worst = std::max(e.worst, excess);
      }
    } else {
      s.open = -1;
    }
  }
  std::vector<ViolationEvent> take() { return std::move(events_); }

 private:
  struct Slot {
    ViolationKind kind;
    std::string name;
    long open;
  };
  std::vector<Slot> slots_;
  std::vector<ViolationEvent> events_;
};

// The requested reference and its switching rules (scenario.hpp).
class ReferenceSchedule {
 public:
  ReferenceSchedule(const Scenario& scenario, const SimulationSettings& settings)
      : scenario_(scenario), settings_(settings) {
    for (const ReferenceCommand& c : scenario.references) outcomes_.push_back({c.target, -1.0, false, -1.0, -1.0});
    requested_ = Vector2(scenario.initial_state(2), scenario.initial_state(3));
  }

  // Advances the switching logic at time t; returns the requested reference.
  const Vector2& update(double t, const Vector8& x, const Vector2& applied) {
    track(t, x, applied);
    const std::size_t next = static_cast<std::size_t>(active_ + 1);
    if (next < scenario_.references.size()) {
      const ReferenceCommand& c = scenario_.references[next];
      const bool previous_settled = active_ < 0 || outcomes_[static_cast<std::size_t>(active_)].reached;
      const bool due = c.trigger == ReferenceTrigger::at_time ? t >= c.time - 1e-12 : previous_settled;
      if (due) {
        active_ = static_cast<int>(next);
        outcomes_[next].requested_at = t;
        requested_ = c.target;
        settled_since_ = -1.0;
      }
    }
    return requested_;
  }
  std::vector<ReferenceOutcome> take() { return std::move(outcomes_); }
  bool all_requested() const { return active_ + 1 == static_cast<int>(scenario_.references.size()); }
  // Whether the boom lies within `band` of a reach tolerance's edge for the active reference
  // (at rest there, rounding could still carry it across).
  bool at_tolerance_edge(const Vector8& x, double band) const {
    if (active_ < 0) return false;
    const Vector2& r = outcomes_[static_cast<std::size_t>(active_)].target;
    return std::abs(std::abs(x(2) - r(0)) - settings_.reach_tolerance) <= band ||
           std::abs(std::abs(x(3) - r(1)) - settings_.reach_tolerance) <= band;
  }
  bool all_reached() const {
    for (const ReferenceOutcome& o : outcomes_)
      if (!o.reached) return false;
    return true;
  }

 private:
  void track(double t, const Vector8& x, const Vector2& applied) {
    if (active_ < 0) return;
    ReferenceOutcome& o = outcomes_[static_cast<std::size_t>(active_)];
    const bool within = std::abs(x(2) - o.target(0)) <= settings_.reach_tolerance &&
                        std::abs(x(3) - o.target(1)) <= settings_.reach_tolerance;
    if (within && o.time_to_within < 0.0) o.time_to_within = t - o.requested_at;
    const bool settled = within && (applied - o.target).norm() <= 1e-6 &&
                         std::abs(x(0)) <= settings_.settle_swing && std::abs(x(1)) <= settings_.settle_swing;
    if (!settled) {
      settled_since_ = -1.0;
      return;
    }
    if (settled_since_ < 0.0) settled_since_ = t;
    if (!o.reached && t - settled_since_ >= settings_.settle_hold - 1e-12) {
      o.reached = true;
      o.time_to_settled = settled_since_ - o.requested_at;
    }
  }

  const Scenario& scenario_;
  const SimulationSettings& settings_;
  std::vector<ReferenceOutcome> outcomes_;
  Vector2 requested_;
  int active_ = -1;
  double settled_since_ = -1.0;
};

}  // namespace

std::string simulation_size_problem(const SimulationSettings& settings, double duration) {
  char text[160];
  const double steps = duration / settings.timing.plant_step;
  const double samples = steps / std::max(1, settings.record_every);
  if (!(steps <= kMaxPlantSteps))
    std::snprintf(text, sizeof text, "asks for %.3g plant steps of %g s (at most %.3g)", steps, settings.timing.plant_step, kMaxPlantSteps);
  else if (!(samples <= kMaxTrajectorySamples))
    std::snprintf(text, sizeof text, "asks for %.3g trajectory samples (at most %.3g)", samples, kMaxTrajectorySamples);
  else
    return "";
  return text;
}

SimulationResult simulate(const CraneModel& plant, const Controller& controller,
                          const Scenario& scenario, const SafetyLimits& limits,
                          const SimulationSettings& settings, ReferenceGovernor* governor) {
  return simulate(plant, controller, scenario, limits, settings, governor, PlantConditions{});
}

SimulationResult simulate(const CraneModel& plant, const Controller& controller, const Scenario& scenario,
                          const SafetyLimits& limits, const SimulationSettings& settings, ReferenceGovernor* governor,
                          const PlantConditions& conditions) {
  SimulationResult result;
  const WindField wind(conditions.wind);
  MeasurementNoise noise(conditions.noise);
  Vector8 measured = Vector8::Zero();
  const double h = settings.timing.plant_step;
  const long steps = std::lround(scenario.duration / h);
  result.samples.reserve(static_cast<std::size_t>(steps / std::max(1, settings.record_every) + 2));
  result.governor_step_seconds.reserve(static_cast<std::size_t>(steps / std::max(1, settings.timing.governor_every) + 2));
  result.min_clearance.assign(limits.boxes.size(), 1e300);

  Vector8 x = scenario.initial_state;
  Vector2 applied(x(2), x(3));
  ReferenceSchedule schedule(scenario, settings);
  ViolationLog violations;
  const int radial_slot = violations.add_slot(ViolationKind::swing_radial, "theta1");
  const int tangential_slot = violations.add_slot(ViolationKind::swing_tangential, "theta2");
  const int pitch_slot = violations.add_slot(ViolationKind::pitch, "theta3");
  const int ground_slot = violations.add_slot(ViolationKind::ground, "ground");
  std::vector<int> box_slots;
  for (const Box& box : limits.boxes) box_slots.push_back(violations.add_slot(ViolationKind::obstacle, box.name));
  // Actuator limits: the commanded torque over a limit is a violation; the plant gets it saturated.
  int torque_slots[2] = {-1, -1};
  for (int i = 0; i < 2; ++i)
    if (std::isfinite(limits.torque_max(i))) torque_slots[i] = violations.add_slot(ViolationKind::torque, i == 0 ? "u3" : "u4");
  GovernorOutput governed{applied, GovernorStatus::ok, 0.0, -1};
  if (governor != nullptr) {
    governed = governor->reset(x, applied);
    if (governed.status == GovernorStatus::infeasible_start) {
      result.infeasible_start = true;
      result.failure = governor->start_problem(x, applied);
    }
  }
  result.theta3_min = result.theta3_max = x(2);
  Vector2 u = Vector2::Zero(), commanded = Vector2::Zero();
  // The inner loop's integrator state (integral action; stays 0 without): starts at 0 with the
  // governor's reset, advanced at the control period from the sample the controller sees.
  Vector2 xi = Vector2::Zero();

  // The check's refusal at the last governor step if it was held (-1 after a step taken): a stall
  // names a refusal only when refusals, not the field at rest, kept v still (session 13's red
  // team: a stall at rest by pitch_min named a gap-side refusal of 15 s before).
  int last_refused = -1;
  const double governor_period = h * settings.timing.governor_every;
  double negative_since = -1.0;  // when the current run of negative margins began [s]
  // stop_at_rest: the state, integrator and v the run has stayed near since rest_since.
  const bool may_rest = settings.stop_at_rest > 0.0 && !(conditions.wind.gust > 0.0) && !noise.active();
  double rest_since = 0.0;
  Vector8 rest_x = x;
  Vector2 rest_xi = Vector2::Zero(), rest_v = applied;
  for (long step = 0; step <= steps && !result.infeasible_start; ++step) {
    const double t = static_cast<double>(step) * h;
    const Vector2 requested = schedule.update(t, x, applied);
    if (settings.stop_when_reached && !scenario.references.empty() && schedule.all_reached()) break;
    // What the controller and the governor see this step (noise is drawn once per step).
    measured = x;
    noise.corrupt(measured);
    if (step % settings.timing.governor_every == 0) {
      if (governor != nullptr) {
        const auto begin = std::chrono::steady_clock::now();
        governed = governor->step(measured, xi, requested);
        result.governor_step_seconds.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count());
        if (governed.status == GovernorStatus::holding) ++result.governor_holding_steps;
        if (std::isfinite(governed.payload_at_rest)) {  // fmin and fmax take the reading over the NaN of none yet
          result.payload_at_rest = governed.payload_at_rest;
          result.payload_at_rest_min = std::fmin(result.payload_at_rest_min, governed.payload_at_rest);
          result.payload_at_rest_max = std::fmax(result.payload_at_rest_max, governed.payload_at_rest);
        }
        if (governed.safety_margin < 0.0) {
          ++result.governor_negative_margin_steps;
          if (negative_since < 0.0) negative_since = t;
          result.governor_negative_margin_longest = std::max(result.governor_negative_margin_longest, t - negative_since + governor_period);
        } else {
          negative_since = -1.0;
        }
        if (governed.halvings >= 0 && governed.halvings <= kStepHeld) ++result.governor_steps[static_cast<std::size_t>(governed.halvings)];
        last_refused = governed.halvings == kStepHeld ? governed.refused_constraint : -1;
        if (governed.status == GovernorStatus::stalled && result.stalled_at < 0.0) {
          result.stalled_at = t;
          result.stalled_constraint = governed.limiting_constraint;
          result.stalled_repelling = governed.repelling_constraint;
          result.stalled_refused = last_refused;
          result.stalled_applied = governed.applied;
          result.stalled_requested = requested;
          result.stalled_distance = (requested - governed.applied).norm();
        }
      } else {
        governed.applied = requested;
      }
      applied = governed.applied;
      if (may_rest) {
        constexpr double kBound = SimulationResult::kAtRest;
        const bool still = (x - rest_x).cwiseAbs().maxCoeff() <= kBound && (xi - rest_xi).cwiseAbs().maxCoeff() <= kBound &&
                           (applied - rest_v).cwiseAbs().maxCoeff() <= kBound && schedule.all_requested() &&
                           governed.status != GovernorStatus::holding &&
                           !schedule.at_tolerance_edge(x, 100.0 * kBound);
        if (!still) {
          rest_since = t, rest_x = x, rest_xi = xi, rest_v = applied;
        } else if (t - rest_since >= settings.stop_at_rest - 1e-12) {
          result.stopped_at_rest = true;  // this step is the run's last (recorded, then the loop ends)
        }
      }
    }
    if (step % settings.timing.control_every == 0) {
      commanded = controller.torque(measured, applied, xi);
      u = commanded.cwiseMax(-limits.torque_max).cwiseMin(limits.torque_max);
      xi = controller.integrate(xi, measured, applied);
    }

    // Checks at every plant step.
    const Vector3 load = load_position(plant, x.head<4>());
    result.peak_theta1 = std::max(result.peak_theta1, std::abs(x(0)));
    result.peak_theta2 = std::max(result.peak_theta2, std::abs(x(1)));
    result.peak_u3 = std::max(result.peak_u3, std::abs(commanded(0)));
    result.peak_u4 = std::max(result.peak_u4, std::abs(commanded(1)));
    for (int i = 0; i < 2; ++i)
      if (torque_slots[i] >= 0) violations.check(torque_slots[i], std::abs(commanded(i)) - limits.torque_max(i), t);
    result.theta3_min = std::min(result.theta3_min, x(2));
    result.theta3_max = std::max(result.theta3_max, x(2));
    violations.check(radial_slot, std::abs(x(0)) - limits.swing_limit, t);
    violations.check(tangential_slot, std::abs(x(1)) - limits.swing_limit, t);
    violations.check(pitch_slot, std::max(limits.theta3_min - x(2), x(2) - limits.theta3_max), t);
    violations.check(ground_slot, limits.ground_z - (load(2) - limits.load_radius), t);
    for (std::size_t b = 0; b < limits.boxes.size(); ++b) {
      const double clearance = signed_distance(limits.boxes[b], load) - limits.load_radius;
      result.min_clearance[b] = std::min(result.min_clearance[b], clearance);
      violations.check(box_slots[b], -clearance, t);
    }
    if (step % settings.record_every == 0 || step == steps || result.stopped_at_rest) {
      result.samples.push_back({t, x, u, applied, requested, load, governed.status, governed.safety_margin,
                                governed.limiting_constraint, xi});
    }
    result.end_time = t;
    if (step == steps || result.stopped_at_rest) break;
    const bool stepped = wind.active() ? rk4_step(plant, x, u, wind.force(t), h) : rk4_step(plant, x, u, h);
    if (!stepped) {
      result.plant_failed = true;
      result.failure = "the plant left its domain (swing beyond the pendulum's range or non-finite state) at t = " +
                       std::to_string(t) + " s";
      break;
    }
  }
  result.references = schedule.take();
  result.violations = violations.take();
  return result;
}

}  // namespace boomgov
