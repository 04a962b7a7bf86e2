#pragma once
/// @file The one-screen summary of a run, accumulated row by row (no trace kept in memory).
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "flexarm/dae/contact.hpp"
#include "flexarm/integrator/ida_integrator.hpp"

namespace flexarm::trace {

/// The models are linear: they take sin a ≈ a and cos a ≈ 1 for the hub rotation, the arm's
/// deflection angle and slope and its twist. The larger error, 1 − cos a ≈ a²/2, reaches 2 %
/// at a = 0.2 rad (11.5°): past that the summary says the run left the linear model's range
/// (docs/theory.md §13).
inline constexpr double linear_range_limit = 0.2;  // [rad]

/// How far a run went in one of the angles the linear model takes as small.
struct RangeMeasure {
  std::string name;    ///< "hub_rotation", "tip_deflection", "tip_slope" or "tip_twist"
  std::string column;  ///< the trace reading it is read from: theta, w_tip (over L), rotation_tip, phi_tip
  double peak = 0.0;   ///< max |reading| (w_tip/L for tip_deflection) over the rows [rad]
  /// The first row past linear_range_limit; NaN: none [s].
  double exceeded_from = std::numeric_limits<double>::quiet_NaN();
  [[nodiscard]] bool exceeded() const { return !(peak <= linear_range_limit); }
};

/// A unilateral contact's switches over a run (docs/trace.md).
struct ContactSummary {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  bool unilateral = false;
  long impacts = 0;                  ///< velocity jumps at a rigid surface (impact and capture events)
  long releases = 0;                 ///< openings
  long closes = 0;                   ///< closings without a jump (close events)
  long captures = 0;                 ///< of the impacts, those the capture velocity closed
  double first_release = nan;        ///< [s]
  double last_release = nan;         ///< [s]
  double max_impact_velocity = 0.0;  ///< the fastest approach at an impact [m/s]
  double max_penetration = 0.0;      ///< max −gap over the rows (a compliant surface's) [m]
  bool open_at_end = false;          ///< the contact is open at the last row
};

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
  double decay_from = nan, decay_to = nan;            ///< the fitted rows' first and last t [s]
  double peak_constraint_residual = 0.0;              ///< max |constraint_residual|
  double peak_velocity_residual = 0.0;                ///< max |velocity_residual|
  std::vector<std::pair<std::string, double>> peaks;  ///< max |column| of the model's summary columns
  double min_force = 0.0;                             ///< min f [N]; < 0: the bilateral contact pulled
  double max_force = 0.0;                             ///< max f [N]
  double first_pull_time = nan;                       ///< first row with f < 0 [s]
  bool has_lyapunov = false;                          ///< the trace has a `lyapunov` column
  double peak_lyapunov_increase = 0.0;                ///< max over rows of V(t_k) − min_{j<k} V(t_j) [J]
  bool lyapunov_watched = false;                      ///< the run stops where V rises (the model guarantees it cannot)
  /// The measures of the model's linear range it has the columns for (theta, w_tip with the
  /// arm's length, rotation_tip, phi_tip), in that order.
  std::vector<RangeMeasure> range;
  std::string controller;  ///< the name of the law that ran
  /// The law was the caller's own (run_model with a law), not the config's controller:
  /// gains_proven and spectral_abscissa then say nothing of it.
  bool own_law = false;
  bool gains_proven = true;  ///< BuiltModel::gains_proven
  /// The closed loop's spectral abscissa (max re λ) where the gains are unproven and the loop
  /// is linear with at most 600 states (a dense eigen-decomposition); else NaN [1/s].
  double spectral_abscissa = nan;
  double t_end = 0.0;
  long rows = 0;
  std::string method;         ///< "ida" or "exact"
  std::string method_reason;  ///< why that method
  integrator::IdaStats stats;
  double wall_seconds = 0.0;
  ContactSummary contact;
  /// A sampled law's: its period [s], delay [s] and the samples it took (period 0: continuous).
  struct Sampling {
    double period = 0.0, delay = 0.0;
    long samples = 0;
  } sampling;
};

class SummaryAccumulator {
 public:
  /// `columns`: the names of the values of each row (t first; the trace header, and columns
  /// only the summary reads may follow); `peak_columns`: columns whose peak |value| to
  /// report; `arm_length` L > 0: measure the linear range (RangeMeasure) from the columns of
  /// it that are present.
  SummaryAccumulator(const std::vector<std::string>& columns, double desired_force,
                     const std::vector<std::string>& peak_columns = {}, double arm_length = 0.0);

  void add(const std::vector<double>& row);
  /// A switch of a unilateral contact (the summary then reports ContactSummary).
  void add(const dae::ContactEvent& event);
  [[nodiscard]] RunSummary finish(const integrator::IdaStats& stats, double wall_seconds) const;

 private:
  static constexpr std::size_t none = std::size_t(-1);
  RunSummary s_;
  std::size_t t_ = 0, force_ = none, filtered_ = none, position_ = none, velocity_ = none, lyapunov_ = none,
              gap_ = none, contact_ = none;
  std::vector<std::size_t> peak_index_;
  std::vector<std::pair<std::size_t, double>> range_;  ///< column and divisor of each s_.range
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
