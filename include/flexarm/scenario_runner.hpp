#pragma once
/// @file Runs a built model: DAE → IDA → trace rows, and the run's summary.
#include <functional>
#include <string>
#include <vector>

#include "flexarm/control/sampled_controller.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/resource_estimate.hpp"
#include "flexarm/simulate.hpp"
#include "flexarm/simulation_options.hpp"
#include "flexarm/trace/run_summary.hpp"

namespace flexarm {

/// Called with each output row: values in the order of trace::header(model.columns).
using RowSink = std::function<void(const std::vector<double>& row)>;

/// Simulates `model` under `options`, handing every output row to `sink` as it is computed.
/// Throws SolverError on an integrator failure, on a row with a non-finite value, or when the
/// model's non-increasing column (BuiltModel::non_increasing) rises, with no disturbance
/// acting, by more than 100·rtol (1e-8 for the exact method) of its largest value so far or of
/// the static strain energy: a result that cannot be right. The rows before it have reached
/// the sink. Throws ConfigError when a disturbance names an actuator the model lacks.
trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink);

/// run_model under a sampled law of the caller's own in place of the model's controller (at
/// its own period; options.sampling's delay and offset, sensors and actuator limits apply).
trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                            const control::SampledController& law);

/// A run's field output (output.field): the model's field quantities at stations along the
/// arm, evaluated with the trace's columns, every `stride`-th trace row.
struct FieldSink {
  std::vector<double> stations;  ///< x [m], each in [0, model.field_length]
  long stride = 1;
  /// Called once per station at each field time with (t, x, one value per field quantity).
  RowSink sink;
};

/// The stations `count` (≥ 2, equally spaced from 0 to the arm's length) or `given`
/// (checked to lie on the arm) describe; throws ConfigError "<where>: …" for a model with no
/// field output or a station off the arm.
[[nodiscard]] std::vector<double> field_stations(const models::BuiltModel& model, int count,
                                                 const std::vector<double>& given, const std::string& where);

/// The trace row (t, then model.columns) at the closed loop's static state under the
/// disturbance acting at t: where `run` starts with initial.state: equilibrium, and where a
/// stable loop settles.
[[nodiscard]] std::vector<double> static_row(const models::BuiltModel& model, const SimulationOptions& simulation,
                                             double t);

/// run_model with a field output as well. A non-finite field value is a SolverError too.
/// With a unilateral contact (options.contact), each switch goes to `on_event` as it happens
/// and into the summary; the model's non-increasing column is not watched (its identity is
/// the closed contact's).
trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                            const FieldSink& field, const EventObserver& on_event = {});

/// The same under a sampled law of the caller's own (as the overload without a field output).
/// From initial.state: equilibrium its hold starts at the model's static command, as the
/// model's own sampled law's does. A trajectory of the desired force is refused (ConfigError):
/// it is the config's controller that tracks it.
trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                            const FieldSink& field, const EventObserver& on_event,
                            const control::SampledController& law);

/// Refuses (ConfigError, at the key) what the control hardware of `options` asks of `model`'s
/// controller that would change nothing or cannot be: a sensor on a reading the law does not
/// read, a limit on an actuator it does not command; `solver.method: exact` with a
/// saturating continuous law or one tracking a trajectory (named at `method_location`, e.g.
/// "file:line:column: solver.method"). run_model makes the same checks as it starts.
void check_control_hardware(const models::BuiltModel& model, const SimulationOptions& options,
                            const std::string& method_location = "solver.method");

/// A unilateral contact's trace columns after the model's: `gap` [m] (−G_c q: > 0 away from
/// the surface, < 0 a penetration) and `contact` (1 closed, 0 open). Nothing for a bilateral one.
void add_contact_columns(models::BuiltModel& model, const dae::ContactLaw& contact);

}  // namespace flexarm
