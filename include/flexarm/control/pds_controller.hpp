#pragma once
/// @file PD and PDS control (Morita et al. 2002, eq. (51)).
#include "flexarm/control/controller.hpp"

namespace flexarm::control {

/// Gains of eq. (51). PD is K_s = 0.
struct PdsGains {
  double kp = 0.0;  ///< K_p [N·m/rad]
  double kd = 0.0;  ///< K_d [N·m·s/rad]
  double ks = 0.0;  ///< K_s [-], strain feedback; (k₂ − k₁)/k₁ in the paper's Lyapunov design
};

/// τ = −K_p(θ − θ_d) − K_d θ̇ − K_s(M_root − M_root,d) + M_root,d   (eq. (51))
///
/// M_root is Measurement::root_moment, i.e. the sensor the scenario selects (strain gauge
/// EI w''(r_g) or the consistent reaction τ − J_m θ̈). θ_d and M_root,d = EI w_d''(0) are the
/// desired static values (16)–(18). The paper proves asymptotic stability for
/// k₁ = 1, k₂ = 1 + K_s, k₃ = K_p, k₄ = K_d all positive (PdsController::gains_proven).
class PdsController final : public Controller {
 public:
  PdsController(PdsGains gains, double theta_d, double root_moment_d)
      : gains_(gains), theta_d_(theta_d), root_moment_d_(root_moment_d)
  {
  }

  [[nodiscard]] Command command(double /*t*/, const Measurement& m,
                                const ConstVector& /*x*/) const override
  {
    return {-gains_.kp * (m.theta - theta_d_) - gains_.kd * m.theta_dot -
            gains_.ks * (m.root_moment - root_moment_d_) + root_moment_d_};
  }

  [[nodiscard]] Linearization linearize(double /*t*/, const Measurement& /*m*/,
                                        const ConstVector& /*x*/) const override
  {
    Linearization lin;
    lin.command_by_measurement = Eigen::MatrixXd::Zero(n_actuators, n_channels);
    lin.command_by_state.resize(n_actuators, 0);
    lin.rate_by_measurement.resize(0, n_channels);
    lin.rate_by_state.resize(0, 0);
    auto row = lin.command_by_measurement.row(static_cast<Eigen::Index>(Actuator::hub_torque));
    row(static_cast<Eigen::Index>(Channel::theta)) = -gains_.kp;
    row(static_cast<Eigen::Index>(Channel::theta_dot)) = -gains_.kd;
    row(static_cast<Eigen::Index>(Channel::root_moment)) = -gains_.ks;
    return lin;
  }

  [[nodiscard]] std::string name() const override { return gains_.ks == 0.0 ? "PD" : "PDS"; }

  [[nodiscard]] const PdsGains& gains() const { return gains_; }
  [[nodiscard]] double theta_d() const { return theta_d_; }
  [[nodiscard]] double root_moment_d() const { return root_moment_d_; }

  /// The Lyapunov proof's condition: k₂ = 1 + K_s > 0, K_p > 0, K_d > 0.
  [[nodiscard]] static bool gains_proven(const PdsGains& g)
  {
    return g.kp > 0.0 && g.kd > 0.0 && 1.0 + g.ks > 0.0;
  }

 private:
  PdsGains gains_;
  double theta_d_;
  double root_moment_d_;
};

}  // namespace flexarm::control
