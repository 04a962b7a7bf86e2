#pragma once
/// @file The one-screen summary of a run, accumulated row by row (no trace kept in memory).
#include <algorithm>
#include <cmath>
#include <limits>

#include "flexarm/integrator/ida_integrator.hpp"
#include "flexarm/trace/trace_row.hpp"

namespace flexarm::trace {

struct RunSummary {
  double desired_force = 0.0;         ///< f_d [N]
  double final_force = 0.0;           ///< f at the last row [N]
  double final_force_filtered = 0.0;  ///< contact_force_filtered at the last row [N]
  double overshoot = 0.0;             ///< (max f − f_d)/f_d, ≥ 0 [-]
  double settling_time = std::numeric_limits<double>::quiet_NaN();  ///< 2 % band; NaN: not settled [s]
  double peak_constraint_residual = 0.0;  ///< max |(Lθ − w_E − l_zφ_E)/L| [-]
  double peak_velocity_residual = 0.0;    ///< max |G v|/L [1/s]
  double peak_phi_tip = 0.0;              ///< max |φ(L)| [rad]
  double min_force = 0.0;                 ///< min f [N]; < 0: the bilateral contact pulled
  double first_pull_time = std::numeric_limits<double>::quiet_NaN();  ///< first row with f < 0 [s]
  double peak_lyapunov_increase = 0.0;    ///< max over rows of V(t_k) − min_{j<k} V(t_j) [J]
  double t_end = 0.0;
  long rows = 0;
  integrator::IdaStats stats;
  double wall_seconds = 0.0;
};

class SummaryAccumulator {
 public:
  explicit SummaryAccumulator(double desired_force) { s_.desired_force = desired_force; }

  void add(const TraceRow& r)
  {
    const double fd = s_.desired_force;
    s_.final_force = r.contact_force;
    s_.final_force_filtered = r.contact_force_filtered;
    max_force_ = std::max(max_force_, r.contact_force);
    // Settling time: start of the final streak of rows inside the 2 % band.
    if (std::abs(r.contact_force - fd) > 0.02 * std::abs(fd))
      settled_since_ = std::numeric_limits<double>::quiet_NaN();
    else if (std::isnan(settled_since_))
      settled_since_ = r.t;
    s_.peak_constraint_residual = std::max(s_.peak_constraint_residual, std::abs(r.constraint_residual));
    s_.peak_velocity_residual = std::max(s_.peak_velocity_residual, std::abs(r.velocity_residual));
    s_.peak_phi_tip = std::max(s_.peak_phi_tip, std::abs(r.phi_tip));
    s_.min_force = s_.rows == 0 ? r.contact_force : std::min(s_.min_force, r.contact_force);
    if (r.contact_force < 0.0 && std::isnan(s_.first_pull_time)) s_.first_pull_time = r.t;
    if (s_.rows > 0) s_.peak_lyapunov_increase = std::max(s_.peak_lyapunov_increase, r.lyapunov - min_v_);
    min_v_ = std::min(min_v_, r.lyapunov);
    s_.t_end = r.t;
    ++s_.rows;
  }

  [[nodiscard]] RunSummary finish(const integrator::IdaStats& stats, double wall_seconds) const
  {
    RunSummary s = s_;
    s.overshoot = s.desired_force != 0.0 ? std::max(0.0, (max_force_ - s.desired_force) / s.desired_force) : 0.0;
    s.settling_time = settled_since_;
    s.stats = stats;
    s.wall_seconds = wall_seconds;
    return s;
  }

 private:
  RunSummary s_;
  double max_force_ = -std::numeric_limits<double>::infinity();
  double min_v_ = std::numeric_limits<double>::infinity();
  double settled_since_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace flexarm::trace
