#pragma once
/// @file Exception types thrown at flexarm's boundaries (config, solver).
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

/// The integrator (or a consistent-initialisation solve) failed. Carries the simulated time.
class SolverError : public Error {
 public:
  SolverError(double t, const std::string& what) : Error(what), t_(t) {}
  [[nodiscard]] double time() const noexcept { return t_; }

 private:
  double t_;
};

}  // namespace flexarm
