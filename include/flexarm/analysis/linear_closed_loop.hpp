#pragma once
/// @file Exact time response of the semi-discrete closed loop with a linear controller.
#include <complex>
#include <string>

#include <Eigen/Core>

#include "flexarm/control/controller.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The FE model under a linear (affine) stateless control law u = c₀ + L m, reduced to an
/// ODE and solved in closed form: no time-stepping error at all. It is the reference the
/// integrator is measured against (docs/validation.md), and its eigenvalues are the
/// closed-loop spectrum of the FE model. Any model and controller: readings and actuators
/// are bound by name, as in dae::ClosedLoopDae.
///
/// Reduction: q = Tξ with T an orthonormal basis of null(G) removes λ; the law is solved for
/// u (it may read v̇ and u itself, as the consistent root reaction does), giving
/// M_r ξ̈ + D_r ξ̇ + K_r ξ = f_r, then in energy coordinates z (see the .cpp) ż = A z + b, and
/// z(t) = z_∞ + V e^{Λt} V⁻¹ (z(0) − z_∞) from the eigen-decomposition A = V Λ V⁻¹.
/// λ is recovered from the full equations. Dense: meant for verification sizes (N ≲ 200).
class LinearClosedLoop {
 public:
  /// The closed loop at one time, in the DAE's terms (no disturbance).
  struct State {
    Eigen::VectorXd q, v, a;  ///< coordinates, velocities, accelerations
    Eigen::VectorXd u;        ///< actuator inputs, one per system actuator
    Eigen::VectorXd lambda;   ///< constraint multipliers
    double filtered = 0.0;    ///< the output filter's reading (0 without one)
  };

  /// The controller must be affine in its readings, stateless, and must not read a
  /// multiplier (λ): its linearisation at m = 0 is taken as exact. A filter with
  /// bandwidth > 0 adds the DAE's instrument (dae::OutputFilter) as two more states.
  LinearClosedLoop(const dae::MechanicalSystem& system, const control::Controller& controller,
                   const dae::OutputFilter& filter = {});

  /// Closed-loop eigenvalues (of A), unsorted [1/s].
  [[nodiscard]] const Eigen::VectorXcd& eigenvalues() const { return lambda_; }
  /// Response at t from rest (q = 0, v = 0, the filter at its initial reading).
  [[nodiscard]] State from_rest(double t) const;
  /// The equilibrium the response tends to.
  [[nodiscard]] State equilibrium() const;
  /// A linear reading of a state, e.g. system.reading("contact_force").functional.
  [[nodiscard]] static double read(const dae::Functional& f, const State& s);
  /// The system's reading called `name` (throws ConfigError if it has none).
  [[nodiscard]] double read(const std::string& name, const State& s) const
  {
    return read(system_.reading(name).functional, s);
  }

 private:
  [[nodiscard]] State state(const Eigen::VectorXd& z) const;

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
