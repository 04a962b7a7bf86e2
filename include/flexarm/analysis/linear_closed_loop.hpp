#pragma once
/// @file Exact time response of the semi-discrete closed loop with a linear controller.
#include <complex>

#include <Eigen/Core>

#include "flexarm/control/controller.hpp"
#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The FE model under a linear (affine) stateless control law u = c₀ + L m, reduced to an
/// ODE and solved in closed form: no time-stepping error at all. It is the reference the
/// integrator is measured against (docs/validation.md), and its eigenvalues are the
/// closed-loop spectrum of the FE model.
///
/// Reduction: q = Tξ with T an orthonormal basis of null(G) removes λ; the law is solved for
/// u (it may read v̇ and u itself, as the consistent root reaction does), giving
/// M_r ξ̈ + D_r ξ̇ + K_r ξ = f_r, then in energy coordinates z (see the .cpp) ż = A z + b, and
/// z(t) = z_∞ + V e^{Λt} V⁻¹ (z(0) − z_∞) from the eigen-decomposition A = V Λ V⁻¹.
/// λ is recovered from the full equations. Dense: meant for verification sizes (N ≲ 200).
class LinearClosedLoop {
 public:
  struct Sample {
    double theta = 0.0;          ///< [rad]
    double contact_force = 0.0;  ///< −λ [N]
    double hub_torque = 0.0;     ///< u [N·m]
    double contact_force_filtered = 0.0;  ///< through the optional low-pass [N]
  };

  /// The controller must be affine in the channels, stateless, and must not read the contact
  /// force (λ): its linearisation at m = 0 is taken as exact.
  /// `filter_bandwidth` > 0 adds the DAE's contact-force instrument (dae::OutputFilter).
  LinearClosedLoop(const dae::MechanicalSystem& system, const control::Controller& controller,
                   double filter_bandwidth = 0.0);

  /// Closed-loop eigenvalues (of A), unsorted [1/s].
  [[nodiscard]] const Eigen::VectorXcd& eigenvalues() const { return lambda_; }
  /// Response at t from rest (q = 0, v = 0), with no disturbance.
  [[nodiscard]] Sample from_rest(double t) const;
  /// The equilibrium the response tends to.
  [[nodiscard]] Sample equilibrium() const;

 private:
  [[nodiscard]] Sample sample(const Eigen::VectorXd& z) const;

  const dae::MechanicalSystem& system_;
  Eigen::MatrixXd T_;                 ///< null(G) basis
  Eigen::MatrixXd to_xi_, to_xi_dot_;  ///< energy coordinates → ξ, ξ̇
  Eigen::MatrixXd A_;                 ///< first-order system matrix
  Eigen::VectorXd b_, z_inf_;
  Eigen::MatrixXd u_by_q_, u_by_v_, u_by_a_;  ///< u = u0 + U_q q + U_v v + U_a a
  Eigen::VectorXd u0_;
  Eigen::VectorXcd lambda_;
  Eigen::MatrixXcd V_;
  Eigen::VectorXcd coefficients_;  ///< V⁻¹(z(0) − z_∞) for the start at rest
};

}  // namespace flexarm::analysis
