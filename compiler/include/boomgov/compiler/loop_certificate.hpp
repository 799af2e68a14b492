#pragma once
// Where the inner loop u = -K(v3) (x - x_v) + u_eq(v) (paper eq 20; K fixed or scheduled) is
// certified stable: the pitch range of applied references theta3v whose closed loop, linearised
// at the equilibrium x_v (docs/model.md section 7), decays at least at a given rate, both in
// continuous time and as the sampled loop the controller really is (zero-order hold at the
// control period). The compiler turns the result into constraints on v (docs/erg.md, "Certified
// pitch range"); `boomgov design` prints it.

#include <vector>

#include "boomgov/runtime/closed_loop.hpp"  // the loop itself, also checked by the runtime
#include "boomgov/runtime/controller.hpp"

namespace boomgov {

// With integral action the rates below are those of the augmented loop (x, xi).
// -max Re eig(A(theta3v) - B(theta3v) K(theta3v)) [1/s]: positive when the continuous loop is stable.
double continuous_decay_rate(const Controller& controller, double theta3v);

// The sampled loop x(k+1) = (Phi - Gamma K) x(k), Phi = e^{A T}, Gamma = int_0^T e^{A s} ds B
// (zero-order hold of u over the control period T [s]): -ln(spectral radius) / T [1/s], so that
// it compares with continuous_decay_rate (they agree as T -> 0). Negative: the samples grow.
double sampled_decay_rate(const Controller& controller, double theta3v, double control_period);

// The loop on a plant whose payload is not the one the controller was told (a load cell's
// error): the controller's model gives u_eq (the measured payload), the plant carries
// true_payload. Its boom comes to rest off v, where the true weight balances u_eq and the pitch
// gain (resting_pitch); the loop is linearised there, with the gain of v (docs/compiler.md,
// "Load cases"). With true_payload equal to the controller's, exactly the loop above.
struct LoopPlant {
  Controller controller;
  double true_payload = 0.0;  // [kg]
};
// The pitch where that plant rests while v is applied (swing zero; the decoupled gain moves no
// yaw): equilibrium_input(plant, theta3) = -K_pitch (theta3 - v3) + u_eq(v3), by Newton from v3.
double resting_pitch(const LoopPlant& loop, double theta3v);
double continuous_decay_rate(const LoopPlant& loop, double theta3v);
double sampled_decay_rate(const LoopPlant& loop, double theta3v, double control_period);

// The loop of a LoopPlant linearised at x_v itself, v = (theta3v, 0), over z = (x - x_v, xi): a
// payload error is then an input the loop answers (a vertical force (true - measured) g on the
// load, compiler/src/tightening.cpp), its rest offset part of the response. Without integral
// action xi's rows and columns are zero (xi stays 0). u = -gain z + u_eq(v).
struct ReferenceLoop {
  CraneModel plant;                  // the controller's model with the true payload
  Matrix10 closed = Matrix10::Zero();  // [A - B K, -B K_i; C, 0]
  Eigen::Matrix<double, 10, 2> input = Eigen::Matrix<double, 10, 2>::Zero();  // [B; 0]
  Eigen::Matrix<double, 2, 10> gain = Eigen::Matrix<double, 2, 10>::Zero();   // [K K_i]
};
ReferenceLoop reference_loop(const LoopPlant& loop, double theta3v);

struct PitchInterval {
  double lo = 0.0, hi = 0.0;  // [rad], closed
};

struct LoopCertificate {
  double margin = 0.0;                      // the decay rate asked for [1/s]
  std::vector<PitchInterval> continuous;    // where continuous_decay_rate >= margin
  std::vector<PitchInterval> certified;     // where both rates are >= margin
  // A pitch where the continuous loop is certified and the sampled one is not (the control
  // period is too long there), with its sampled rate; found = false when there is none.
  bool sampling_fails = false;
  double sampling_worst_theta3v = 0.0, sampling_worst_rate = 0.0;
  bool contains(double theta3v) const;
};

// Scans [lo, hi] on a grid of `step` [rad] and refines each boundary by bisection to 1e-7 rad,
// rounding it inwards: every returned interval lies inside the set it stands for, up to what
// the grid can miss between two certified points (the rates are smooth in theta3v; the
// schedule's interpolation is piecewise linear, docs/model.md section 12).
LoopCertificate certify_loop(const Controller& controller, double lo, double hi, double control_period, double margin,
                             double step = 0.05 * 3.14159265358979323846 / 180.0);
// The same over several plants (e.g. every pair of measured and true payload a load case can
// meet, docs/compiler.md "Load cases"): certified where every one of them is.
LoopCertificate certify_loop(const std::vector<LoopPlant>& loops, double lo, double hi, double control_period, double margin,
                             double step = 0.05 * 3.14159265358979323846 / 180.0);

}  // namespace boomgov
