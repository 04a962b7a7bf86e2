#pragma once
/// @file Exception types thrown at flexarm's boundaries (config, solver).
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexarm {

/// Base of every error flexarm throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a config file, a --set override, or a parameter out of its physical range.
/// The message names the file, line, column and dotted key where they are known.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A computation that double precision cannot carry out on these inputs: a factorisation or
/// an eigensolver that fails, or a result that fails its own round-off check, because the
/// model's scales (masses, stiffnesses, damping, gains) lie too many orders of magnitude apart.
/// It is bad input, as a ConfigError (flexsim exits with code 2, nothing written); the range
/// checks of docs/config.md ("Numerical range") refuse most such inputs by key first.
class NumericalError : public ConfigError {
 public:
  /// `stage`: what failed, e.g. "the modal basis: the eigensolver … failed".
  explicit NumericalError(const std::string& stage)
      : ConfigError(stage + " (the model's scales lie beyond what double precision resolves; docs/config.md, "
                            "\"Numerical range\")")
  {
  }
};

/// The integrator (or a consistent-initialisation solve) failed. Carries the simulated time.
class SolverError : public Error {
 public:
  SolverError(double t, const std::string& what) : Error(what), t_(t) {}
  [[nodiscard]] double time() const noexcept { return t_; }

 private:
  double t_;
};

/// Writing an output failed (disk full, an I/O error, a closed pipe): the message names the
/// file and the operating system's reason. flexsim exits with code 3, as for SolverError.
class WriteError : public Error {
 public:
  using Error::Error;
};

/// `text` as it may appear in a message: control characters (below 0x20, and 0x7f) are
/// escaped (\n, \t, \x01, …; UTF-8 text passes), and text longer than `max` bytes is cut
/// there with "… (N bytes)" appended, so a message is one line of bounded length.
[[nodiscard]] inline std::string printable(const std::string& text, std::size_t max = 200)
{
  std::string out;
  const std::size_t n = text.size() < max ? text.size() : max;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += char(c);  // UTF-8 sequences pass (a cut may split the last one: harmless)
    }
  }
  if (n < text.size()) out += "… (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace flexarm
