#include "boomgov/compiler/loop_certificate.hpp"

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <functional>

namespace boomgov {
namespace {

struct Loop {
  Matrix8 A;
  Matrix82 B;
  Matrix28 K;
  bool integral = false;  // with integral action u also has -K_i xi, xi' = (theta3, theta4) - v
  Matrix2 K_i = Matrix2::Zero();
};

Loop loop_at(const Controller& controller, double theta3v) {
  const Linearization lin = linearize_at_equilibrium(controller.model, Vector2(theta3v, 0.0));
  return {lin.A, lin.B, controller.gain_at(theta3v), controller.integral.enabled, controller.integral_gain_at(theta3v)};
}

CraneModel true_plant(const LoopPlant& loop) {
  CraneModel plant = loop.controller.model;
  plant.parameters.payload_mass = loop.true_payload;
  return plant;
}

Loop loop_at(const LoopPlant& loop, double theta3v) {
  if (loop.true_payload == loop.controller.model.parameters.payload_mass) return loop_at(loop.controller, theta3v);
  // Without integral action the boom comes to rest off v (resting_pitch); with it, at v.
  const double rest = loop.controller.integral.enabled ? theta3v : resting_pitch(loop, theta3v);
  const Linearization lin = linearize_at_equilibrium(true_plant(loop), Vector2(rest, 0.0));
  return {lin.A, lin.B, loop.controller.gain_at(theta3v), loop.controller.integral.enabled, loop.controller.integral_gain_at(theta3v)};
}

// [A - B K, -B K_i; C, 0] over (x - x_v, xi), C picking theta3 and theta4.
Matrix10 augmented(const Loop& l) { return augmented_closed_loop(l.A, l.B, l.K, l.K_i); }

// Closed intervals of [lo, hi] where ok(t) holds, given ok on the grid: each change between two
// grid points is bisected to 1e-7 rad, keeping the side where ok holds (so the ends are
// certified points themselves).
std::vector<PitchInterval> intervals_where(const std::vector<double>& grid, const std::vector<char>& good,
                                           const std::function<bool(double)>& ok) {
  auto boundary = [&](double inside, double outside) {
    while (std::abs(outside - inside) > 1e-7) {
      const double mid = 0.5 * (inside + outside);
      (ok(mid) ? inside : outside) = mid;
    }
    return inside;
  };
  std::vector<PitchInterval> out;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (!good[i]) continue;
    const double start = (i == 0) ? grid[0] : boundary(grid[i], grid[i - 1]);
    std::size_t j = i;
    while (j + 1 < grid.size() && good[j + 1]) ++j;
    const double end = (j + 1 == grid.size()) ? grid[j] : boundary(grid[j], grid[j + 1]);
    out.push_back({start, end});
    i = j;
  }
  return out;
}

double continuous_rate(const Loop& l) {
  if (l.integral) return -largest_real_part(augmented(l));
  return -largest_real_part(closed_loop(l.A, l.B, l.K));
}

double sampled_rate(const Loop& l, double control_period) {
  // exp([A B; 0 0] T) = [Phi Gamma; 0 I] (Van Loan).
  Eigen::Matrix<double, 10, 10> augmented = Eigen::Matrix<double, 10, 10>::Zero();
  augmented.topLeftCorner<8, 8>() = l.A * control_period;
  augmented.topRightCorner<8, 2>() = l.B * control_period;
  const Eigen::Matrix<double, 10, 10> e = augmented.exp();
  const Matrix8 sampled = e.topLeftCorner<8, 8>() - e.topRightCorner<8, 2>() * l.K;
  if (l.integral) {
    // With the integrator as the controller runs it (Controller::integrate): u(k) uses xi(k),
    // then xi(k+1) = xi(k) + T (theta(k) - v).
    Matrix10 z = Matrix10::Zero();
    z.topLeftCorner<8, 8>() = sampled;
    z.topRightCorner<8, 2>() = -e.topRightCorner<8, 2>() * l.K_i;
    z(8, 2) = z(9, 3) = control_period;
    z(8, 8) = z(9, 9) = 1.0;
    return -std::log(Eigen::EigenSolver<Matrix10>(z, false).eigenvalues().cwiseAbs().maxCoeff()) / control_period;
  }
  const double radius = Eigen::EigenSolver<Matrix8>(sampled, false).eigenvalues().cwiseAbs().maxCoeff();
  return -std::log(radius) / control_period;
}

}  // namespace

double resting_pitch(const LoopPlant& loop, double theta3v) {
  const CraneModel plant = true_plant(loop);
  const double k = loop.controller.gain_at(theta3v)(0, 2);
  const double held = equilibrium_input(loop.controller.model, theta3v)(0);
  auto residual = [&](double t) { return equilibrium_input(plant, t)(0) + k * (t - theta3v) - held; };
  double t = theta3v;
  for (int i = 0; i < 30; ++i) {
    constexpr double h = 1e-7;
    const double r = residual(t), slope = (residual(t + h) - r) / h;
    if (!(std::abs(slope) > 0.0)) break;
    const double next = t - r / slope;
    if (std::abs(next - t) < 1e-13) return next;
    t = next;
  }
  return t;
}

ReferenceLoop reference_loop(const LoopPlant& loop, double theta3v) {
  ReferenceLoop out;
  out.plant = true_plant(loop);
  const Linearization lin = linearize_at_equilibrium(out.plant, Vector2(theta3v, 0.0));
  const Controller& k = loop.controller;
  const Loop l{lin.A, lin.B, k.gain_at(theta3v), k.integral.enabled, k.integral_gain_at(theta3v)};
  if (l.integral) out.closed = augmented(l);
  else out.closed.topLeftCorner<8, 8>() = closed_loop(l.A, l.B, l.K);
  out.input.topRows<8>() = lin.B;
  out.gain.leftCols<8>() = l.K;
  if (l.integral) out.gain.rightCols<2>() = l.K_i;
  return out;
}

double continuous_decay_rate(const Controller& controller, double theta3v) { return continuous_rate(loop_at(controller, theta3v)); }
double continuous_decay_rate(const LoopPlant& loop, double theta3v) { return continuous_rate(loop_at(loop, theta3v)); }
double sampled_decay_rate(const Controller& controller, double theta3v, double control_period) {
  return sampled_rate(loop_at(controller, theta3v), control_period);
}
double sampled_decay_rate(const LoopPlant& loop, double theta3v, double control_period) {
  return sampled_rate(loop_at(loop, theta3v), control_period);
}

bool LoopCertificate::contains(double theta3v) const {
  return std::any_of(certified.begin(), certified.end(),
                     [&](const PitchInterval& i) { return theta3v >= i.lo && theta3v <= i.hi; });
}

LoopCertificate certify_loop(const Controller& controller, double lo, double hi, double control_period, double margin,
                             double step) {
  return certify_loop(std::vector<LoopPlant>{{controller, controller.model.parameters.payload_mass}}, lo, hi, control_period, margin, step);
}

LoopCertificate certify_loop(const std::vector<LoopPlant>& loops, double lo, double hi, double control_period, double margin,
                             double step) {
  LoopCertificate c;
  c.margin = margin;
  c.sampling_worst_rate = margin;
  if (!(hi >= lo) || loops.empty()) return c;
  std::vector<double> grid;
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / step)));
  for (int i = 0; i <= n; ++i) grid.push_back(i == n ? hi : lo + (hi - lo) * i / n);
  auto continuous_holds = [&](double t) {
    return std::all_of(loops.begin(), loops.end(), [&](const LoopPlant& l) { return continuous_decay_rate(l, t) >= margin; });
  };
  auto both_hold = [&](double t) {
    return std::all_of(loops.begin(), loops.end(), [&](const LoopPlant& l) {
      return continuous_decay_rate(l, t) >= margin && sampled_decay_rate(l, t, control_period) >= margin;
    });
  };
  std::vector<char> continuous_ok, both_ok;
  for (const double t : grid) {
    bool continuous_all = true, both_all = true;
    for (const LoopPlant& l : loops) {
      const bool continuous = continuous_decay_rate(l, t) >= margin;
      if (!continuous) {  // then neither holds, and the period is not at fault
        continuous_all = both_all = false;
        continue;
      }
      const double sampled = sampled_decay_rate(l, t, control_period);
      continuous_all = continuous_all && continuous;
      both_all = both_all && continuous && sampled >= margin;
      // Where the continuous loop holds and the sampled one does not, the control period is at fault.
      if (continuous && sampled < c.sampling_worst_rate) {
        c.sampling_fails = true;
        c.sampling_worst_rate = sampled;
        c.sampling_worst_theta3v = t;
      }
    }
    continuous_ok.push_back(continuous_all);
    both_ok.push_back(both_all);
  }
  c.continuous = intervals_where(grid, continuous_ok, continuous_holds);
  c.certified = intervals_where(grid, both_ok, both_hold);
  return c;
}

}  // namespace boomgov
