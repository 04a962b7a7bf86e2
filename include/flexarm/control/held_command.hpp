#pragma once
/// @file The zero-order hold between a sampled law and the arm: commands constant between updates.
#include <string>
#include <utility>
#include <vector>

#include "flexarm/control/controller.hpp"

namespace flexarm::control {

/// What the DAE of a sampled run is built on: its actuators' commands are the values last
/// held (hold()), constant in time, read from nothing. The time loop changes them only
/// between intervals, as it does the disturbance, so the DAE's residual never sees a jump; the
/// closed loop stays LTI between the changes (linearize() at the value held gives u = u₀).
class HeldCommand final : public Controller {
 public:
  /// The actuators, by name, and the value held at the start (one per actuator; empty: zero).
  explicit HeldCommand(std::vector<std::string> actuators, Eigen::VectorXd initial = {})
      : actuators_(std::move(actuators)), held_(std::move(initial))
  {
    if (held_.size() == 0) held_.setZero(Eigen::Index(actuators_.size()));
  }

  /// The commands from now on, in the order of actuators().
  void hold(const Eigen::VectorXd& u) { held_ = u; }
  [[nodiscard]] const Eigen::VectorXd& held() const { return held_; }

  [[nodiscard]] std::vector<std::string> readings() const override { return {}; }
  [[nodiscard]] std::vector<std::string> actuators() const override { return actuators_; }
  void command(double, const ConstVector&, const ConstVector&, Vector u) const override { u = held_; }
  void linearize(double, const ConstVector&, const ConstVector&, Linearization&) const override {}
  [[nodiscard]] bool is_linear() const override { return true; }
  [[nodiscard]] std::string name() const override { return "held command"; }

 private:
  std::vector<std::string> actuators_;
  Eigen::VectorXd held_;
};

}  // namespace flexarm::control
