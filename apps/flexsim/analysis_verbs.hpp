#pragma once
// flexsim's analysis verbs: `modes` (natural frequencies and shapes), `spectrum` (the
// closed loop's eigenvalues) and `reference` (the continuum's exact response). Each prints to
// stdout and returns the exit code; errors are thrown (flexarm::ConfigError: bad input, exit 2)
// for main to report.
#include <optional>
#include <string>
#include <vector>

#include "flexarm/config/scenario.hpp"

namespace flexsim {

/// load_scenario, then the config's notes on stderr (what it asks for that a run will not do,
/// a build expected to take long): every verb says them before its work starts.
[[nodiscard]] flexarm::config::Scenario load_config(const std::string& config, const std::vector<std::string>& sets);

struct ModesRequest {
  std::string config;
  std::vector<std::string> sets;
  std::string hub = "locked";  ///< locked | free
  int count = 10;
  bool exact = false;
  std::string format = "text";  ///< text | json
  std::optional<std::string> shapes;  ///< CSV path of the mode shapes
  int stations = 21;
  std::string method = "auto";  ///< auto | dense | lanczos
};
int modes(const ModesRequest& request);

struct SpectrumRequest {
  std::string config;
  std::vector<std::string> sets;
  std::optional<int> count;
  std::string format = "text";
  bool exact = false;      ///< the continuum closed loop's poles
  double frequency = 0.0;  ///< with exact: up to this |im| [rad/s] (0: the default)
};
int spectrum(const SpectrumRequest& request);

struct ReferenceRequest {
  std::string config;
  std::vector<std::string> sets;
  std::optional<std::string> output;  ///< default: <trace stem>_reference.csv
  double frequency = 0.0;             ///< poles up to this |im| [rad/s] (0: the default)
  bool quiet = false;
};
/// `flexsim reference`: the continuum closed loop's exact response as a trace with an error
/// estimate per column (written atomically; a solver failure is exit 3 with nothing written).
int reference(const ReferenceRequest& request);

}  // namespace flexsim
