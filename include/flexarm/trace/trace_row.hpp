#pragma once
/// @file One output row of a Morita simulation, and the CSV column names (SI units).
#include <array>

namespace flexarm::trace {

/// Columns, in CSV order. Units: docs/trace.md.
struct TraceRow {
  double t = 0.0;                     ///< [s]
  double theta = 0.0;                 ///< motor angle [rad]
  double theta_dot = 0.0;             ///< [rad/s]
  double tau = 0.0;                   ///< controller torque command [N·m]
  double tau_disturbance = 0.0;       ///< input disturbance added to it [N·m]
  double contact_force = 0.0;         ///< f = −λ [N], > 0 pushing the surface
  double contact_force_filtered = 0.0;  ///< f through the DAE's low-pass instrument [N]
  double root_moment = 0.0;           ///< the reading the controller uses [N·m]
  double root_moment_gauge = 0.0;     ///< EI w_h''(r_g) [N·m]
  double root_moment_reaction = 0.0;  ///< τ + d − J_m θ̈ [N·m]
  double torsion_moment = 0.0;        ///< GJ φ_h'(0) [N·m]
  double w_tip = 0.0;                 ///< w(L) [m]
  double phi_tip = 0.0;               ///< φ(L) [rad]
  double constraint_residual = 0.0;   ///< (Lθ − w_E − l_zφ_E)/L [-]
  double velocity_residual = 0.0;     ///< (Lθ̇ − ẇ_E − l_zφ̇_E)/L [1/s]
  double lyapunov = 0.0;              ///< V of eq. (19), k₁ = 1, k₂ = 1 + K_s, k₃ = K_p [J]

  static constexpr int n_columns = 16;
  static constexpr std::array<const char*, n_columns> names{
      "t",           "theta",           "theta_dot",           "tau",
      "tau_disturbance", "contact_force", "contact_force_filtered", "root_moment",       "root_moment_gauge",
      "root_moment_reaction", "torsion_moment", "w_tip",       "phi_tip",
      "constraint_residual", "velocity_residual", "lyapunov"};
  [[nodiscard]] std::array<double, n_columns> values() const
  {
    return {t,       theta,  theta_dot, tau, tau_disturbance, contact_force, contact_force_filtered, root_moment,
            root_moment_gauge, root_moment_reaction, torsion_moment, w_tip, phi_tip,
            constraint_residual, velocity_residual, lyapunov};
  }
};

}  // namespace flexarm::trace
