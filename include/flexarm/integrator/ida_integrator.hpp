#pragma once
/// @file SUNDIALS IDA (variable-order BDF) behind a SUNDIALS-free facade.
#include <functional>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "flexarm/dae/residual_problem.hpp"

namespace flexarm::integrator {

struct IdaOptions {
  double rtol = 1e-6;  ///< relative tolerance
  double atol = 1e-8;  ///< absolute tolerance, every differential component
  /// Absolute tolerance of the algebraic components (u, λ, μ) in the Newton test only
  /// (they are not in the error test); see the comment in ida_integrator.cpp.
  double algebraic_atol = 1e-6;
  int max_order = 5;        ///< BDF order limit, 1..5
  long max_steps = 100000;  ///< internal steps allowed between two output times
  double max_step = 0.0;    ///< largest step [s]; 0: no limit
};

struct IdaStats {
  long steps = 0;
  long residual_evaluations = 0;
  long jacobian_evaluations = 0;
  long nonlinear_iterations = 0;
  long error_test_failures = 0;
  long convergence_failures = 0;
  int last_order = 0;
  double last_step = 0.0;
};

/// Integrates a dae::ResidualProblem with IDA, a sparse analytic Jacobian and KLU
/// (symbolic factorisation kept across steps and restarts). Algebraic components are
/// excluded from the error test (IDASetSuppressAlg). The problem must outlive the
/// integrator. Errors throw flexarm::SolverError with the time and IDA's reason.
class IdaIntegrator {
 public:
  IdaIntegrator(const dae::ResidualProblem& problem, const IdaOptions& options, double t0, const Eigen::VectorXd& y0,
                const Eigen::VectorXd& yp0);
  ~IdaIntegrator();
  IdaIntegrator(IdaIntegrator&&) noexcept;
  IdaIntegrator& operator=(IdaIntegrator&&) noexcept;
  IdaIntegrator(const IdaIntegrator&) = delete;
  IdaIntegrator& operator=(const IdaIntegrator&) = delete;

  /// The integrator never steps past t_stop (a breakpoint) until it is moved.
  void set_stop_time(double t_stop);
  /// Advances to t_out ≤ the stop time, interpolating within the last step, and returns t_out.
  /// y() and yp() then hold the state at t_out.
  double advance_to(double t_out);
  /// A function of the state whose change of sign from >= 0 to < 0 is an event.
  using EventFunction = std::function<double(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp)>;
  /// advance_to, stopping early at the first time t_e <= t_out at which `event` becomes < 0,
  /// located by bisection on IDA's interpolant to the round-off of t (the first point where
  /// it is < 0). Returns t_e, or none where it reached t_out without one; y() and yp() hold
  /// the state there. `event` is checked at the end of every internal step and at t_out: a
  /// sign change back and forth within one step goes unseen. After an event the caller
  /// restarts the integrator.
  std::optional<double> advance_to_event(double t_out, const EventFunction& event);
  /// Moves y() and yp() to IDA's interpolant at t, which must lie within the last internal
  /// step (after advance_to_event found an event: a time just before it); false, and
  /// nothing moved, where it does not.
  bool interpolate_at(double t);
  /// Restarts from a new consistent state (after a breakpoint), trying `initial_step` first.
  void restart(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp, double initial_step);

  [[nodiscard]] const Eigen::VectorXd& y() const;
  [[nodiscard]] const Eigen::VectorXd& yp() const;
  [[nodiscard]] IdaStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flexarm::integrator
