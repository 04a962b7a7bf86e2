#pragma once
/// @file The arm as a distributed-parameter model in the Laplace domain: the beam's ODEs in x
/// solved exactly at each complex s, with the hubs, the tip body, the contact and a linear
/// control law as boundary conditions; every arm's analysis::Continuum. What `flexsim
/// reference` and `spectrum --exact` solve, and whose field matrix `modes --exact` counts
/// (natural_frequencies.hpp; docs/theory.md §12).
#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/continuum.hpp"
#include "flexarm/control/controller.hpp"
#include "flexarm/models/arm/description.hpp"

namespace flexarm::models::arm {

struct ArmDiscretization;

/// The arm of an ArmDescription, undiscretised. Stiffness-proportional (Rayleigh β) damping is
/// Kelvin–Voigt damping of the continuum (every stiffness k becomes k(1 + βs)); a strain gauge
/// at r_g reads EI w''(r_g).
struct ContinuumArm {
  ArmDescription arm;
  double stiffness_damping = 0.0;        ///< β [s]
  std::optional<double> gauge_position;  ///< r_g [m]
};

/// The section state y = (u, ψ, M, Q[, φ̃, T]) of ContinuumClosedLoop's equations: its components.
struct Section {
  static constexpr int u = 0, psi = 1, moment = 2, shear = 3, twist = 4, torque = 5;
};

/// y' = A y at s (ContinuumClosedLoop's equations), every stiffness k(1 + βs): the one home of
/// the arm's field ODEs, Euler–Bernoulli or Timoshenko bending with or without torsion.
[[nodiscard]] Eigen::MatrixXcd field_matrix(const ArmDescription& arm, std::complex<double> s,
                                            double stiffness_damping = 0.0);

/// The FE arm's continuum counterpart (analysis/continuum.hpp), with its hub coordinates in
/// disc.system for natural_frequencies(held). Its closed loop is unavailable where the damping
/// has no distributed counterpart defined by the FE model (mass-proportional or modal damping);
/// its natural frequencies are those of the undamped arm either way.
[[nodiscard]] std::shared_ptr<const analysis::Continuum> continuum_of(const ArmDiscretization& disc,
                                                                      double modal_ratio);

/// The continuum arm under a linear, stateless control law u = c₀ + L m (the FE model's own
/// controller, bound by reading and actuator names), in the Laplace domain from rest.
///
/// In absolute coordinates u = s + xθ + σw (the deflection across the surface normal),
/// ψ = θ + σ(slope), φ̃ = σφ, the beam obeys homogeneous ODEs in x; per section the state
/// y = (u, ψ, M, Q[, φ̃, T]) obeys y' = A(s) y:
///   Euler–Bernoulli  u' = ψ,            ψ' = M/EI,  M' = −Q,         Q' = ρs²u,
///   Timoshenko       u' = ψ + Q/κGA,    ψ' = M/EI,  M' = ρIs²ψ − Q,  Q' = ρs²u,
///   torsion          φ̃' = T/GJ,         T' = ρκ²s²φ̃,
/// and, at x = 0, u = S, ψ = Θ, φ̃ = 0 with the hubs' M s²S = F + Q(0) + μ_s, J s²Θ = τ + M(0) + μ_θ
/// (F, τ: command plus disturbance; μ: a locked or prescribed drive's multiplier); at x = l,
/// M = 0, m s²(u + e_zφ̃) = λ − Q, m e_z s²(u + e_zφ̃) + J_x s²φ̃ = l_zλ − T and the contact
/// u + l_zφ̃ = 0. The beam is cut into members short enough that each transfer matrix e^{A a}
/// is well conditioned; their continuity, the boundary rows and the law are one sparse system
/// 𝒜(s) X = ℬ(s) w. Its determinant is entire in s (the members' identity blocks contribute
/// nothing), so its zeros are exactly the closed-loop poles.
class ContinuumClosedLoop {
 public:
  using Complex = std::complex<double>;
  /// The inputs w, each a Laplace transform times its column of ℬ.
  enum Channel {
    setpoints = 0,       ///< the law's constant part c₀ (a step at t = 0 from rest)
    slider_disturbance,  ///< d added to slider_force
    motor_disturbance,   ///< d added to hub_torque
    slider_motion,       ///< g(s) of a locked or prescribed slider
    motor_motion,        ///< g(s) of a locked or prescribed motor
    n_channels
  };
  using Output = analysis::ContinuumOutput;

  /// `controller` may be null (no law: every command zero). Throws ConfigError when the law is
  /// not linear and stateless, or reads a reading the continuum does not define, and when an
  /// output names one.
  ContinuumClosedLoop(std::shared_ptr<const ContinuumArm> arm, const control::Controller* controller,
                      std::vector<Output> outputs);

  /// Whether the continuum defines this reading for the arm.
  [[nodiscard]] bool has_reading(const std::string& name) const;

  /// The outputs' transforms per unit input: outputs × n_channels, Y(s) = G(s) w(s).
  [[nodiscard]] Eigen::MatrixXcd transfer(Complex s) const;
  /// det 𝒜(s) with `members` members (its zeros do not depend on them; its value up to a
  /// positive factor and a sign does): 0 where 𝒜(s) is singular to its factorisation (s is a
  /// root); throws Error where the determinant overflows.
  [[nodiscard]] Complex determinant(Complex s, int members) const;
  /// Members for which every member's transfer matrix at |s| ≤ s_abs stays below e^{3/2}.
  [[nodiscard]] int members_for(double s_abs) const;
  /// A frequency of the order of the arm's first elastic one [rad/s].
  [[nodiscard]] double frequency_scale() const;

  [[nodiscard]] const ContinuumArm& arm() const { return *arm_; }
  [[nodiscard]] const std::vector<Output>& outputs() const { return outputs_; }

  /// The law, bound: command i drives the hub of side[i] (the slider 0, the motor 1: the order
  /// of the hub unknowns), u_i = c0[i] + Σ_r gain(i, r) · reading[r].
  struct Law {
    std::vector<std::size_t> side;
    std::vector<std::string> readings;
    Eigen::MatrixXd gain;
    Eigen::VectorXd c0;
  };

 private:
  struct System;
  [[nodiscard]] System assemble(Complex s, int members) const;

  std::shared_ptr<const ContinuumArm> arm_;
  std::vector<Output> outputs_;
  Law law_;
};

}  // namespace flexarm::models::arm
