#pragma once
/// @file The empty control law: no readings, no commands (every actuator input stays zero).
#include <string>
#include <vector>

#include "flexarm/control/controller.hpp"

namespace flexarm::control {

/// For runs whose motion is prescribed (a hub following a time history) or free: `controller:
/// {type: none}`.
class NoControl final : public Controller {
 public:
  [[nodiscard]] std::vector<std::string> readings() const override { return {}; }
  [[nodiscard]] std::vector<std::string> actuators() const override { return {}; }
  void command(double, const ConstVector&, const ConstVector&, Vector) const override {}
  void linearize(double, const ConstVector&, const ConstVector&, Linearization&) const override {}
  [[nodiscard]] bool is_linear() const override { return true; }
  [[nodiscard]] std::string name() const override { return "none"; }
};

}  // namespace flexarm::control
