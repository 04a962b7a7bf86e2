#pragma once
/// @file Morita's desired static state for a contact force, in closed form (eqs. (16)–(18)).
#include "flexarm/models/morita2002/parameters.hpp"

namespace flexarm::models::morita2002 {

/// Morita eqs. (16)–(18) for a desired contact force f_d:
///   w_d(r) = (3Lr² − r³) f_d / (6EI),  φ_d(r) = l_z r f_d / GJ,
///   θ_d = h₀ f_d / (3 EI GJ), h₀ = GJ L² + 3 EI l_z².
/// Derived values: root moment EI w_d''(0) = L f_d (the motor's feedforward torque),
/// torsion moment GJ φ_d'(0) = l_z f_d. On a Timoshenko arm (shear_stiffness > 0) the shear
/// adds f_d r/κGA to w_d (so f_d/κGA to w_d' and θ_d); moments are unchanged.
struct DesiredState {
  double contact_force_d = 0.0;   ///< f_d [N]
  double theta_d = 0.0;           ///< [rad]
  double root_moment_d = 0.0;     ///< EI w_d''(0) [N·m]
  double torsion_moment_d = 0.0;  ///< GJ φ_d'(0) [N·m]
  double w_tip_d = 0.0;           ///< w_d(L) [m]
  double phi_tip_d = 0.0;         ///< φ_d(L) [rad]

  MoritaArm arm;
  [[nodiscard]] double w(double r) const;      ///< w_d(r) [m]
  [[nodiscard]] double slope(double r) const;  ///< w_d'(r) [rad]
  [[nodiscard]] double phi(double r) const;    ///< φ_d(r) [rad]
};

[[nodiscard]] DesiredState desired_state(const MoritaArm& arm, double contact_force_d);

}  // namespace flexarm::models::morita2002
