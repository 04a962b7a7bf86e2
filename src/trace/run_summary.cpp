#include "flexarm/trace/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "flexarm/error.hpp"

namespace flexarm::trace {

SummaryAccumulator::SummaryAccumulator(const std::vector<std::string>& columns, double desired_force,
                                       const std::vector<std::string>& peak_columns, double arm_length)
{
  s_.desired_force = desired_force;
  auto find = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? none : std::size_t(it - columns.begin());
  };
  t_ = find("t");
  if (t_ == none) throw Error("SummaryAccumulator: the trace has no column t");
  force_ = find("contact_force");
  filtered_ = find("contact_force_filtered");
  position_ = find("constraint_residual");
  velocity_ = find("velocity_residual");
  lyapunov_ = find("lyapunov");
  gap_ = find("gap");
  contact_ = find("contact");
  s_.contact.unilateral = gap_ != none && contact_ != none;
  s_.has_lyapunov = lyapunov_ != none;
  for (const auto& name : peak_columns) {
    const std::size_t i = find(name);
    if (i == none) throw Error("SummaryAccumulator: no column " + name + " to report the peak of");
    peak_index_.push_back(i);
    s_.peaks.emplace_back(name, 0.0);
  }
  if (arm_length > 0.0)
    for (const auto& [name, column, divisor] :
         {std::tuple{"hub_rotation", "theta", 1.0}, std::tuple{"tip_deflection", "w_tip", arm_length},
          std::tuple{"tip_slope", "rotation_tip", 1.0}, std::tuple{"tip_twist", "phi_tip", 1.0}}) {
      const std::size_t i = find(column);
      if (i == none) continue;
      range_.emplace_back(i, divisor);
      s_.range.push_back({name, column});
    }
}

void SummaryAccumulator::add(const std::vector<double>& row)
{
  const double t = row[t_];
  if (force_ != none) {
    const double f = row[force_], fd = s_.desired_force;
    s_.final_force = f;
    max_force_ = std::max(max_force_, f);
    // Settling time: start of the final streak of rows inside the 2 % band.
    if (!(std::abs(f - fd) <= 0.02 * std::abs(fd))) settled_since_ = std::numeric_limits<double>::quiet_NaN();
    else if (std::isnan(settled_since_)) settled_since_ = t;
    s_.min_force = s_.rows == 0 ? f : std::min(s_.min_force, f);
    if (f < 0.0 && std::isnan(s_.first_pull_time)) s_.first_pull_time = t;
  }
  if (filtered_ != none) s_.final_force_filtered = row[filtered_];
  if (force_ != none && s_.desired_force != 0.0 && !std::isnan(s_.desired_force)) {
    const double fd = s_.desired_force, e = std::abs(row[filtered_ != none ? filtered_ : force_] - fd) / std::abs(fd);
    last_error_ = e;
    if (std::isnan(fit_.t0) && e < 0.1) fit_.t0 = t;
    if (!std::isnan(fit_.t0) && e < 0.1 && e >= 1e-3) {
      const double x = t - fit_.t0, y = std::log(e);
      fit_.n += 1;
      fit_.st += x;
      fit_.stt += x * x;
      fit_.sy += y;
      fit_.sty += x * y;
      fit_.last = t;
    }
  }
  if (position_ != none) s_.peak_constraint_residual = std::max(s_.peak_constraint_residual, std::abs(row[position_]));
  if (velocity_ != none) s_.peak_velocity_residual = std::max(s_.peak_velocity_residual, std::abs(row[velocity_]));
  for (std::size_t k = 0; k < peak_index_.size(); ++k)
    s_.peaks[k].second = std::max(s_.peaks[k].second, std::abs(row[peak_index_[k]]));
  for (std::size_t k = 0; k < range_.size(); ++k) {
    RangeMeasure& m = s_.range[k];
    const double a = std::abs(row[range_[k].first]) / range_[k].second;
    m.peak = std::max(m.peak, a);
    if (m.exceeded() && std::isnan(m.exceeded_from)) m.exceeded_from = t;
  }
  if (lyapunov_ != none) {
    const double v = row[lyapunov_];
    if (s_.rows > 0) s_.peak_lyapunov_increase = std::max(s_.peak_lyapunov_increase, v - min_v_);
    min_v_ = std::min(min_v_, v);
  }
  if (gap_ != none) s_.contact.max_penetration = std::max(s_.contact.max_penetration, -row[gap_]);
  if (contact_ != none) s_.contact.open_at_end = row[contact_] == 0.0;
  s_.t_end = t;
  ++s_.rows;
}

void SummaryAccumulator::add(const dae::ContactEvent& event)
{
  ContactSummary& c = s_.contact;
  c.unilateral = true;
  switch (event.kind) {
    case dae::ContactEventKind::capture: ++c.captures; [[fallthrough]];
    case dae::ContactEventKind::impact:
      ++c.impacts;
      c.max_impact_velocity = std::max(c.max_impact_velocity, event.velocity_before);
      break;
    case dae::ContactEventKind::release:
      ++c.releases;
      if (std::isnan(c.first_release)) c.first_release = event.t;
      c.last_release = event.t;
      break;
    case dae::ContactEventKind::close: ++c.closes; break;
  }
}

RunSummary SummaryAccumulator::finish(const integrator::IdaStats& stats, double wall_seconds) const
{
  RunSummary s = s_;
  const double fd = s.desired_force;
  // Beyond f_d in the direction it lies from 0 (a pull, f_d < 0, overshoots below it).
  const double beyond = fd > 0.0 ? max_force_ - fd : fd - s.min_force;
  s.overshoot = force_ != none && fd != 0.0 && !std::isnan(fd) && s.rows > 0 ? std::max(0.0, beyond / std::abs(fd))
                                                                             : 0.0;
  if (force_ != none && s.rows > 0) s.max_force = max_force_;
  s.settling_time = settled_since_;
  const Fit& f = fit_;
  const double denominator = f.n * f.stt - f.st * f.st;
  if (f.n >= 5 && last_error_ < 1e-3 && denominator > 0.0) {
    s.decay_rate = -(f.n * f.sty - f.st * f.sy) / denominator;
    s.decay_from = f.t0;
    s.decay_to = f.last;
  }
  s.stats = stats;
  s.wall_seconds = wall_seconds;
  return s;
}

}  // namespace flexarm::trace
