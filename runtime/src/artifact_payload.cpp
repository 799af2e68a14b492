// The artifact's payload-dependent inner loop: picking the load case of a measured payload.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "boomgov/runtime/artifact.hpp"

namespace boomgov {

std::array<double, 2> Artifact::payload_range() const {
  if (load_cases.empty()) return {crane.payload_mass, crane.payload_mass};
  return {load_cases.front().payload[0], load_cases.back().payload[1]};
}

const LoadCase& Artifact::load_case(double payload) const {
  static const LoadCase none;  // an artifact built in code without cases: zero gain, no restriction
  if (load_cases.empty()) return none;
  const int i = find_load_case(load_cases, payload);
  if (i >= 0) return load_cases[static_cast<std::size_t>(i)];
  return payload < load_cases.front().payload[0] ? load_cases.front() : load_cases.back();
}

PayloadStatus Artifact::check_payload(double payload, double accuracy) const noexcept {
  if (load_cases.empty()) {  // built in code: the nominal payload only
    const PayloadStatus s = boomgov::check_payload({}, payload_accuracy, payload, accuracy);
    if (s == PayloadStatus::outside_range && payload == crane.payload_mass) return PayloadStatus::ok;
    return s;
  }
  return boomgov::check_payload(load_cases, payload_accuracy, payload, accuracy);
}

std::string Artifact::payload_problem(double payload, double accuracy) const {
  char text[300];
  const std::array<double, 2> range = payload_range();
  switch (check_payload(payload, accuracy)) {
    case PayloadStatus::ok: return "";
    case PayloadStatus::invalid:
      std::snprintf(text, sizeof text, "payload %g kg with accuracy %g %% is not a measurement (a positive mass, a non-negative accuracy)",
                    payload, accuracy * 100.0);
      break;
    case PayloadStatus::outside_range:
      std::snprintf(text, sizeof text, "payload %g kg lies outside the range %g .. %g kg this artifact was compiled for (crane.payload_range)",
                    payload, range[0], range[1]);
      break;
    case PayloadStatus::accuracy_worse:
      std::snprintf(text, sizeof text, "payload accuracy %g %% is worse than the %g %% this artifact was certified for (crane.payload_accuracy)",
                    accuracy * 100.0, payload_accuracy * 100.0);
      break;
  }
  return text;
}

Controller Artifact::controller(double payload) const {
  const LoadCase& c = load_case(payload);
  Controller out;
  out.model = design_model();
  out.model.parameters.payload_mass = payload;  // u_eq (paper eq 18) with the measured mass
  out.gain = c.gain;
  out.schedule = c.gain_schedule;
  out.integral = integral;
  out.integral.period = timing.control_period();
  return out;
}

double Artifact::load_case_design_payload(std::size_t k) const {
  const LoadCase& c = load_cases.at(k);
  return c.payload[0] == c.payload[1] ? c.payload[0] : std::sqrt(c.payload[0] * c.payload[1]);
}

std::vector<double> Artifact::load_case_loop_payloads(std::size_t k) const {
  const LoadCase& c = load_cases.at(k);
  const double lightest = c.payload[0] / (1.0 + payload_accuracy), heaviest = c.payload[1] / (1.0 - payload_accuracy);
  if (!(heaviest > lightest)) return {load_case_design_payload(k)};
  return {load_case_design_payload(k), lightest, heaviest};
}

Controller Artifact::load_case_loop(std::size_t k, double true_payload) const {
  const LoadCase& c = load_cases.at(k);
  Controller out = controller(std::clamp(crane.payload_mass, c.payload[0], c.payload[1]));
  out.gain = c.gain;  // the case's, also where the nominal mass lies in a neighbour's closed cell
  out.schedule = c.gain_schedule;
  out.model.parameters.payload_mass = true_payload;
  return out;
}

}  // namespace boomgov
