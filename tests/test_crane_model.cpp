// The crane model: inertia matrix, Coriolis structure, energy conservation, linearisation, and
// the reproduction of the paper's LQR gain.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>
#include <random>
#include <utility>

#include "boomgov/runtime/crane_model.hpp"
#include "boomgov/compiler/lqr.hpp"
#include "boomgov/runtime/integrator.hpp"
#include "boomgov/simulation/simulator.hpp"
#include "boomgov/runtime/units.hpp"

namespace boomgov {
namespace {


Vector4 random_configuration(std::mt19937& rng) {
  std::uniform_real_distribution<double> swing(-0.3, 0.3), pitch(10 * kDeg, 160 * kDeg), yaw(-7.0, 7.0);
  return {swing(rng), swing(rng), pitch(rng), yaw(rng)};
}

class BothKinematics : public ::testing::TestWithParam<PlantModel> {
 protected:
  CraneModel model{CraneParameters{}, GetParam()};
};

TEST_P(BothKinematics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  for (int i = 0; i < 2000; ++i) {
    const Matrix4 M = mass_matrix(model, random_configuration(rng));
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * M.norm());
    const Eigen::SelfAdjointEigenSolver<Matrix4> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6);
  }
}

TEST_P(BothKinematics, MdotMinusTwoCIsSkewSymmetric) {
  std::mt19937 rng(2);
  std::normal_distribution<double> rate(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Vector4 q = random_configuration(rng);
    const Vector4 qd(rate(rng), rate(rng), rate(rng), rate(rng));
    const double h = 1e-6;
    const Matrix4 M_dot = (mass_matrix(model, q + h * qd) - mass_matrix(model, q - h * qd)) / (2 * h);
    const Matrix4 N = M_dot - 2.0 * coriolis_matrix(model, q, qd);
    EXPECT_LT((N + N.transpose()).norm(), 1e-6 * (1.0 + N.norm())) << "at sample " << i;
  }
}

TEST_P(BothKinematics, CoriolisMatrixIsTheChristoffelFormOfM) {
  // C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k, with dM/dq by central differences:
  // pins C itself, not only C qd (a workless term would pass the energy and skew tests).
  std::mt19937 rng(7);
  std::normal_distribution<double> rate(0.0, 1.0);
  for (int n = 0; n < 100; ++n) {
    const Vector4 q = random_configuration(rng);
    const Vector4 qd(rate(rng), rate(rng), rate(rng), rate(rng));
    Matrix4 dM[4];
    for (int k = 0; k < 4; ++k) {
      Vector4 e = Vector4::Zero();
      e(k) = 1e-6;
      dM[k] = (mass_matrix(model, q + e) - mass_matrix(model, q - e)) / 2e-6;
    }
    Matrix4 C = Matrix4::Zero();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd(k);
    EXPECT_LT((C - coriolis_matrix(model, q, qd)).norm(), 1e-6 * (1.0 + C.norm())) << "at sample " << n;
  }
}

TEST_P(BothKinematics, CoriolisMatrixMatchesTheDynamics) {
  // C(q, qd) qd + g(q) from the matrices equals what state_derivative integrates.
  std::mt19937 rng(3);
  std::normal_distribution<double> rate(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Vector8 x;
    x.head<4>() = random_configuration(rng);
    for (int k = 4; k < 8; ++k) x(k) = rate(rng);
    const Vector2 u(rate(rng) * 50, rate(rng) * 20);
    Vector8 xdot;
    ASSERT_TRUE(state_derivative(model, x, u, xdot));
    const Vector4 q = x.head<4>(), qd = x.tail<4>();
    Vector4 Bu = Vector4::Zero();
    Bu(2) = u(0);
    Bu(3) = u(1);
    const Vector4 residual = mass_matrix(model, q) * xdot.tail<4>() + coriolis_matrix(model, q, qd) * qd +
                             gravity_vector(model, q) - Bu;
    EXPECT_LT(residual.norm(), 1e-9 * (1.0 + Bu.norm()));
  }
}

// As the rope comes level with the boom tip the exact kinematics' swing block m l^2 (I + w w^T),
// w = theta / r, grows nearly singular: the solve must stay within about cond(M) eps of the
// matrices' own solution (session 19's red team: a solve by 2x2 blocks with an explicit 2x2
// determinant read 4e-8 at 89.9 deg and 4e-5 at 89.99 deg).
TEST(CraneModel, TheSolveKeepsItsAccuracyAsTheRopeComesLevel) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  for (const auto& [swing_deg, bound] : {std::pair{89.0, 1e-10}, std::pair{89.9, 1e-8}, std::pair{89.99, 1e-6}}) {
    const double s = std::sin(swing_deg * kDeg);
    Vector8 x;
    x << s * std::cos(0.7), s * std::sin(0.7), 60 * kDeg, 0.5, 0.3, -0.2, 0.1, 0.25;
    const Vector2 u(-40.0, 3.0);
    Vector8 xdot;
    ASSERT_TRUE(state_derivative(model, x, u, xdot)) << swing_deg;
    const Vector4 q = x.head<4>(), qd = x.tail<4>();
    Vector4 rhs = -coriolis_matrix(model, q, qd) * qd - gravity_vector(model, q);
    rhs(2) += u(0), rhs(3) += u(1);
    using Matrix4l = Eigen::Matrix<long double, 4, 4>;
    using Vector4l = Eigen::Matrix<long double, 4, 1>;
    const Vector4l reference = Matrix4l(mass_matrix(model, q).cast<long double>()).llt().solve(Vector4l(rhs.cast<long double>()));
    const double error = static_cast<double>((xdot.tail<4>().cast<long double>() - reference).norm() / reference.norm());
    EXPECT_LT(error, bound) << "swing " << swing_deg << " deg";
  }
}

TEST_P(BothKinematics, GravityIsTheGradientOfThePotential) {
  std::mt19937 rng(4);
  for (int i = 0; i < 200; ++i) {
    const Vector4 q = random_configuration(rng);
    Vector4 numeric;
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-6;
      Vector4 e = Vector4::Zero();
      e(k) = h;
      numeric(k) = (potential_energy(model, q + e) - potential_energy(model, q - e)) / (2 * h);
    }
    EXPECT_LT((numeric - gravity_vector(model, q)).norm(), 1e-6);
  }
}

TEST_P(BothKinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Vector4 q = random_configuration(rng);
    Matrix34 numeric;
    for (int k = 0; k < 4; ++k) {
      const double h = 1e-6;
      Vector4 e = Vector4::Zero();
      e(k) = h;
      numeric.col(k) = (load_position(model, q + e) - load_position(model, q - e)) / (2 * h);
    }
    EXPECT_LT((numeric - load_jacobian(model, q)).norm(), 1e-8);
  }
}

TEST_P(BothKinematics, EnergyIsConservedWithoutInput) {
  // With u = 0 the boom hangs down (theta3 = pi is its stable rest): start it swinging about
  // that rest, slewing, with the load swinging, and run RK4 at 1 ms for 20 s.
  Vector8 x;
  x << 0.1, -0.08, std::numbers::pi - 0.3, 0.3, 0.2, -0.3, 0.2, 0.5;
  const double e0 = kinetic_energy(model, x) + potential_energy(model, x.head<4>());
  double peak_kinetic = 0.0, worst_drift = 0.0;
  for (int step = 0; step < 20000; ++step) {
    ASSERT_TRUE(rk4_step(model, x, Vector2::Zero(), 1e-3));
    const double kinetic = kinetic_energy(model, x);
    peak_kinetic = std::max(peak_kinetic, kinetic);
    worst_drift = std::max(worst_drift, std::abs(kinetic + potential_energy(model, x.head<4>()) - e0));
  }
  EXPECT_GT(peak_kinetic, 1.0);
  EXPECT_LT(worst_drift, 1e-6 * peak_kinetic) << "drift " << worst_drift << " J, peak kinetic " << peak_kinetic << " J";
}

TEST_P(BothKinematics, LinearizationMatchesCentralDifferences) {
  for (const double theta3 : {20 * kDeg, 60 * kDeg, 88 * kDeg, 105 * kDeg, 150 * kDeg}) {
    const Vector2 v(theta3, -0.7);
    const Linearization lin = linearize_at_equilibrium(model, v);
    const Vector8 xv = equilibrium_state(v);
    const Vector2 ueq = equilibrium_input(model, theta3);
    Vector8 f0;
    ASSERT_TRUE(state_derivative(model, xv, ueq, f0));
    EXPECT_LT(f0.norm(), 1e-12) << "u_eq must hold the equilibrium";
    const double h = 1e-6;
    for (int k = 0; k < 8; ++k) {
      Vector8 e = Vector8::Zero(), fp, fm;
      e(k) = h;
      ASSERT_TRUE(state_derivative(model, xv + e, ueq, fp));
      ASSERT_TRUE(state_derivative(model, xv - e, ueq, fm));
      EXPECT_LT(((fp - fm) / (2 * h) - lin.A.col(k)).norm(), 1e-6) << "A column " << k << " at " << theta3;
    }
    for (int k = 0; k < 2; ++k) {
      Vector2 e = Vector2::Zero();
      e(k) = h;
      Vector8 fp, fm;
      ASSERT_TRUE(state_derivative(model, xv, ueq + e, fp));
      ASSERT_TRUE(state_derivative(model, xv, ueq - e, fm));
      EXPECT_LT(((fp - fm) / (2 * h) - lin.B.col(k)).norm(), 1e-6) << "B column " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinematics, BothKinematics, ::testing::Values(PlantModel::exact, PlantModel::paper),
                         [](const auto& info) { return info.param == PlantModel::exact ? "exact" : "paper"; });

TEST(CraneModel, PaperKinematicsReproduceThePrintedEquationsTerms) {
  // Spot checks of eqs (1)-(4) with the typos fixed (docs/model.md).
  const CraneModel model{CraneParameters{}, PlantModel::paper};
  const CraneParameters& p = model.parameters;
  const Vector4 q(0.1, -0.05, 1.1, 0.4);
  const Matrix4 M = mass_matrix(model, q);
  const double m = p.payload_mass, l = p.rope_length, L = p.boom_length;
  const double s3 = std::sin(q(2)), c3 = std::cos(q(2));
  EXPECT_NEAR(M(0, 0), m * l * l * (1 + q(0) * q(0)), 1e-12);
  EXPECT_NEAR(M(0, 1), m * l * l * q(0) * q(1), 1e-12);
  EXPECT_NEAR(M(0, 2), m * l * L * (c3 - q(0) * s3), 1e-12);
  EXPECT_NEAR(M(0, 3), -m * l * l * q(1), 1e-12);
  EXPECT_NEAR(M(1, 1), m * l * l * (1 + q(1) * q(1)), 1e-12);
  EXPECT_NEAR(M(1, 2), -m * l * L * q(1) * s3, 1e-12);
  EXPECT_NEAR(M(1, 3), m * l * l * q(0) + m * l * L * s3, 1e-12);
  EXPECT_NEAR(M(2, 2), m * L * L + p.inertia_y, 1e-12);
  EXPECT_NEAR(M(2, 3), -m * l * L * q(1) * c3, 1e-12);
  EXPECT_NEAR(M(3, 3), m * L * L * s3 * s3 + m * l * l * (q(0) * q(0) + q(1) * q(1)) + 2 * m * l * L * q(0) * s3 +
                           p.ballast_inertia + p.inertia_x * s3 * s3 + p.inertia_z * c3 * c3,
              1e-12);
  const Vector4 g = gravity_vector(model, q);
  EXPECT_NEAR(g(0), m * p.gravity * l * q(0), 1e-12);
  EXPECT_NEAR(g(2), -p.gravity * (0.5 * p.boom_mass * L + m * L - 0.5 * p.ballast_mass * p.ballast_length) * s3, 1e-12);
}

TEST(CraneModel, ExactKinematicsKeepTheRopeLength) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  std::mt19937 rng(6);
  for (int i = 0; i < 100; ++i) {
    const Vector4 q = random_configuration(rng);
    EXPECT_NEAR((load_position(model, q) - boom_tip(model, q)).norm(), model.parameters.rope_length, 1e-12);
  }
}

TEST(Lqr, ReproducesThePapersGain) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  const LqrDesign design = design_lqr(model, std::numbers::pi / 3, LqrWeights{});
  ASSERT_TRUE(design.ok) << design.message;
  Matrix28 paper;
  paper << -106.1665, 0, 89.6362, 0, -11.28, 0, 68.877, 0,  //
      0, -91.3357, 0, 31.6228, 0, -7.8488, 0, 52.3688;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 8; ++c) {
      if (paper(r, c) == 0.0) {
        EXPECT_NEAR(design.K(r, c), 0.0, 1e-9);
      } else {
        EXPECT_LT(std::abs(design.K(r, c) / paper(r, c) - 1.0), 1e-4)
            << "K(" << r << "," << c << ") = " << design.K(r, c) << " vs " << paper(r, c);
      }
    }
  EXPECT_LT(design.relative_residual, 1e-9);
}

TEST(Lqr, ClosedLoopWithThePapersGainIsStableOnlyBelowTheHorizontalBoom) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  const LqrDesign design = design_lqr(model, std::numbers::pi / 3, LqrWeights{});
  ASSERT_TRUE(design.ok);
  auto max_real = [&](double theta3) {
    const Linearization lin = linearize_at_equilibrium(model, Vector2(theta3, 0.0));
    const Matrix8 A_cl = lin.A - lin.B * design.K;
    return Eigen::EigenSolver<Matrix8>(A_cl).eigenvalues().real().maxCoeff();
  };
  for (double deg = 10; deg < 89.5; deg += 1) EXPECT_LT(max_real(deg * kDeg), 0.0) << deg << " deg";
  for (double deg = 91; deg <= 160; deg += 1) EXPECT_GT(max_real(deg * kDeg), 0.0) << deg << " deg";
}

TEST(Lqr, GainScheduleStabilisesEveryGridPointAndInterpolates) {
  const CraneModel model{CraneParameters{}, PlantModel::exact};
  GainSchedule schedule;
  std::string error;
  ASSERT_TRUE(design_gain_schedule(model, LqrWeights{}, 10 * kDeg, 160 * kDeg, 57, 2 * kDeg, schedule, error)) << error;
  for (std::size_t i = 0; i < schedule.theta3.size(); ++i) {
    EXPECT_GT(std::abs(schedule.theta3[i] - std::numbers::pi / 2), 2 * kDeg - 1e-12);
    const Linearization lin = linearize_at_equilibrium(model, Vector2(schedule.theta3[i], 0.0));
    EXPECT_LT(Eigen::EigenSolver<Matrix8>(lin.A - lin.B * schedule.gains[i]).eigenvalues().real().maxCoeff(), 0.0);
    EXPECT_LT((interpolate_gain(schedule, schedule.theta3[i]) - schedule.gains[i]).norm(), 1e-12);
  }
  // Between the nodes too: the interpolated gain stabilises every pitch but 90 deg, where the
  // radial swing is out of the pitch torque's reach for any K (marginal, not unstable).
  for (double deg = 10.0; deg <= 160.0; deg += 0.01) {
    if (std::abs(deg - 90.0) < 0.005) continue;
    const Linearization lin = linearize_at_equilibrium(model, Vector2(deg * kDeg, 0.0));
    const double max_real =
        Eigen::EigenSolver<Matrix8>(lin.A - lin.B * interpolate_gain(schedule, deg * kDeg)).eigenvalues().real().maxCoeff();
    ASSERT_LT(max_real, 0.0) << "interpolated gain unstable at " << deg << " deg";
  }
  const double mid = 0.5 * (schedule.theta3[0] + schedule.theta3[1]);
  EXPECT_LT((interpolate_gain(schedule, mid) - 0.5 * (schedule.gains[0] + schedule.gains[1])).norm(), 1e-9);
}

}  // namespace
}  // namespace boomgov
