#pragma once
/// @file The one-screen summary of a run, accumulated row by row (no trace kept in memory).
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "flexarm/integrator/ida_integrator.hpp"

namespace flexarm::trace {

/// Columns are found by name in the trace header; a summary field whose column the model
/// does not have stays NaN (or 0 for the peaks).
struct RunSummary {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double desired_force = 0.0;         ///< f_d [N]
  double final_force = nan;           ///< contact_force at the last row [N]
  double final_force_filtered = nan;  ///< contact_force_filtered at the last row [N]
  double overshoot = 0.0;             ///< (max f − f_d)/f_d, ≥ 0 [-]
  double settling_time = nan;         ///< 2 % band; NaN: not settled [s]
  /// σ of |f − f_d| ≈ C e^{−σt}: least-squares slope of ln|f − f_d| (the low-passed force if
  /// the trace has it) over the rows where the error lies between 10 % and 0.1 % of |f_d|,
  /// after it first fell below 10 %. NaN unless the last row's error is below 0.1 % (an error
  /// that settles at an offset has no decay rate) and at least 5 rows were fitted [1/s].
  double decay_rate = nan;
  double decay_from = nan, decay_to = nan;  ///< the fitted rows' first and last t [s]
  double peak_constraint_residual = 0.0;  ///< max |constraint_residual|
  double peak_velocity_residual = 0.0;    ///< max |velocity_residual|
  std::vector<std::pair<std::string, double>> peaks;  ///< max |column| of the model's summary columns
  double min_force = 0.0;                 ///< min f [N]; < 0: the bilateral contact pulled
  double max_force = 0.0;                 ///< max f [N]
  double first_pull_time = nan;           ///< first row with f < 0 [s]
  bool has_lyapunov = false;              ///< the trace has a `lyapunov` column
  double peak_lyapunov_increase = 0.0;    ///< max over rows of V(t_k) − min_{j<k} V(t_j) [J]
  double t_end = 0.0;
  long rows = 0;
  std::string method;         ///< "ida" or "exact"
  std::string method_reason;  ///< why that method
  integrator::IdaStats stats;
  double wall_seconds = 0.0;
};

class SummaryAccumulator {
 public:
  /// `columns`: the trace header (t first); `peak_columns`: columns whose peak |value| to report.
  SummaryAccumulator(const std::vector<std::string>& columns, double desired_force,
                     const std::vector<std::string>& peak_columns = {});

  void add(const std::vector<double>& row);
  [[nodiscard]] RunSummary finish(const integrator::IdaStats& stats, double wall_seconds) const;

 private:
  static constexpr std::size_t none = std::size_t(-1);
  RunSummary s_;
  std::size_t t_ = 0, force_ = none, filtered_ = none, position_ = none, velocity_ = none, lyapunov_ = none;
  std::vector<std::size_t> peak_index_;
  double max_force_ = -std::numeric_limits<double>::infinity();
  double min_v_ = std::numeric_limits<double>::infinity();
  double settled_since_ = std::numeric_limits<double>::quiet_NaN();
  struct Fit {  ///< running sums of the decay fit, t shifted by t0 for conditioning
    double t0 = std::numeric_limits<double>::quiet_NaN(), last = 0.0;
    double n = 0, st = 0, stt = 0, sy = 0, sty = 0;
  } fit_;
  double last_error_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace flexarm::trace
