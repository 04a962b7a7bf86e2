#pragma once
/// @file PD and PDS control (Morita et al. 2002, eq. (51)).
#include <string>
#include <utility>
#include <vector>

#include "flexarm/control/controller.hpp"
#include "flexarm/models/load_sensor.hpp"

namespace flexarm::models::morita2002 {

/// Gains of eq. (51). PD is K_s = 0.
struct PdsGains {
  double kp = 0.0;  ///< K_p [N·m/rad]
  double kd = 0.0;  ///< K_d [N·m·s/rad]
  double ks = 0.0;  ///< K_s [-], strain feedback; (k₂ − k₁)/k₁ in the paper's Lyapunov design
};

/// The Lyapunov proof's conditions: k₂ = 1 + K_s > 0, k₃ = K_p > 0, k₄ = K_d > 0.
[[nodiscard]] inline bool satisfies_lyapunov_conditions(const PdsGains& g)
{
  return g.kp > 0 && g.kd > 0 && 1.0 + g.ks > 0;
}

/// The reading that carries the law's M_root: root_moment_reaction (the consistent reaction)
/// or root_moment_gauge (the strain gauge EI w''(r_g)).
[[nodiscard]] inline const char* root_moment_reading_for(LoadSensor sensor)
{
  return sensor == LoadSensor::strain_gauge ? "root_moment_gauge" : "root_moment_reaction";
}

/// τ = −K_p(θ − θ_d) − K_d θ̇ − K_s(M_root − M_root,d) + M_root,d   (eq. (51))
///
/// M_root is the load torque the arm takes from the motor (τ − J_m θ̈ at the consistent
/// reaction), M_root = load_sign × the reading: +1 on Morita's arm, whose root moment reading
/// is that torque; −1 on an arm whose w is counted along the rotation (arm::Deflection), whose
/// readings are the moment the arm exerts on the hub. Reads `theta`, `theta_dot` and the root-moment reading it is given (`root_moment_reaction`,
/// the consistent reaction τ − J_m θ̈, or `root_moment_gauge`, the strain gauge EI w''(r_g));
/// commands `hub_torque`. θ_d and M_root,d = EI w_d''(0) are the desired static values
/// (16)–(18). The paper proves asymptotic stability for k₁ = 1, k₂ = 1 + K_s, k₃ = K_p,
/// k₄ = K_d all positive.
class PdsController final : public control::Controller {
 public:
  PdsController(PdsGains gains, double theta_d, double root_moment_d,
                std::string root_moment_reading = "root_moment_reaction", double load_sign = 1.0)
      : gains_(gains),
        theta_d_(theta_d),
        root_moment_d_(root_moment_d),
        root_moment_(std::move(root_moment_reading)),
        load_sign_(load_sign)
  {
  }

  [[nodiscard]] std::vector<std::string> readings() const override { return {"theta", "theta_dot", root_moment_}; }
  [[nodiscard]] std::vector<std::string> actuators() const override { return {"hub_torque"}; }

  void command(double /*t*/, const ConstVector& m, const ConstVector& /*x*/, Vector u) const override
  {
    u[0] = -gains_.kp * (m[0] - theta_d_) - gains_.kd * m[1] - gains_.ks * (load_sign_ * m[2] - root_moment_d_) +
           root_moment_d_;
  }

  void linearize(double /*t*/, const ConstVector& /*m*/, const ConstVector& /*x*/,
                 control::Linearization& lin) const override
  {
    lin.command_by_reading(0, 0) = -gains_.kp;
    lin.command_by_reading(0, 1) = -gains_.kd;
    lin.command_by_reading(0, 2) = -gains_.ks * load_sign_;
  }

  [[nodiscard]] bool is_linear() const override { return true; }
  [[nodiscard]] std::string name() const override { return gains_.ks == 0.0 ? "PD" : "PDS"; }

  [[nodiscard]] const PdsGains& gains() const { return gains_; }
  [[nodiscard]] double theta_d() const { return theta_d_; }
  [[nodiscard]] double root_moment_d() const { return root_moment_d_; }
  [[nodiscard]] const std::string& root_moment_reading() const { return root_moment_; }

 private:
  PdsGains gains_;
  double theta_d_;
  double root_moment_d_;
  std::string root_moment_;
  double load_sign_;
};

}  // namespace flexarm::models::morita2002
