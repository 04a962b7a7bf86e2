#pragma once
// One task of a sweep run in this process: its metrics, its exit status and message as
// flexsim would give them for `flexsim run <base> --set …` (0, 2 refused, 3 failed, 1 internal),
// and the row of the results table it makes.
#include <optional>
#include <string>
#include <vector>

#include "sweep_file.hpp"

namespace flexsim::sweep {

struct TaskResult {
  int exit = 0;
  std::string message;                        ///< why it was refused or failed ("" when exit is 0)
  std::vector<std::optional<double>> values;  ///< one per metric but exit (none: undefined, or not reached)
  double seconds = 0.0;                       ///< the task's wall time
};

/// Runs `task`: a time run only where a time metric is asked (the run summary's figures, as
/// `flexsim run --format json` gives them), the spectrum only where a spectral one is.
[[nodiscard]] TaskResult run_task(const Sweep& sweep, const Task& task);

/// `text` as a CSV field: as it is, or quoted (quotes doubled) where it holds a comma, a quote
/// or a line break.
[[nodiscard]] std::string csv_field(const std::string& text);

/// The results' header: id, the swept keys, the metrics, message.
[[nodiscard]] std::string table_header(const Sweep& sweep);
/// The task's row (no line end): numbers in their shortest exact form, an undefined one empty,
/// the message quoted as CSV quotes.
[[nodiscard]] std::string table_row(const Sweep& sweep, const Task& task, const TaskResult& result);

}  // namespace flexsim::sweep
