#include "boomgov/runtime/crane_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace boomgov {
namespace {

// Height term w(theta1, theta2) of the load offset l*(theta1 e_r + theta2 e_t + w e_z) and its
// first and second derivatives; the only place where the two kinematics differ.
struct SwingHeight {
  double w, w1, w2, w11, w12, w22;
};

SwingHeight swing_height(PlantModel kinematics, double theta1, double theta2) {
  if (kinematics == PlantModel::paper) {
    return {-1.0 + 0.5 * (theta1 * theta1 + theta2 * theta2), theta1, theta2, 1.0, 0.0, 1.0};
  }
  const double r = std::sqrt(1.0 - theta1 * theta1 - theta2 * theta2);
  const double r3 = r * r * r;
  return {-r, theta1 / r, theta2 / r, 1.0 / r + theta1 * theta1 / r3, theta1 * theta2 / r3,
          1.0 / r + theta2 * theta2 / r3};
}

// Everything the dynamics need at (q, qd), computed once: the load Jacobian J and the
// velocity-product acceleration Jdot*qd of the load.
struct LoadTerms {
  Matrix34 J;
  Vector3 Jdot_qd;
  double s3, c3;
};

LoadTerms load_terms(const CraneModel& model, const Vector4& q, const Vector4& qd) {
  const double L = model.parameters.boom_length, l = model.parameters.rope_length;
  const SwingHeight h = swing_height(model.kinematics, q(0), q(1));
  const double s3 = std::sin(q(2)), c3 = std::cos(q(2));
  const double s4 = q(3) == 0.0 ? 0.0 : std::sin(q(3)), c4 = q(3) == 0.0 ? 1.0 : std::cos(q(3));
  const Vector3 e_r(c4, s4, 0.0), e_t(-s4, c4, 0.0), e_z(0.0, 0.0, 1.0);
  const double a = L * s3 + l * q(0);  // radial distance of the load from the yaw axis
  const double b = l * q(1);           // tangential offset
  LoadTerms t;
  t.s3 = s3;
  t.c3 = c3;
  t.J.col(0) = l * e_r + l * h.w1 * e_z;
  t.J.col(1) = l * e_t + l * h.w2 * e_z;
  t.J.col(2) = L * c3 * e_r - L * s3 * e_z;
  t.J.col(3) = a * e_t - b * e_r;
  const double omega = qd(3);
  const double a_dot = l * qd(0) + L * c3 * qd(2), b_dot = l * qd(1);
  const double w_quadratic = h.w11 * qd(0) * qd(0) + 2.0 * h.w12 * qd(0) * qd(1) + h.w22 * qd(1) * qd(1);
  t.Jdot_qd = (-L * s3 * qd(2) * qd(2) - 2.0 * b_dot * omega - a * omega * omega) * e_r +
              (2.0 * a_dot * omega - b * omega * omega) * e_t +
              (-L * c3 * qd(2) * qd(2) + l * w_quadratic) * e_z;
  return t;
}

// Boom + ballast yaw inertia Jb(theta3) = Jx sin^2 + Jz cos^2 + Ib and its theta3 derivative.
double yaw_inertia(const CraneParameters& p, double s3, double c3) {
  return p.inertia_x * s3 * s3 + p.inertia_z * c3 * c3 + p.ballast_inertia;
}
double yaw_inertia_derivative(const CraneParameters& p, double s3, double c3) {
  return 2.0 * (p.inertia_x - p.inertia_z) * s3 * c3;
}

// g (M L/2 + m L - M1 L1/2): the gravity moment arm of the boom, load and ballast about the pivot.
double gravity_moment(const CraneParameters& p) {
  return p.gravity * (0.5 * p.boom_mass * p.boom_length + p.payload_mass * p.boom_length -
                      0.5 * p.ballast_mass * p.ballast_length);
}

Matrix4 mass_matrix_from(const CraneParameters& p, const LoadTerms& t) {
  Matrix4 M = p.payload_mass * t.J.transpose() * t.J;
  M(2, 2) += p.inertia_y;
  M(3, 3) += yaw_inertia(p, t.s3, t.c3);
  return M;
}

Vector4 gravity_from(const CraneParameters& p, const LoadTerms& t) {
  // m g J^T e_z for the load, plus the boom and ballast: V = g (M L/2 - M1 L1/2) cos theta3.
  Vector4 g = p.payload_mass * p.gravity * t.J.row(2).transpose();
  g(2) -= p.gravity * (0.5 * p.boom_mass * p.boom_length - 0.5 * p.ballast_mass * p.ballast_length) * t.s3;
  return g;
}

// M^-1 b for the symmetric positive definite 4x4 M (its lower triangle): an unrolled L D L^T
// factorisation, backward stable as a Cholesky one but with no square root on the dependency
// chain, and one reciprocal per pivot (the plant step's largest cost). A pivot that is not
// positive (M numerically singular, e.g. the exact kinematics' rope almost level) gives NaN, which
// state_derivative reports as leaving the model's domain. (Session 19's first version solved by
// 2x2 blocks, as fast, but its explicit 2x2 determinant cancels as the rope comes level, 4e-8 of
// qdd at 89.9 deg against 6e-10, and it returned finite garbage for a singular M.)
Vector4 solve_spd4(const Matrix4& M, const Vector4& b) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double d0 = M(0, 0);
  if (!(d0 > 0.0)) return Vector4::Constant(nan);
  const double i0 = 1.0 / d0;
  const double l10 = M(1, 0) * i0, l20 = M(2, 0) * i0, l30 = M(3, 0) * i0;
  const double d1 = M(1, 1) - l10 * M(1, 0);
  if (!(d1 > 0.0)) return Vector4::Constant(nan);
  const double i1 = 1.0 / d1;
  const double e21 = M(2, 1) - l20 * M(1, 0), e31 = M(3, 1) - l30 * M(1, 0);  // L_i1 d1
  const double l21 = e21 * i1, l31 = e31 * i1;
  const double d2 = M(2, 2) - l20 * M(2, 0) - l21 * e21;
  if (!(d2 > 0.0)) return Vector4::Constant(nan);
  const double i2 = 1.0 / d2;
  const double e32 = M(3, 2) - l30 * M(2, 0) - l31 * e21;  // L_32 d2
  const double l32 = e32 * i2;
  const double d3 = M(3, 3) - l30 * M(3, 0) - l31 * e31 - l32 * e32;
  if (!(d3 > 0.0)) return Vector4::Constant(nan);
  const double i3 = 1.0 / d3;
  // L z = b, then L^T x = D^-1 z.
  const double z0 = b(0), z1 = b(1) - l10 * z0, z2 = b(2) - l20 * z0 - l21 * z1, z3 = b(3) - l30 * z0 - l31 * z1 - l32 * z2;
  const double x3 = z3 * i3, x2 = z2 * i2 - l32 * x3, x1 = z1 * i1 - l21 * x2 - l31 * x3;
  const double x0 = z0 * i0 - l10 * x1 - l20 * x2 - l30 * x3;
  return {x0, x1, x2, x3};
}

bool in_domain(const CraneModel& model, const Vector8& x) {
  if (!x.allFinite()) return false;
  return model.kinematics == PlantModel::paper || x(0) * x(0) + x(1) * x(1) < 1.0;
}

}  // namespace

Vector3 load_position(const CraneModel& model, const Vector4& q) {
  const double L = model.parameters.boom_length, l = model.parameters.rope_length;
  const SwingHeight h = swing_height(model.kinematics, q(0), q(1));
  const double a = L * std::sin(q(2)) + l * q(0), b = l * q(1);
  const double s4 = std::sin(q(3)), c4 = std::cos(q(3));
  return {a * c4 - b * s4, a * s4 + b * c4, L * std::cos(q(2)) + l * h.w};
}

Matrix34 load_jacobian(const CraneModel& model, const Vector4& q) {
  return load_terms(model, q, Vector4::Zero()).J;
}

Vector3 boom_tip(const CraneModel& model, const Vector4& q) {
  const double L = model.parameters.boom_length;
  return {L * std::sin(q(2)) * std::cos(q(3)), L * std::sin(q(2)) * std::sin(q(3)), L * std::cos(q(2))};
}

Matrix4 mass_matrix(const CraneModel& model, const Vector4& q) {
  return mass_matrix_from(model.parameters, load_terms(model, q, Vector4::Zero()));
}

Matrix4 coriolis_matrix(const CraneModel& model, const Vector4& q, const Vector4& qd) {
  const CraneParameters& p = model.parameters;
  const double L = p.boom_length, l = p.rope_length;
  const LoadTerms t = load_terms(model, q, qd);
  const SwingHeight h = swing_height(model.kinematics, q(0), q(1));
  const double s4 = std::sin(q(3)), c4 = std::cos(q(3));
  const Vector3 e_r(c4, s4, 0.0), e_t(-s4, c4, 0.0), e_z(0.0, 0.0, 1.0);
  const double a = L * t.s3 + l * q(0), b = l * q(1);
  const double omega = qd(3), a_dot = l * qd(0) + L * t.c3 * qd(2), b_dot = l * qd(1);
  // Jdot, column by column (time derivatives of the columns of J).
  Matrix34 J_dot;
  J_dot.col(0) = l * omega * e_t + l * (h.w11 * qd(0) + h.w12 * qd(1)) * e_z;
  J_dot.col(1) = -l * omega * e_r + l * (h.w12 * qd(0) + h.w22 * qd(1)) * e_z;
  J_dot.col(2) = -L * t.s3 * qd(2) * e_r + L * t.c3 * omega * e_t - L * t.c3 * qd(2) * e_z;
  J_dot.col(3) = (-a * omega - b_dot) * e_r + (a_dot - b * omega) * e_t;
  // A point mass gives C = m J^T Jdot (then Mdot - 2C = m (Jdot^T J - J^T Jdot), skew).
  Matrix4 C = p.payload_mass * t.J.transpose() * J_dot;
  const double dJb = yaw_inertia_derivative(p, t.s3, t.c3);
  C(2, 3) += -0.5 * dJb * omega;
  C(3, 2) += 0.5 * dJb * omega;
  C(3, 3) += 0.5 * dJb * qd(2);
  return C;
}

Vector4 gravity_vector(const CraneModel& model, const Vector4& q) {
  return gravity_from(model.parameters, load_terms(model, q, Vector4::Zero()));
}

namespace {

bool derivative(const CraneModel& model, const Vector8& x, const Vector2& u, const Vector3* load_force, Vector8& xdot) {
  if (!in_domain(model, x) || !u.allFinite()) return false;
  const CraneParameters& p = model.parameters;
  const double L = p.boom_length, l = p.rope_length, m = p.payload_mass;
  // M, C qd and g do not depend on the yaw (rotating about the vertical keeps J^T J, J^T Jdot qd
  // and J^T e_z): they are load_terms' at theta4 = 0, where e_r, e_t, e_z are the axes, written out
  // entry by entry (the prediction's largest cost: 4 of these per RK4 step, 2000 steps a
  // prediction). There J's columns are (l, 0, l w1), (0, l, l w2), (L c3, 0, -L s3), (-b, a, 0).
  const SwingHeight h = swing_height(model.kinematics, x(0), x(1));
  const double s3 = std::sin(x(2)), c3 = std::cos(x(2));
  const double qd0 = x(4), qd1 = x(5), qd2 = x(6), omega = x(7);
  const double a = L * s3 + l * x(0), b = l * x(1);
  const double a_dot = l * qd0 + L * c3 * qd2, b_dot = l * qd1;
  // Jdot qd, the load's velocity-product acceleration, along the axes.
  const double w_quadratic = h.w11 * qd0 * qd0 + 2.0 * h.w12 * qd0 * qd1 + h.w22 * qd1 * qd1;
  const double jx = -L * s3 * qd2 * qd2 - 2.0 * b_dot * omega - a * omega * omega;
  const double jy = 2.0 * a_dot * omega - b * omega * omega;
  const double jz = -L * c3 * qd2 * qd2 + l * w_quadratic;
  // M = m J^T J + diag(0, 0, Iy, Jb(theta3)).
  Matrix4 M;
  M(0, 0) = m * l * l * (1.0 + h.w1 * h.w1);
  M(1, 0) = m * l * l * h.w1 * h.w2;
  M(2, 0) = m * l * L * (c3 - h.w1 * s3);
  M(3, 0) = -m * l * b;
  M(1, 1) = m * l * l * (1.0 + h.w2 * h.w2);
  M(2, 1) = -m * l * L * h.w2 * s3;
  M(3, 1) = m * l * a;
  M(2, 2) = m * L * L + p.inertia_y;
  M(3, 2) = -m * L * b * c3;
  M(3, 3) = m * (a * a + b * b) + yaw_inertia(p, s3, c3);
  // J^T of a force (fx, fy, fz) along the axes.
  auto generalised = [&](double fx, double fy, double fz) {
    return Vector4(l * (fx + h.w1 * fz), l * (fy + h.w2 * fz), L * (c3 * fx - s3 * fz), a * fy - b * fx);
  };
  // rhs = u - C qd - g: the load's m J^T (Jdot qd + g e_z), the boom's gyroscopic terms and the
  // boom's and ballast's gravity V = g (M L/2 - M1 L1/2) cos theta3.
  Vector4 rhs = -m * generalised(jx, jy, jz + p.gravity);
  const double dJb = yaw_inertia_derivative(p, s3, c3);
  rhs(2) += 0.5 * dJb * omega * omega + p.gravity * (0.5 * p.boom_mass * L - 0.5 * p.ballast_mass * p.ballast_length) * s3 + u(0);
  rhs(3) += -dJb * qd2 * omega + u(1);
  if (load_force != nullptr) {
    // The force in the frame at theta4 = 0: rotated by -theta4.
    const double s4 = std::sin(x(3)), c4 = std::cos(x(3));
    const Vector3& F = *load_force;
    rhs += generalised(c4 * F(0) + s4 * F(1), -s4 * F(0) + c4 * F(1), F(2));
  }
  xdot.head<4>() = x.segment<4>(4);
  xdot.tail<4>() = solve_spd4(M, rhs);
  return xdot.allFinite();
}

}  // namespace

bool state_derivative(const CraneModel& model, const Vector8& x, const Vector2& u, Vector8& xdot) {
  return derivative(model, x, u, nullptr, xdot);
}

bool state_derivative(const CraneModel& model, const Vector8& x, const Vector2& u, const Vector3& load_force,
                      Vector8& xdot) {
  return derivative(model, x, u, &load_force, xdot);
}

double kinetic_energy(const CraneModel& model, const Vector8& x) {
  const Vector4 qd = x.tail<4>();
  return 0.5 * qd.dot(mass_matrix(model, x.head<4>()) * qd);
}

double potential_energy(const CraneModel& model, const Vector4& q) {
  const CraneParameters& p = model.parameters;
  return p.gravity * (0.5 * p.boom_mass * p.boom_length - 0.5 * p.ballast_mass * p.ballast_length) *
             std::cos(q(2)) +
         p.payload_mass * p.gravity * load_position(model, q)(2);
}

Vector2 equilibrium_input(const CraneModel& model, double theta3) {
  return {-gravity_moment(model.parameters) * std::sin(theta3), 0.0};
}

Vector8 equilibrium_state(const Vector2& reference) {
  Vector8 x = Vector8::Zero();
  x(2) = reference(0);
  x(3) = reference(1);
  return x;
}

Linearization linearize_at_equilibrium(const CraneModel& model, const Vector2& reference) {
  const CraneParameters& p = model.parameters;
  const Vector4 q(0.0, 0.0, reference(0), reference(1));
  const Matrix4 M = mass_matrix(model, q);
  // At rest Coriolis terms are quadratic in qd and drop out; M(q)^-1 multiplies B u - g(q) = 0,
  // so only the gravity stiffness dg/dq remains (w11 = w22 = 1, w12 = 0 at theta1 = theta2 = 0
  // for both kinematics).
  Matrix4 stiffness = Matrix4::Zero();
  stiffness(0, 0) = p.payload_mass * p.gravity * p.rope_length;
  stiffness(1, 1) = p.payload_mass * p.gravity * p.rope_length;
  stiffness(2, 2) = -gravity_moment(p) * std::cos(reference(0));
  const Eigen::LLT<Matrix4> M_llt(M);
  Linearization lin;
  lin.A.setZero();
  lin.A.topRightCorner<4, 4>().setIdentity();
  lin.A.bottomLeftCorner<4, 4>() = -M_llt.solve(stiffness);
  Eigen::Matrix<double, 4, 2> input_map = Eigen::Matrix<double, 4, 2>::Zero();
  input_map(2, 0) = 1.0;
  input_map(3, 1) = 1.0;
  lin.B.setZero();
  lin.B.bottomRows<4>() = M_llt.solve(input_map);
  return lin;
}

}  // namespace boomgov
