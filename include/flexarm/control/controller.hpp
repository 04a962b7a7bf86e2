#pragma once
/// @file The controller policy interface: measurements in, actuator commands out.
#include <string>

#include <Eigen/Core>

#include "flexarm/control/measurement.hpp"

namespace flexarm::control {

/// Sensitivities of a controller, used for the integrator's Newton matrix.
/// Rows follow Actuator (commands) or the controller's own states; columns Channel or states.
struct Linearization {
  Eigen::MatrixXd command_by_measurement;  ///< n_actuators × n_channels: ∂u/∂m
  Eigen::MatrixXd command_by_state;        ///< n_actuators × n_states:   ∂u/∂x
  Eigen::MatrixXd rate_by_measurement;     ///< n_states × n_channels:    ∂ẋ/∂m
  Eigen::MatrixXd rate_by_state;           ///< n_states × n_states:      ∂ẋ/∂x
};

/// A continuous-time control law u = c(t, m, x), ẋ = g(t, m, x), with optional internal
/// states x (filters, integrators). It is evaluated inside the DAE residual, so:
/// - command() and state_rates() must be pure functions of their arguments (the integrator
///   calls them many times per step and on rejected steps; keep any state in x);
/// - they must be continuous in m and x between breakpoints (saturations are fine, steps
///   in time are not: use a disturbance or restart the run).
/// The measurement may contain readings that depend on the command itself (the consistent
/// root reaction τ − J_m θ̈); the DAE solves that loop as an algebraic equation.
///
/// \code
/// struct Stiffness final : flexarm::control::Controller {
///   flexarm::control::Command command(double, const flexarm::control::Measurement& m,
///                                     const Eigen::Ref<const Eigen::VectorXd>&) const override
///   { return {-20.0 * (m.theta - 0.09) - 10.0 * m.theta_dot}; }
///   std::string name() const override { return "stiffness"; }
/// };
/// \endcode
class Controller {
 public:
  using ConstVector = Eigen::Ref<const Eigen::VectorXd>;
  using Vector = Eigen::Ref<Eigen::VectorXd>;

  virtual ~Controller() = default;

  /// Number of internal states x.
  [[nodiscard]] virtual int n_states() const { return 0; }
  /// x(0); the default is zero.
  virtual void initial_states(Vector x) const { x.setZero(); }
  /// Actuator commands u = c(t, m, x).
  [[nodiscard]] virtual Command command(double t, const Measurement& m, const ConstVector& x) const = 0;
  /// State rates ẋ = g(t, m, x); only called when n_states() > 0.
  virtual void state_rates(double t, const Measurement& m, const ConstVector& x, Vector x_dot) const;
  /// ∂c/∂(m, x) and ∂g/∂(m, x). The default differentiates command() and state_rates()
  /// by forward differences; override it for an exact Newton matrix.
  [[nodiscard]] virtual Linearization linearize(double t, const Measurement& m,
                                                const ConstVector& x) const;
  /// Short name for summaries and traces.
  [[nodiscard]] virtual std::string name() const = 0;
};

}  // namespace flexarm::control
