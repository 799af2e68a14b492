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
};

Loop loop_at(const Controller& controller, double theta3v) {
  const Linearization lin = linearize_at_equilibrium(controller.model, Vector2(theta3v, 0.0));
  return {lin.A, lin.B, controller.gain_at(theta3v)};
}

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

}  // namespace

Matrix10 augmented_closed_loop(const Controller& controller, double theta3v) {
  const Loop l = loop_at(controller, theta3v);
  Matrix10 out = Matrix10::Zero();
  out.topLeftCorner<8, 8>() = l.A - l.B * l.K;
  out.topRightCorner<8, 2>() = -l.B * controller.integral_gain_at(theta3v);
  out(8, 2) = out(9, 3) = 1.0;
  return out;
}

double continuous_decay_rate(const Controller& controller, double theta3v) {
  const Loop l = loop_at(controller, theta3v);
  if (controller.integral.enabled) return -Eigen::EigenSolver<Matrix10>(augmented_closed_loop(controller, theta3v), false).eigenvalues().real().maxCoeff();
  return -Eigen::EigenSolver<Matrix8>(l.A - l.B * l.K, false).eigenvalues().real().maxCoeff();
}

double sampled_decay_rate(const Controller& controller, double theta3v, double control_period) {
  const Loop l = loop_at(controller, theta3v);
  // exp([A B; 0 0] T) = [Phi Gamma; 0 I] (Van Loan).
  Eigen::Matrix<double, 10, 10> augmented = Eigen::Matrix<double, 10, 10>::Zero();
  augmented.topLeftCorner<8, 8>() = l.A * control_period;
  augmented.topRightCorner<8, 2>() = l.B * control_period;
  const Eigen::Matrix<double, 10, 10> e = augmented.exp();
  const Matrix8 sampled = e.topLeftCorner<8, 8>() - e.topRightCorner<8, 2>() * l.K;
  if (controller.integral.enabled) {
    // With the integrator as the controller runs it (Controller::integrate): u(k) uses xi(k),
    // then xi(k+1) = xi(k) + T (theta(k) - v).
    Matrix10 z = Matrix10::Zero();
    z.topLeftCorner<8, 8>() = sampled;
    z.topRightCorner<8, 2>() = -e.topRightCorner<8, 2>() * controller.integral_gain_at(theta3v);
    z(8, 2) = z(9, 3) = control_period;
    z(8, 8) = z(9, 9) = 1.0;
    return -std::log(Eigen::EigenSolver<Matrix10>(z, false).eigenvalues().cwiseAbs().maxCoeff()) / control_period;
  }
  const double radius = Eigen::EigenSolver<Matrix8>(sampled, false).eigenvalues().cwiseAbs().maxCoeff();
  return -std::log(radius) / control_period;
}

bool LoopCertificate::contains(double theta3v) const {
  return std::any_of(certified.begin(), certified.end(),
                     [&](const PitchInterval& i) { return theta3v >= i.lo && theta3v <= i.hi; });
}

LoopCertificate certify_loop(const Controller& controller, double lo, double hi, double control_period, double margin,
                             double step) {
  LoopCertificate c;
  c.margin = margin;
  c.sampling_worst_rate = margin;
  if (!(hi >= lo)) return c;
  std::vector<double> grid;
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / step)));
  for (int i = 0; i <= n; ++i) grid.push_back(i == n ? hi : lo + (hi - lo) * i / n);
  std::vector<char> continuous_ok, both_ok;
  for (const double t : grid) {
    const bool continuous = continuous_decay_rate(controller, t) >= margin;
    const double sampled = sampled_decay_rate(controller, t, control_period);
    continuous_ok.push_back(continuous);
    both_ok.push_back(continuous && sampled >= margin);
    // Where the continuous loop holds and the sampled one does not, the control period is at fault.
    if (continuous && sampled < c.sampling_worst_rate) {
      c.sampling_fails = true;
      c.sampling_worst_rate = sampled;
      c.sampling_worst_theta3v = t;
    }
  }
  c.continuous = intervals_where(grid, continuous_ok, [&](double t) { return continuous_decay_rate(controller, t) >= margin; });
  c.certified = intervals_where(grid, both_ok, [&](double t) {
    return continuous_decay_rate(controller, t) >= margin && sampled_decay_rate(controller, t, control_period) >= margin;
  });
  return c;
}

}  // namespace boomgov
