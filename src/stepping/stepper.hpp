#pragma once
// How simulate() moves the closed loop from row to row, one implementation per method
// (internal to src/: ida_stepper.cpp, exact_stepper.cpp).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/dae/contact.hpp"
#include "flexarm/error.hpp"
#include "flexarm/simulation_options.hpp"
#include "flexarm/trace/columns.hpp"

namespace flexarm::stepping {

/// How a method moves the closed loop: a start, a new interval (the input jumped), and an
/// advance to a later time within the interval, after which y and yp hold the state there
/// and row() the trace row of the columns it was given.
struct Stepper {
  virtual ~Stepper() = default;
  virtual void begin_interval(double a, double b) = 0;
  /// `whole_row_interval`: from one output time kΔt to the next, (k+1)Δt. Returns true where
  /// it stopped at a switch of a unilateral contact (at a time <= t) instead of reaching t.
  virtual bool advance_to(double t, bool whole_row_interval) = 0;
  /// A sampled law's new command `u` (one per system actuator) is held from t on; the DAE's
  /// control::HeldCommand already holds it. After it, y and yp are the state at t with it.
  virtual void hold(double t, const Eigen::VectorXd& u) = 0;
  /// The system's readings `readings` (indices into system().readings) now, into m.
  virtual void read(const dae::ClosedLoopDae& dae, const std::vector<Eigen::Index>& readings, Eigen::VectorXd& m) const
  {
    for (std::size_t j = 0; j < readings.size(); ++j) m[Eigen::Index(j)] = dae.read(readings[j], y(), yp());
  }
  /// At the switch advance_to stopped at: the contact's new mode and state (dae::ContactSwitch),
  /// its events appended to `events`.
  virtual void switch_contact(std::vector<dae::ContactEvent>& events) { (void)events; }
  /// The switches the start made (a closed start whose force pulls opens at t = 0).
  std::vector<dae::ContactEvent> initial_events;
  /// The contact's gap [m] and force [N] now.
  virtual void contact_values(double& gap, double& force) const = 0;
  virtual const Eigen::VectorXd& y() const = 0;
  virtual const Eigen::VectorXd& yp() const = 0;
  virtual void row(const dae::ClosedLoopDae& dae, const std::vector<trace::Column>& columns, double t,
                   std::vector<double>& out) const
  {
    trace::evaluate(columns, dae, t, y(), yp(), out);
  }
  [[nodiscard]] virtual integrator::IdaStats stats() const { return {}; }
};

/// Whether a run starts with the contact open (an initial gap or approach velocity).
inline bool starts_open(const SimulationOptions& options)
{
  return options.contact.unilateral && (options.initial_gap != 0.0 || options.approach_velocity != 0.0);
}

/// Exact propagation is not available for this run (a reason for `auto` to run IDA).
struct ExactUnavailable : Error {
  using Error::Error;
};

/// IDA on `dae` from its consistent start (rest, the equilibrium, or open: options.initial_gap).
[[nodiscard]] std::unique_ptr<Stepper> ida_stepper(dae::ClosedLoopDae& dae, const SimulationOptions& options);

/// Exact propagation of `closed` (analysis::linearize of dae's system, controller and filter)
/// and, for a unilateral contact, of its open loop; the rows of `columns` (null: none) from its
/// own state. Throws ExactUnavailable where a mode cannot be propagated or searched for switches.
/// `held` (null: a continuous law): a sampled run's command held at the start, per system
/// actuator; `closed` and dae are then the loop of the control::HeldCommand holding it.
[[nodiscard]] std::unique_ptr<Stepper> exact_stepper(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                                                     const std::vector<trace::Column>* columns,
                                                     analysis::LtiClosedLoop&& closed,
                                                     const Eigen::VectorXd* held = nullptr);

}  // namespace flexarm::stepping
