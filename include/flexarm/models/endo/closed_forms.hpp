#pragma once
/// @file Endo's desired static state for a contact force and a slider position, eq. (3).
#include "flexarm/models/endo/parameters.hpp"

namespace flexarm::models::endo {

/// Endo eq. (3) for a desired multiplier λ_d (= −f_d: λ_d = −100 N pushes with 100 N) and a
/// slider set point s_d, with c = l(1/K + l²/(3EI)):
///   w_d(x) = λ_d x (1/K + l x/(2EI) − x²/(6EI)),  φ_d(x) = λ_d x (l − x/2)/EI,
///   l θ_d + s_d = −λ_d c.
/// Derived values: shear force K[w_d' − φ_d] = λ_d all along the beam (so root_shear_d =
/// K w_d'(0) = λ_d), root moment EI φ_d'(0) = λ_d l, and at rest the hubs hold F_s = −λ_d,
/// τ_m = −λ_d l.
struct DesiredState {
  double lambda_d = 0.0;        ///< λ_d [N]
  double s_d = 0.0;             ///< [m]
  double theta_d = 0.0;         ///< [rad]
  double root_shear_d = 0.0;    ///< K w_d'(0) [N]
  double root_moment_d = 0.0;   ///< EI φ_d'(0) [N·m]
  double w_tip_d = 0.0;         ///< w_d(l) [m]
  double rotation_tip_d = 0.0;  ///< φ_d(l) [rad]

  EndoArm arm;
  [[nodiscard]] double w(double x) const;    ///< w_d(x) [m]
  [[nodiscard]] double phi(double x) const;  ///< φ_d(x) [rad]
};

/// Eq. (3) with the section constants EI and K of `arm`.
[[nodiscard]] DesiredState desired_state(const EndoArm& arm, double lambda_d, double s_d);

}  // namespace flexarm::models::endo
