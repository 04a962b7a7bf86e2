#pragma once
// flexsim's analysis verbs: `modes` (natural frequencies and shapes) and `spectrum` (the
// closed loop's eigenvalues). Each prints to stdout and returns the exit code; errors are
// thrown (flexarm::ConfigError: bad input, exit 2) for main to report.
#include <optional>
#include <string>
#include <vector>

namespace flexsim {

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
};
int spectrum(const SpectrumRequest& request);

}  // namespace flexsim
