#pragma once
// The boom crane's Lagrangian dynamics M(q) qdd + C(q, qd) qd + g(q) = [0; I] u (paper eq 5),
// derived in docs/model.md. Free functions over fixed-size Eigen types: nothing allocates.
//
// q = [theta1 radial swing, theta2 tangential swing, theta3 boom pitch from vertical, theta4 boom yaw]
// x = [q, qd], u = [u3 pitch torque, u4 yaw torque].

#include <Eigen/Core>

#include "boomgov/runtime/crane_parameters.hpp"

namespace boomgov {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Vector4 = Eigen::Vector4d;
using Vector8 = Eigen::Matrix<double, 8, 1>;
using Matrix4 = Eigen::Matrix4d;
using Matrix8 = Eigen::Matrix<double, 8, 8>;
using Matrix34 = Eigen::Matrix<double, 3, 4>;
using Matrix82 = Eigen::Matrix<double, 8, 2>;
using Matrix28 = Eigen::Matrix<double, 2, 8>;

struct CraneModel {
  CraneParameters parameters;
  PlantModel kinematics = PlantModel::exact;
};

// Load position in the crane frame (pivot at the origin, z up) and its Jacobian d p / d q.
Vector3 load_position(const CraneModel& model, const Vector4& q);
Matrix34 load_jacobian(const CraneModel& model, const Vector4& q);
// Boom tip position L e_b.
Vector3 boom_tip(const CraneModel& model, const Vector4& q);

Matrix4 mass_matrix(const CraneModel& model, const Vector4& q);
// C(q, qd) built from the Christoffel symbols, so that Mdot - 2C is skew-symmetric.
Matrix4 coriolis_matrix(const CraneModel& model, const Vector4& q, const Vector4& qd);
Vector4 gravity_vector(const CraneModel& model, const Vector4& q);

// xdot = f(x, u). Returns false (xdot untouched) when the state leaves the model's domain
// (exact kinematics need theta1^2 + theta2^2 < 1) or is not finite.
bool state_derivative(const CraneModel& model, const Vector8& x, const Vector2& u, Vector8& xdot);
// The same with an external force on the payload (crane frame, e.g. wind): adds the generalised
// force J(q)^T F to the right-hand side.
bool state_derivative(const CraneModel& model, const Vector8& x, const Vector2& u, const Vector3& load_force,
                      Vector8& xdot);

double kinetic_energy(const CraneModel& model, const Vector8& x);
double potential_energy(const CraneModel& model, const Vector4& q);

// Input that holds the equilibrium q = [0, 0, theta3, theta4] (paper eq 18, evaluated at theta3).
Vector2 equilibrium_input(const CraneModel& model, double theta3);
// Equilibrium state x_v for the applied reference v = (theta3, theta4).
Vector8 equilibrium_state(const Vector2& reference);

// Linearisation of xdot = f(x, u) at the equilibrium of reference v (analytic).
struct Linearization {
  Matrix8 A;
  Matrix82 B;
};
Linearization linearize_at_equilibrium(const CraneModel& model, const Vector2& reference);

// Linearised at rest the crane decouples (docs/model.md) into the blocks (theta1, theta3,
// dtheta1, dtheta3) and (theta2, theta4, dtheta2, dtheta4): their indices in x. The compiler's
// Lyapunov matrices are block scalings over them, which the runtime's margin exploits.
inline constexpr int kBlockIndices[2][4] = {{0, 2, 4, 6}, {1, 3, 5, 7}};

}  // namespace boomgov
