#pragma once
/// @file The time loop: breakpoints, consistent restarts, output at t = kΔt.
#include <functional>
#include <string>

#include <Eigen/Core>

#include "flexarm/control/held_command.hpp"
#include "flexarm/control/sampled_controller.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/simulation_options.hpp"
#include "flexarm/trace/columns.hpp"

namespace flexarm {

struct SimulationResult {
  Method method = Method::ida;  ///< the method used (never automatic)
  std::string method_reason;    ///< why, for the summary
  integrator::IdaStats stats;
  double t_reached = 0.0;  ///< [s]
  long rows = 0;
  long events = 0;   ///< switches of a unilateral contact
  long samples = 0;  ///< a sampled law's samples
};

/// A sampled law in the loop: the DAE is built on `hold` (its actuators the law's), and the
/// time loop calls `law` at its samples (SimulationOptions::sampling's delay and offset, the
/// law's own period), through options.sensors, its commands through options.actuator_limits.
struct SampledControl {
  const control::SampledController& law;
  control::HeldCommand& hold;
};

/// Called with each switch of a unilateral contact as it happens (before the rows after it).
using EventObserver = std::function<void(const dae::ContactEvent& event)>;

/// Called at t = 0 and at every output time with the state there.
using Observer = std::function<void(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp)>;
/// Called at t = 0 and at every output time with the row (t, columns) there.
using RowObserver = std::function<void(const std::vector<double>& row)>;

/// Whether `solver.method: exact` can run `controller`: it declares itself linear and has no
/// internal states, so the closed loop is LTI between breakpoints.
[[nodiscard]] inline bool propagates_exactly(const control::Controller& controller)
{
  return controller.is_linear() && controller.n_states() == 0;
}

/// Whether every prescribed motion of `system` has a linear generator (dae::Exosystem: cosine
/// ramps, sines, ramps, holds do; a spline table does not), so exact propagation carries it.
[[nodiscard]] bool motions_propagate_exactly(const dae::MechanicalSystem& system);

/// The method a run of `controller` on `system` uses under `requested`, and why (in
/// `reason`): exact where the controller propagates exactly and every prescribed motion has
/// a linear generator.
[[nodiscard]] Method resolve_method(Method requested, const control::Controller& controller,
                                    const dae::MechanicalSystem& system, std::string& reason);
/// The same for a run whose contact follows `contact`: a unilateral contact with a prescribed
/// motion runs on IDA (its switches are found on the loop's modes, and a driven loop has none).
[[nodiscard]] Method resolve_method(Method requested, const control::Controller& controller,
                                    const dae::MechanicalSystem& system, const dae::ContactLaw& contact,
                                    std::string& reason);

/// The most round-off (analysis::roundoff_drift over t_end) that exact
/// propagation is allowed: above it, `auto` runs IDA instead and `exact` is refused.
inline constexpr double exact_drift_limit = 1e-7;

/// roundoff_drift over t_end of the exact propagator of `system` under `controller` with the
/// output `filter` (it builds the propagator: O(n³) in the exact states).
[[nodiscard]] double exact_roundoff_drift(const dae::MechanicalSystem& system, const control::Controller& controller,
                                          const dae::OutputFilter& filter, double t_end);

/// Integrates `dae` from a consistent state at t = 0 (at rest, or at the closed-loop
/// equilibrium) to t_end. Each pulse of the disturbance drives the actuator it names (a name
/// the system lacks throws ConfigError before anything runs). The disturbance's
/// jumps are stop times: at each one the integrator stops, the algebraic variables are
/// re-solved with the new input, and IDA restarts. Rows are at t = kΔt exactly (`observe`
/// gets that product, never a sum), k = 0 … output_rows − 1; a row within time_tolerance of a
/// breakpoint or of t_end reports the state there (a breakpoint's left limit) with its time kΔt. Throws SolverError (with the time reached) when IDA fails; every row
/// before the failure has been passed to `observe`.
SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options, const Observer& observe);

/// The same, handing `observe` the trace row of `columns` at each output time instead of the
/// state. The exact method then evaluates the columns on its own state (trace::LinearRows)
/// and never forms (y, ẏ): a row costs O(n) per affine column, not O(n·n_dofs).
SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe);

/// The same with a unilateral contact (dae.contact_law()): rows as above, and each switch of
/// the contact to `on_event` as it happens. The run starts open where options.initial_gap or
/// approach_velocity says so (dae::ContactSwitch::open_start), else closed; a closed start
/// whose force would pull opens at once. Between switches the loop is that of one mode;
/// each switch is located on the solution (IDA: its interpolant; exact: the loop's modes,
/// analysis::CrossingSearch) and the state there switched (dae::ContactSwitch). Throws
/// SolverError after more than options.max_events switches, and where a row finds the force
/// negative or a rigid surface penetrated beyond round-off; every row and event before has
/// been passed on.
SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe,
                          const EventObserver& on_event);

/// The same under a sampled law (`sampled`; dae is built on sampled.hold). Samples are at
/// t_k = offset + kT < t_end; each reads the law's readings at t_k with the input held from
/// before (the left limit: a reading that depends on the input sees the command held until
/// then), through options.sensors, and the command u_k it returns is applied at t_k + delay
/// through options.actuator_limits and held until the next arrives; before the first, the
/// hold keeps the value it was built with. Samples and arrivals are breakpoints like the
/// disturbance's: the integrator restarts at each, and the exact method propagates the loop of
/// the held input between them, the law being any function at all. A row at a sample time
/// reports the state there before the sample's command (its left limit), except at t = 0,
/// which follows the first sample's command where it arrives at once.
SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe,
                          const EventObserver& on_event, const SampledControl& sampled);

}  // namespace flexarm
