#pragma once
/// @file A law aiming at a desired force that moves: its targets along a reference trajectory.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/control/controller.hpp"
#include "flexarm/control/force_reference.hpp"

namespace flexarm::control {

/// u = c(t, m, x) + (f(t) − f₀) ∂u/∂f_d: `law`, built for the desired force f₀, with its
/// targets (the static desired state, linear in f_d) taken at the reference's f(t) instead, as
/// the papers' laws take them for a constant force. Its constant part varies in time, so the
/// law is not LTI: continuous, IDA integrates it; sampled, the exact path carries it.
class ReferenceLaw final : public Controller {
 public:
  /// `law` and `reference` must outlive this; `command_by_force`: ∂u/∂f_d per command
  /// (models::BuiltModel::command_by_desired_force).
  ReferenceLaw(const Controller& law, const ForceReference& reference, double nominal, Eigen::VectorXd command_by_force)
      : law_(law), reference_(reference), nominal_(nominal), by_force_(std::move(command_by_force))
  {
  }

  [[nodiscard]] std::vector<std::string> readings() const override { return law_.readings(); }
  [[nodiscard]] std::vector<std::string> actuators() const override { return law_.actuators(); }
  [[nodiscard]] int n_states() const override { return law_.n_states(); }
  void initial_states(Vector x) const override { law_.initial_states(x); }
  void command(double t, const ConstVector& m, const ConstVector& x, Vector u) const override
  {
    law_.command(t, m, x, u);
    u += (reference_.at(t) - nominal_) * by_force_;
  }
  void state_rates(double t, const ConstVector& m, const ConstVector& x, Vector x_dot) const override
  {
    law_.state_rates(t, m, x, x_dot);
  }
  void linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const override
  {
    law_.linearize(t, m, x, lin);
  }
  [[nodiscard]] std::string name() const override { return law_.name() + " tracking " + reference_.describe(); }

 private:
  const Controller& law_;
  const ForceReference& reference_;
  double nominal_;
  Eigen::VectorXd by_force_;
};

}  // namespace flexarm::control
