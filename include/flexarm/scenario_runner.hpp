#pragma once
/// @file Runs a built model: DAE → IDA → trace rows, and the run's summary.
#include <functional>
#include <string>
#include <vector>

#include "flexarm/models/model.hpp"
#include "flexarm/simulation_options.hpp"
#include "flexarm/trace/run_summary.hpp"

namespace flexarm {

/// Called with each output row: values in the order of trace::header(model.columns).
using RowSink = std::function<void(const std::vector<double>& row)>;

/// What a run will take, estimated from the model's size before anything runs.
struct RunEstimate {
  Method method = Method::ida;  ///< the method it will use
  Eigen::Index states = 0;      ///< unknowns the method advances (DAE size, or exact states)
  long rows = 0;                ///< trace rows (output_rows)
  double trace_bytes = 0.0;     ///< CSV size, at about 24 bytes a value [bytes]
  double memory_bytes = 0.0;    ///< peak memory of the run [bytes]
  double memory_limit = 0.0;    ///< the memory this process may use (machine, cgroup, ulimit) [bytes]
};

/// Estimates the run of `model` under `options`: exact propagation holds about a dozen dense
/// n×n matrices (n exact states); IDA's iteration-matrix factors were measured to grow like
/// n_dofs² as well (coefficients measured on Morita's arm, docs/config.md).
[[nodiscard]] RunEstimate estimate_run(const models::BuiltModel& model, const SimulationOptions& options);

/// estimate_run, and throws ConfigError (with the estimate and the limit) when the run needs
/// more memory than the process may use.
RunEstimate check_resources(const models::BuiltModel& model, const SimulationOptions& options);

/// Simulates `model` under `options`, handing every output row to `sink` as it is computed.
/// Throws SolverError on an integrator failure, on a row with a non-finite value, or when the
/// model's non-increasing column (BuiltModel::non_increasing) rises, with no disturbance
/// acting, by more than 100·rtol (1e-8 for the exact method) of its largest value so far or of
/// the static strain energy: a result that cannot be right. The rows before it have reached
/// the sink. Throws ConfigError when a disturbance names an actuator the model lacks.
trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink);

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

/// run_model with a field output as well. A non-finite field value is a SolverError too.
trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                            const FieldSink& field);

}  // namespace flexarm
