#pragma once
/// @file A continuous law behind its sensors' offsets and its actuators' saturations.
#include <string>
#include <vector>

#include "flexarm/control/actuator_limit.hpp"
#include "flexarm/control/controller.hpp"
#include "flexarm/control/sensor_channel.hpp"

namespace flexarm::control {

/// u = clamp(c(t, m + offset, x)) and ẋ = g(t, m + offset, x): what `law` does through sensors
/// with offsets (sensors.<reading>.offset) into actuators with ranges (actuators.<name>.limit).
/// A saturation makes the law nonlinear (IDA integrates it, through its kink); offsets alone
/// keep a linear law linear. Noise, quantisation and rate limits need a sampled law
/// (control::SampledController) and are refused here.
class InstrumentedLaw final : public Controller {
 public:
  /// `law` must outlive this. Throws ConfigError for a channel on a reading the law does not
  /// read, or a limit on an actuator it does not command (they would change nothing).
  InstrumentedLaw(const Controller& law, const std::vector<SensorChannel>& channels,
                  const std::vector<ActuatorLimit>& limits);

  [[nodiscard]] std::vector<std::string> readings() const override { return law_.readings(); }
  [[nodiscard]] std::vector<std::string> actuators() const override { return law_.actuators(); }
  [[nodiscard]] int n_states() const override { return law_.n_states(); }
  void initial_states(Vector x) const override { law_.initial_states(x); }
  void command(double t, const ConstVector& m, const ConstVector& x, Vector u) const override;
  void state_rates(double t, const ConstVector& m, const ConstVector& x, Vector x_dot) const override;
  void linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const override;
  [[nodiscard]] bool is_linear() const override { return law_.is_linear() && !saturates_; }
  [[nodiscard]] std::string name() const override { return law_.name() + (saturates_ ? " saturated" : ""); }

 private:
  const Controller& law_;
  Eigen::VectorXd offset_;             ///< per reading
  std::vector<ActuatorLimit> limits_;  ///< per command (unlimited where none is given)
  bool saturates_ = false;
  mutable Eigen::VectorXd m_;
};

}  // namespace flexarm::control
