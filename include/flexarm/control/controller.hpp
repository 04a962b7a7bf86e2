#pragma once
/// @file The controller policy interface: named readings in, named actuator commands out.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flexarm::control {

/// Sensitivities of a controller, used for the integrator's Newton matrix. Rows follow the
/// controller's actuators() (commands) or its states; columns its readings() or its states.
/// The DAE sizes every matrix once, at binding; `work` is scratch for the default
/// finite-difference linearisation, so that no call allocates.
struct Linearization {
  Eigen::MatrixXd command_by_reading;  ///< n_commands × n_readings: ∂u/∂m
  Eigen::MatrixXd command_by_state;    ///< n_commands × n_states:   ∂u/∂x
  Eigen::MatrixXd rate_by_reading;     ///< n_states × n_readings:   ∂ẋ/∂m
  Eigen::MatrixXd rate_by_state;       ///< n_states × n_states:     ∂ẋ/∂x
  struct Workspace {
    Eigen::VectorXd m, x, u0, u, g0, g;
  } work;

  /// Sizes every matrix (entries zero) and the workspace.
  void resize(Eigen::Index n_commands, Eigen::Index n_readings, Eigen::Index n_states);
};

/// A continuous-time control law u = c(t, m, x), ẋ = g(t, m, x), with optional internal
/// states x (filters, integrators). m holds the readings named by readings(), in that order,
/// and u the commands for the actuators named by actuators(); the DAE binds both lists to the
/// model's declared signals once, when it is built (a name the model lacks is a ConfigError).
/// The law is evaluated inside the DAE residual, so:
/// - command() and state_rates() must be pure functions of their arguments (the integrator
///   calls them many times per step and on rejected steps; keep any state in x), and must not
///   allocate (they run in the integrator's inner loop);
/// - they must be continuous in m and x between breakpoints (saturations are fine, steps
///   in time are not: use a disturbance or restart the run).
/// A reading may depend on the command itself (Morita's consistent root reaction τ − J_m θ̈);
/// the DAE solves that loop as an algebraic equation.
///
/// \code
/// struct Stiffness final : flexarm::control::Controller {
///   std::vector<std::string> readings() const override { return {"theta", "theta_dot"}; }
///   std::vector<std::string> actuators() const override { return {"hub_torque"}; }
///   void command(double, const ConstVector& m, const ConstVector&, Vector u) const override
///   { u[0] = -20.0 * (m[0] - 0.09) - 10.0 * m[1]; }
///   std::string name() const override { return "stiffness"; }
/// };
/// \endcode
class Controller {
 public:
  using ConstVector = Eigen::Ref<const Eigen::VectorXd>;
  using Vector = Eigen::Ref<Eigen::VectorXd>;

  virtual ~Controller() = default;

  /// Names of the model readings it reads, in the order of m.
  [[nodiscard]] virtual std::vector<std::string> readings() const = 0;
  /// Names of the model actuators it commands, in the order of u.
  [[nodiscard]] virtual std::vector<std::string> actuators() const = 0;
  /// Number of internal states x.
  [[nodiscard]] virtual int n_states() const { return 0; }
  /// x(0); the default is zero.
  virtual void initial_states(Vector x) const { x.setZero(); }
  /// Actuator commands u = c(t, m, x).
  virtual void command(double t, const ConstVector& m, const ConstVector& x, Vector u) const = 0;
  /// State rates ẋ = g(t, m, x); only called when n_states() > 0.
  virtual void state_rates(double t, const ConstVector& m, const ConstVector& x, Vector x_dot) const;
  /// ∂c/∂(m, x) and ∂g/∂(m, x) into `lin` (sized by Linearization::resize). The default
  /// differentiates command() and state_rates() by forward differences; override it for an
  /// exact Newton matrix.
  virtual void linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const;
  /// True when the law is affine in (m, x) with constant coefficients (linearize() then gives
  /// them exactly): the closed loop is LTI between breakpoints, and `solver.method: exact`
  /// propagates it without time-stepping. The default, false, keeps a law on IDA.
  [[nodiscard]] virtual bool is_linear() const { return false; }
  /// Short name for summaries and traces.
  [[nodiscard]] virtual std::string name() const = 0;
};

}  // namespace flexarm::control
