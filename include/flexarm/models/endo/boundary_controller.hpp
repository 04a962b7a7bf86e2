#pragma once
/// @file Endo's boundary controller, eqs. (4)–(5), with the hub commands F_s and τ_m.
#include <array>
#include <string>
#include <vector>

#include "flexarm/control/controller.hpp"
#include "flexarm/models/load_sensor.hpp"

namespace flexarm::models::endo {

/// The paper's gains k_i: k̃_i = M k_i (i = 1..4), k̃_i = J k_i (i = 5..8), so that the hub
/// accelerations, and with them the closed loop, do not depend on M and J.
using BoundaryGains = std::array<double, 8>;

/// Condition (16) of Lemma 1, with every gain positive: k₁k₄ > k₂k₃ and k₅k₈ > k₆k₇ (D₁, D₂ > 0).
[[nodiscard]] inline bool satisfies_condition_16(const BoundaryGains& k)
{
  for (double g : k)
    if (!(g > 0.0)) return false;
  return k[0] * k[3] > k[1] * k[2] && k[4] * k[7] > k[5] * k[6];
}

/// What the controller is told about the arm and the goal: its own section constants (which
/// may differ from the plant's, Fig. 2(f)), the desired contact multiplier λ_d and slider
/// position s_d, and θ_d from eq. (3) with its own constants.
struct BoundaryTarget {
  double lambda_d = 0.0;      ///< [N]
  double s_d = 0.0;           ///< [m]
  double theta_d = 0.0;       ///< [rad], eq. (3) with the controller's K and EI
  double length = 0.0;        ///< l [m]
  double shear_scale = 1.0;   ///< K_controller / K_plant: its shear-force estimate per strain-gauge reading
  double moment_scale = 1.0;  ///< EI_controller / EI_plant
};

/// Net hub force and torque (4)–(5), with the controller's estimates K̂w'(0) = shear_scale ·
/// root_shear and ÊIφ'(0) = moment_scale · root_moment (strain gauges read strain; the
/// controller converts with its own constants, and K̂ w_d'(0) = λ_d, ÊI φ_d'(0) = λ_d l):
///   F = k̃₁(K̂w'(0) − λ_d) + k̃₂ K̂ẇ'(0) − k̃₃(s − s_d) − k̃₄ṡ,
///   τ = k̃₅(ÊIφ'(0) − λ_d l) + k̃₆ ÊIφ̇'(0) − k̃₇(θ − θ_d) − k̃₈θ̇,
/// and the commands F_s = F − (root load on the slider), τ_m = τ − (root load on the motor):
/// the consistent reactions (`cancellation`, so that M s̈ = F and J θ̈ = τ hold exactly, as in
/// the paper's model (1)) or the strain gauges root_shear, root_moment (scaled as above).
/// Readings: s, s_dot, theta, theta_dot, root_shear, root_shear_rate, root_moment,
/// root_moment_rate (and root_shear_reaction, root_moment_reaction with the consistent
/// cancellation); commands slider_force, hub_torque. The rates of the strain readings are the
/// shape-function strains of the generalised velocities: well defined on the semi-discrete
/// model, so the law needs no states (the paper's η are analysis variables, not filters).
class BoundaryController final : public control::Controller {
 public:
  /// `gains_tilde`: k̃₁..k̃₈ (the paper's k_i times M or J).
  BoundaryController(const BoundaryGains& gains_tilde, const BoundaryTarget& target, LoadSensor cancellation)
      : k_(gains_tilde), target_(target), cancellation_(cancellation)
  {
  }

  [[nodiscard]] std::vector<std::string> readings() const override
  {
    std::vector<std::string> r{"s",          "s_dot",           "theta",       "theta_dot",
                               "root_shear", "root_shear_rate", "root_moment", "root_moment_rate"};
    if (cancellation_ == LoadSensor::consistent_reaction) {
      r.emplace_back("root_shear_reaction");
      r.emplace_back("root_moment_reaction");
    }
    return r;
  }
  [[nodiscard]] std::vector<std::string> actuators() const override { return {"slider_force", "hub_torque"}; }

  void command(double /*t*/, const ConstVector& m, const ConstVector& /*x*/, Vector u) const override
  {
    const BoundaryTarget& g = target_;
    const double F = k_[0] * (g.shear_scale * m[4] - g.lambda_d) + k_[1] * g.shear_scale * m[5] -
                     k_[2] * (m[0] - g.s_d) - k_[3] * m[1];
    const double tau = k_[4] * (g.moment_scale * m[6] - g.lambda_d * g.length) + k_[5] * g.moment_scale * m[7] -
                       k_[6] * (m[2] - g.theta_d) - k_[7] * m[3];
    const bool consistent = cancellation_ == LoadSensor::consistent_reaction;
    u[0] = F - (consistent ? m[8] : g.shear_scale * m[4]);
    u[1] = tau - (consistent ? m[9] : g.moment_scale * m[6]);
  }

  void linearize(double /*t*/, const ConstVector& /*m*/, const ConstVector& /*x*/,
                 control::Linearization& lin) const override
  {
    const BoundaryTarget& g = target_;
    auto& D = lin.command_by_reading;
    D.setZero();
    const bool consistent = cancellation_ == LoadSensor::consistent_reaction;
    D(0, 0) = -k_[2];
    D(0, 1) = -k_[3];
    D(0, 4) = (k_[0] - (consistent ? 0.0 : 1.0)) * g.shear_scale;
    D(0, 5) = k_[1] * g.shear_scale;
    D(1, 2) = -k_[6];
    D(1, 3) = -k_[7];
    D(1, 6) = (k_[4] - (consistent ? 0.0 : 1.0)) * g.moment_scale;
    D(1, 7) = k_[5] * g.moment_scale;
    if (consistent) {
      D(0, 8) = -1.0;
      D(1, 9) = -1.0;
    }
  }

  [[nodiscard]] bool is_linear() const override { return true; }
  [[nodiscard]] std::string name() const override { return "boundary"; }

  [[nodiscard]] const BoundaryGains& gains_tilde() const { return k_; }
  [[nodiscard]] const BoundaryTarget& target() const { return target_; }
  [[nodiscard]] LoadSensor cancellation() const { return cancellation_; }

 private:
  BoundaryGains k_;
  BoundaryTarget target_;
  LoadSensor cancellation_;
};

}  // namespace flexarm::models::endo
