#pragma once
/// @file What a build and a run will take (memory, set-up time, rows), estimated from a
/// model's size before anything is assembled or run, and the checks that refuse what this
/// machine cannot hold (docs/config.md, "The trace file and run limits").
#include <string>

#include <Eigen/Core>

#include "flexarm/models/model.hpp"
#include "flexarm/models/model_size.hpp"
#include "flexarm/simulation_options.hpp"

namespace flexarm {

/// The memory this process may use: physical memory, or a lower cgroup or ulimit limit [bytes].
[[nodiscard]] double memory_limit();

/// "4.41 GB": a byte count for messages.
[[nodiscard]] std::string format_bytes(double bytes);
/// "under a second", "about 40 s", "about 3 min", "about 2 h": an estimated duration for messages.
[[nodiscard]] std::string format_duration(double seconds);

/// A build or set-up expected to take longer than this is announced before it starts [s].
inline constexpr double announced_seconds = 5.0;

/// What building a model will take, estimated from its size before anything is assembled:
/// the FE assembly and static solve are linear in the coordinates; a modal arm's basis (the
/// lowest modes of its interior) costs shift-invert Lanczos, or a dense eigensolver where
/// most of the spectrum is asked for (coefficients measured on the shipped arms, docs/config.md).
struct BuildEstimate {
  double memory_bytes = 0.0;  ///< peak memory of the build [bytes]
  double seconds = 0.0;       ///< its CPU time on a machine like the one measured [s]
};
[[nodiscard]] BuildEstimate estimate_build(const models::ModelSize& size);
/// estimate_build, and throws ConfigError "<where>: building the model … needs about …" when
/// the build needs more memory than the process may use.
BuildEstimate check_build(const models::ModelSize& size, const std::string& where);

/// What a run will take, estimated from the model's size before anything runs.
struct RunEstimate {
  Method method = Method::ida;  ///< the method it will use
  Eigen::Index states = 0;      ///< unknowns the method advances (DAE size, or exact states)
  long rows = 0;                ///< trace rows (output_rows)
  double trace_bytes = 0.0;     ///< CSV size, at about 24 bytes a value [bytes]
  double memory_bytes = 0.0;    ///< peak memory of the run [bytes]
  double memory_limit = 0.0;    ///< the memory this process may use (machine, cgroup, ulimit) [bytes]
  /// The set-up before the first row: exact propagation's dense closed loop and matrix
  /// exponential, O(states³); IDA's is negligible [CPU s, on a machine like the one measured].
  double setup_seconds = 0.0;
};

/// Estimates the run of a model of `size` under `options`: exact propagation holds about a
/// dozen dense n×n matrices (n exact states) and sets them up in O(n³); IDA's iteration-matrix
/// factors were measured to grow like n_dofs² as well (coefficients measured on Morita's arm,
/// docs/config.md). The trace's columns are not known before the build: counted as the
/// widest shipped trace's (25).
[[nodiscard]] RunEstimate estimate_run(const models::ModelSize& size, const SimulationOptions& options);
/// The same for a built model (its own size and trace columns).
[[nodiscard]] RunEstimate estimate_run(const models::BuiltModel& model, const SimulationOptions& options);
/// The size of a built model, as its description would give it (elements and the modal
/// interior are not known from the system: 0).
[[nodiscard]] models::ModelSize size_of(const models::BuiltModel& model);

/// estimate_run, and throws ConfigError (with the estimate and the limit) when the run needs
/// more memory than the process may use.
RunEstimate check_resources(const models::ModelSize& size, const SimulationOptions& options);
RunEstimate check_resources(const models::BuiltModel& model, const SimulationOptions& options);

}  // namespace flexarm
