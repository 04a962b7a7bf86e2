#include "flexarm/control/instrumented_law.hpp"

#include <algorithm>

#include "flexarm/error.hpp"

namespace flexarm::control {

InstrumentedLaw::InstrumentedLaw(const Controller& law, const std::vector<SensorChannel>& channels,
                                 const std::vector<ActuatorLimit>& limits)
    : law_(law)
{
  const std::vector<const SensorChannel*> channel = channels_for(channels, law.readings(), law.name());
  offset_.setZero(Eigen::Index(channel.size()));
  for (std::size_t j = 0; j < channel.size(); ++j) {
    if (!channel[j]) continue;
    if (channel[j]->sampled_only())
      throw ConfigError(channel[j]->location +
                        ": noise and quantization need a sampled law (controller.sample_period)");
    offset_[Eigen::Index(j)] = channel[j]->offset;
  }
  const std::vector<const ActuatorLimit*> limit = limits_for(limits, law.actuators(), law.name());
  limits_.resize(limit.size());
  for (std::size_t j = 0; j < limit.size(); ++j) {
    if (!limit[j]) continue;
    if (limit[j]->rate_limited())
      throw ConfigError(limit[j]->location + ".rate_limit: needs a sampled law (controller.sample_period)");
    limits_[j] = *limit[j];
    saturates_ = saturates_ || limit[j]->saturates();
  }
  m_.setZero(offset_.size());
}

void InstrumentedLaw::command(double t, const ConstVector& m, const ConstVector& x, Vector u) const
{
  m_ = m + offset_;
  law_.command(t, m_, x, u);
  for (Eigen::Index j = 0; j < u.size(); ++j) u[j] = limits_[std::size_t(j)].clamp(u[j]);
}

void InstrumentedLaw::state_rates(double t, const ConstVector& m, const ConstVector& x, Vector x_dot) const
{
  m_ = m + offset_;
  law_.state_rates(t, m_, x, x_dot);
}

void InstrumentedLaw::linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const
{
  m_ = m + offset_;
  law_.linearize(t, m_, x, lin);
  if (!saturates_) return;
  // A command held at its limit does not move with the readings or the states.
  auto& w = lin.work;
  w.u0.resize(lin.command_by_reading.rows());
  law_.command(t, m_, x, w.u0);
  for (Eigen::Index j = 0; j < w.u0.size(); ++j) {
    const ActuatorLimit& l = limits_[std::size_t(j)];
    if (w.u0[j] < l.min || w.u0[j] > l.max) {
      lin.command_by_reading.row(j).setZero();
      lin.command_by_state.row(j).setZero();
    }
  }
}

}  // namespace flexarm::control
