#pragma once
// The verbs' answers as values, for a caller other than the command line (the Python module):
// the same computation, the same refusals (thrown: flexarm::ConfigError, SolverError) and the
// same JSON objects as `flexsim <verb> --format json` prints (keys: docs/cli.md).
#include <optional>
#include <string>
#include <vector>

#include "verb.hpp"

#include "flexarm/analysis/reference.hpp"
#include "flexarm/config/scenario.hpp"
#include "flexarm/models/model.hpp"

namespace flexsim {

/// What flexsim validate checks of `sc` but where its outputs go (a caller that writes no file
/// has none), as an object: "controller", "discretization", "coordinates", "t_end", "method"
/// (as run would pick it), "method_note", "rows", "trace_bytes", "memory_bytes",
/// "memory_limit", "derived" (one {"key", "value", "unit", "formula", "unused"} per quantity
/// the config derives), "sampling" ({"sample_period", "delay", "offset", "samples"} or null).
[[nodiscard]] Json validate_result(const flexarm::config::Scenario& sc);

/// flexsim equilibrium --format json.
[[nodiscard]] Json equilibrium_result(const ConfigInput& input);

/// What flexsim modes is asked.
struct ModesRequest {
  ConfigInput input;
  std::string hub = "locked";  ///< locked | free
  int count = 10;
  bool exact = false;
  std::string format = "text";        ///< text | json
  std::optional<std::string> shapes;  ///< CSV path of the mode shapes
  int stations = 21;
  std::string method = "auto";  ///< auto | dense | lanczos
};
/// flexsim modes --format json (the shapes written where r.shapes says).
[[nodiscard]] Json modes_result(const ModesRequest& r);

/// What flexsim spectrum is asked.
struct SpectrumRequest {
  ConfigInput input;
  std::optional<int> count;
  std::string format = "text";
  bool exact = false;          ///< the continuum closed loop's poles
  double frequency = 0.0;      ///< with exact: up to this |im| [rad/s] (0: the default)
  std::string sample_periods;  ///< --sample-periods: "T1,T2,…", "A:B" or "A:B:n" (empty: none)
};
/// flexsim spectrum --format json.
[[nodiscard]] Json spectrum_result(const SpectrumRequest& r);

/// flexsim reference's refusals of a config whose loop the continuum reference is not.
void check_reference_config(const flexarm::config::Scenario& sc);
/// The reference's figures, gathered row by row: per column its value at t_end and its largest
/// error estimate, overall and after 0.1 s (the sidecar's "summary").
struct ReferenceSummary {
  std::vector<double> last, worst, late;
  long rows = 0;
  /// Throws SolverError on a row that is not finite.
  void add(const flexarm::analysis::ReferenceTrace& so_far, const std::vector<double>& row);
  [[nodiscard]] Json json(const flexarm::analysis::ReferenceTrace& trace) const;
};
/// The continuum reference of `model` (poles up to `frequency`, 0: the default), each row to
/// `observe`; a failure of the series is a SolverError at the last row's time.
flexarm::analysis::ReferenceTrace continuum_reference(const flexarm::config::Scenario& sc,
                                                      const flexarm::models::BuiltModel& model, double frequency,
                                                      const flexarm::analysis::ReferenceRow& observe);

}  // namespace flexsim
