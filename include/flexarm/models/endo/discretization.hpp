#pragma once
/// @file Finite-element discretisation of the Endo arm (Timoshenko beam on a slider and a
/// motor, tip point mass on the surface) into a dae::MechanicalSystem.
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/models/arm_options.hpp"
#include "flexarm/models/endo/parameters.hpp"

namespace flexarm::models::endo {

/// The Timoshenko element variant of the arm (models::TimoshenkoVariant).
using BeamElement = TimoshenkoVariant;

/// Where each unknown lives in q = [s, θ, then per node i = 1..N: w_i, φ_i]. Node 0 is
/// clamped to the hub (w = φ = 0); nodes at x_i = i l/N.
struct EndoDofMap {
  int n_elements = 0;
  double length = 0.0;

  static constexpr Eigen::Index s = 0;
  static constexpr Eigen::Index theta = 1;
  [[nodiscard]] Eigen::Index n_dofs() const { return 2 + 2 * Eigen::Index(n_elements); }
  [[nodiscard]] Eigen::Index w(int node) const { return node == 0 ? -1 : 2 + 2 * Eigen::Index(node - 1); }
  [[nodiscard]] Eigen::Index phi(int node) const { return node == 0 ? -1 : 3 + 2 * Eigen::Index(node - 1); }
  [[nodiscard]] double element_length() const { return length / n_elements; }
  [[nodiscard]] double node_position(int node) const { return length * node / n_elements; }
};

/// How a hub coordinate (s or θ) moves: driven by its actuator (the controller's command), held
/// at zero, or following a prescribed time history. Locked and prescribed coordinates are
/// constraint rows G q = g(t) after the contact row; their multipliers are the drive's force
/// or torque (readings `slider_force_reaction`, `hub_torque_reaction`).
enum class Drive { actuated, locked, prescribed };

struct HubDrive {
  Drive drive = Drive::actuated;
  dae::MotionPtr motion;  ///< for Drive::prescribed
};

struct EndoDiscretizationOptions {
  int elements = 16;  ///< N ≥ 1
  BeamElement element = BeamElement::exact;
  RayleighDamping damping;  ///< on the beam's coordinates (not s, θ)
  /// > 0: the model builder projects the arm on s, θ, the contact force's static shape and
  /// this many lowest modes with the hub locked (analysis::craig_bampton_basis); 0: full FE.
  int modes = 0;
  /// ζ ≥ 0 of every locked-hub mode of the modal arm (analysis::modal_damping); modal arm only.
  double modal_ratio = 0.0;
  HubDrive slider;  ///< s
  HubDrive motor;   ///< θ
};

struct EndoDiscretization {
  EndoArm arm;
  EndoDofMap dofs;
  BeamElement element = BeamElement::exact;
  dae::MechanicalSystem system;
};

/// Galerkin projection of the energies of Section II.A on N Timoshenko elements: M is the
/// exact mass of 2E_k = ρ∫(xθ̇ + ẇ + ṡ)² + Jθ̇² + Mṡ² + I_ρ∫(θ̇ + φ̇)² + m(lθ̇ + ẇ(l) + ṡ)²,
/// K of 2E_p = EI∫φ'² + K∫(φ − w')², B the actuators `slider_force` [N] (on s) and
/// `hub_torque` [N·m] (on θ), G the contact row lθ + w_N + s. Declared readings:
///   s [m], s_dot [m/s], theta [rad], theta_dot [rad/s], contact_force = −λ [N] (positive
///   pushes; λ = K[w'(l) − φ(l)] is Endo's multiplier),
///   root_shear = K γ(0) [N], the shear force of the first element (its constant shear strain
///   for `exact`, the one shear point for `linear`: the strain the stiffness sees; Endo's
///   Kw'(0) with φ(0) = 0), root_shear_rate [N/s], its rate (the same functional of v),
///   root_moment = EI φ'(0) [N·m] from the first element's shape functions, root_moment_rate,
///   root_shear_reaction = M s̈ − F_s [N] and root_moment_reaction = J θ̈ − τ_m [N·m]: the
///   loads the discrete arm exerts on the slider and the motor (Endo's Kw'(0), EIφ'(0) by
///   eq. (1); equal to root_shear and root_moment in statics),
///   w_tip = w(l) [m], rotation_tip = φ(l) [rad], and for a locked or prescribed hub
///   slider_force_reaction [N] or hub_torque_reaction [N·m], the multiplier of its row.
/// Cost and storage linear in N. Throws ConfigError for N < 1 or negative damping.
[[nodiscard]] EndoDiscretization assemble_endo(const EndoArm& arm, const EndoDiscretizationOptions& options);

/// w_h(x) and φ_h(x) as functionals of q (on the element holding x, the one to its right at a
/// node), 0 ≤ x ≤ l: for field output and for checks against the closed forms.
[[nodiscard]] dae::Functional displacement_at(const EndoDiscretization& disc, double x);
[[nodiscard]] dae::Functional rotation_at(const EndoDiscretization& disc, double x);

}  // namespace flexarm::models::endo
