#pragma once
// A sampled law's clock in simulate()'s time loop (internal to src/): its samples, the
// commands on their way, and what the law reads and commands, bound by name.
#include <cmath>
#include <deque>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "flexarm/error.hpp"
#include "flexarm/simulate.hpp"
#include "stepper.hpp"

namespace flexarm::stepping {

/// A sampled law's clock: its samples, the commands on their way (a delay), and what the law
/// reads and commands, bound to the system's readings and actuators by name.
class SampleClock {
 public:
  SampleClock(const dae::ClosedLoopDae& dae, const SampledControl& control, const SimulationOptions& options)
      : law_(control.law),
        hold_(control.hold),
        period_(control.law.sample_period()),
        delay_(options.sampling.delay),
        offset_(options.sampling.offset),
        noise_(options.sensors.seed)
  {
    if (!(period_ > 0.0) || !std::isfinite(period_))
      throw ConfigError(formatted("the sampled law %s has sample period %g s; it must be positive and finite",
                                  law_.name().c_str(), period_));
    if (!(delay_ >= 0.0) || !(offset_ >= 0.0) || !std::isfinite(delay_) || !std::isfinite(offset_))
      throw ConfigError("controller.delay and controller.sample_offset must be finite and >= 0");
    const dae::MechanicalSystem& system = dae.system();
    const std::vector<std::string> readings = law_.readings(), commanded = law_.actuators();
    if (commanded != hold_.actuators())
      throw Error("simulate: the sampled law's actuators are not those of the hold the DAE is built on");
    for (const auto& name : readings) {
      const Eigen::Index k = system.find_reading(name);
      if (k < 0) {
        try {
          (void)system.reading(name);  // throws, listing the readings the model declares
        } catch (const ConfigError& e) {
          throw ConfigError("the sampled law " + law_.name() + " reads '" + name + "': " + e.what());
        }
      }
      readings_.push_back(k);
    }
    commands_ = dae.bound_actuators();
    channels_ = control::channels_for(options.sensors.channels, readings, law_.name());
    limits_ = control::limits_for(options.actuator_limits, commanded, law_.name());
    m_.setZero(Eigen::Index(readings.size()));
    u_.setZero(Eigen::Index(commanded.size()));
    x_.setZero(law_.n_states());
    law_.initial_states(x_);
    held_by_actuator_.setZero(system.n_actuators());
    spread(hold_.held());
  }

  /// The next sample or arrival after `a` (beyond `tolerance`), or +inf.
  [[nodiscard]] double next_after(double a, double tolerance) const
  {
    double next = std::numeric_limits<double>::infinity();
    const double sample = law_sample(next_sample_);
    if (sample > a + tolerance) next = sample;
    if (!pending_.empty() && pending_.front().first > a + tolerance) next = std::min(next, pending_.front().first);
    return next;
  }
  /// At `t`: the samples due (reading (y, ẏ), the state at t with the input held before)
  /// and their commands sent; a command is due where its arrival lies within `tolerance`.
  void sample(double t, double tolerance, const dae::ClosedLoopDae& dae, const stepping::Stepper& state)
  {
    while (law_sample(next_sample_) <= t + tolerance) {
      const double t_k = law_sample(next_sample_++);
      state.read(dae, readings_, m_);
      for (std::size_t j = 0; j < readings_.size(); ++j)
        if (channels_[j])
          m_[Eigen::Index(j)] =
              channels_[j]->read(m_[Eigen::Index(j)], channels_[j]->noise_sd > 0.0 ? noise_.next() : 0.0);
      law_.command(t_k, m_, x_, u_);
      if (!u_.allFinite() || !x_.allFinite())
        throw SolverError(t_k, formatted("the sampled law %s gave a command or state that is not finite at t = %.9g s",
                                         law_.name().c_str(), t_k));
      pending_.emplace_back(t_k + delay_, u_);
      ++samples_;
    }
  }
  /// At `t`: the commands that arrive there go to the hold (through the actuators' limits).
  /// True where the value held changed.
  bool arrive(double t, double tolerance)
  {
    bool changed = false;
    while (!pending_.empty() && pending_.front().first <= t + tolerance) {
      Eigen::VectorXd u = std::move(pending_.front().second);
      pending_.pop_front();
      const Eigen::VectorXd& before = hold_.held();
      for (Eigen::Index j = 0; j < u.size(); ++j)
        if (limits_[std::size_t(j)]) u[j] = limits_[std::size_t(j)]->next(u[j], before[j], period_);
      changed = changed || u != before;
      hold_.hold(u);
    }
    if (changed) spread(hold_.held());
    return changed;
  }
  /// The value held, one entry per system actuator.
  [[nodiscard]] const Eigen::VectorXd& held_by_actuator() const { return held_by_actuator_; }
  [[nodiscard]] long samples() const { return samples_; }

 private:
  [[nodiscard]] double law_sample(long k) const { return offset_ + double(k) * period_; }
  void spread(const Eigen::VectorXd& u)
  {
    held_by_actuator_.setZero();
    for (std::size_t j = 0; j < commands_.size(); ++j) held_by_actuator_[commands_[j]] = u[Eigen::Index(j)];
  }

  const control::SampledController& law_;
  control::HeldCommand& hold_;
  double period_, delay_, offset_;
  control::NormalSequence noise_;
  std::vector<Eigen::Index> readings_, commands_;
  std::vector<const control::SensorChannel*> channels_;
  std::vector<const control::ActuatorLimit*> limits_;
  Eigen::VectorXd m_, u_, x_, held_by_actuator_;
  std::deque<std::pair<double, Eigen::VectorXd>> pending_;  ///< (arrival, command), in time order
  long next_sample_ = 0, samples_ = 0;
};

}  // namespace flexarm::stepping
