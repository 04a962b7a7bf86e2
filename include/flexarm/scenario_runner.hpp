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

/// Simulates `model` under `options`, handing every output row to `sink` as it is computed.
/// Throws SolverError on an integrator failure (rows so far have reached the sink), and
/// ConfigError when a disturbance names an actuator the model lacks.
trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink);

}  // namespace flexarm
