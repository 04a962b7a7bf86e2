#pragma once
/// @file The exact response of a scenario's continuum closed loop (`flexsim reference`) and its
/// exact closed-loop poles (`flexsim spectrum --exact`): the arm's Laplace-domain solution
/// (models/arm/continuum.hpp) inverted as a residue series (analysis/laplace_response.hpp).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "flexarm/analysis/laplace_response.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/simulation_options.hpp"

namespace flexarm {

struct ReferenceOptions {
  /// Poles with |im| up to this [rad/s] enter the series; those above half of it make the error
  /// estimate. 0: the default, just above the 48th oscillating pole of the FE closed loop on 64 elements.
  double frequency = 0.0;
  static constexpr std::size_t default_poles = 48;
  /// FE elements whose closed-loop eigenvalues seed the pole search; 0: enough for `frequency`.
  int guess_elements = 0;
};

/// The continuum closed loop's poles below `frequency` (upper half plane and real axis), counted
/// by the argument principle. Throws ConfigError when the model has no continuum counterpart.
[[nodiscard]] analysis::PoleSet continuum_poles(const models::BuiltModel& model, const ReferenceOptions& options);

struct ReferenceTrace {
  std::vector<std::string> header;   ///< t, the columns, then `<column>_error` for each
  std::vector<std::string> units;    ///< of the columns (without t)
  std::vector<std::string> skipped;  ///< trace columns without a continuum value (residuals, energies)
  analysis::PoleSet poles;
  std::size_t terms = 0;  ///< exponentials in the series
};
/// Receives each row as it is computed, with the trace so far (its header, units, poles and
/// terms are complete from the first row on: a writer can open its file then).
using ReferenceRow = std::function<void(const ReferenceTrace& so_far, const std::vector<double>& row)>;

/// The scenario's trace columns that have a continuum value, at t = kΔt (k = 0 … output_rows),
/// each with its error estimate; each row goes to `observe`, which may throw to stop. From rest or from the equilibrium
/// (options.start_at_equilibrium), with its disturbance pulses and prescribed motions.
ReferenceTrace reference(const models::BuiltModel& model, const SimulationOptions& simulation,
                         const ReferenceOptions& options, const ReferenceRow& observe);

}  // namespace flexarm
