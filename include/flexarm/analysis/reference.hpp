#pragma once
/// @file The exact response of a scenario's continuum closed loop (`flexsim reference`) and its
/// exact closed-loop poles (`flexsim spectrum --exact`): the model's continuum closed loop
/// (BuiltModel::continuum, analysis/continuum.hpp) inverted as a residue series
/// (analysis/laplace_response.hpp).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "flexarm/analysis/laplace_response.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/simulation_options.hpp"

namespace flexarm::analysis {

struct ReferenceOptions {
  /// Poles with |im| up to this [rad/s] enter the series; those above half of it make the error
  /// estimate. 0: the default, just above the 48th oscillating pole of the FE closed loop on 64
  /// elements (or above its highest growing one). Otherwise (Ω/2, Ω] must hold a pole, and Ω
  /// must lie within what the FE guesses resolve (ConfigError).
  double frequency = 0.0;
  static constexpr std::size_t default_poles = 48;
  /// Where `frequency` came from, for messages (e.g. "--frequency").
  std::string frequency_source = "the reference frequency";
  /// FE elements whose closed-loop eigenvalues seed the pole search; 0: enough for `frequency`.
  int guess_elements = 0;
};

/// The continuum closed loop's poles below the frequency (upper half plane and real axis),
/// counted by the argument principle in a rectangle right of every FE eigenvalue below it and
/// left of them but for those that `left_out` counts (and `reason` explains).
struct ContinuumSearch {
  PoleSet poles;
  int left_out = 0;
  std::string reason;
};
/// Throws ConfigError when the model has no continuum counterpart or the frequency is out of
/// range, Error when the count is not explained.
[[nodiscard]] ContinuumSearch continuum_search(const models::BuiltModel& model, const ReferenceOptions& options);

struct ReferenceTrace {
  std::vector<std::string> header;   ///< t, the columns, then `<column>_error` for each
  std::vector<std::string> units;    ///< of the columns (without t)
  std::vector<std::string> skipped;  ///< trace columns without a continuum value (residuals, energies)
  PoleSet poles;
  int left_out = 0;  ///< FE eigenvalues left of the rectangle (ContinuumSearch)
  std::string left_out_reason;
  double abscissa = -1e300;  ///< the series' largest real part: > 0, the response grows
  std::size_t terms = 0;     ///< exponentials in the series
};
/// Receives each row as it is computed, with the trace so far (its header, units, poles and
/// terms are complete from the first row on: a writer can open its file then).
using ReferenceRow = std::function<void(const ReferenceTrace& so_far, const std::vector<double>& row)>;

/// The scenario's trace columns that have a continuum value, at t = kΔt (k = 0 … output_rows),
/// each with its error estimate; each row goes to `observe`, which may throw to stop. From rest or from the equilibrium
/// (options.start_at_equilibrium), with its disturbance pulses and prescribed motions. Before
/// the first row the series checks itself (docs/theory.md §12): every input's response starts
/// at 0 in the columns no input makes jump, and a stable loop settles to the FE model's static
/// state; a failed check throws SolverError, a misfit the rectangle's left edge explains is
/// counted in the error estimate.
ReferenceTrace reference(const models::BuiltModel& model, const SimulationOptions& simulation,
                         const ReferenceOptions& options, const ReferenceRow& observe);

}  // namespace flexarm::analysis
