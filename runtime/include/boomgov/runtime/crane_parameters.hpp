#pragma once
// Physical parameters of the boom crane (the paper's Table 2 plus the inertias it leaves out).

namespace boomgov {

// Which load kinematics the plant (or a prediction) uses.
//  exact: load offset l*(theta1 e_r + theta2 e_t - sqrt(1 - theta1^2 - theta2^2) e_z), a true pendulum;
//  paper: the small-swing model l*(theta1 e_r + theta2 e_t - (1 - (theta1^2 + theta2^2)/2) e_z)
//         whose Lagrange equations are the paper's eqs (1)-(4) once their typos are fixed.
enum class PlantModel { exact, paper };

struct CraneParameters {
  double boom_mass = 2.5;        // M  [kg]
  double payload_mass = 3.5;     // m  [kg]
  double ballast_mass = 6.0;     // M1 [kg]
  double boom_length = 2.0;      // L  [m]
  double rope_length = 1.0;      // l  [m]
  double ballast_length = 0.5;   // L1 [m]
  double gravity = 9.81;         // g  [m/s^2]
  double inertia_x = 0.8;        // Jx [kg m^2] boom + ballast, see docs/model.md
  double inertia_y = 0.8;        // Jy [kg m^2]
  double inertia_z = 0.8;        // Jz [kg m^2]
  double ballast_inertia = 0.125;  // Ib [kg m^2]
};

}  // namespace boomgov
