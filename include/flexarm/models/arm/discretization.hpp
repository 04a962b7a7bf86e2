#pragma once
/// @file The one finite-element builder of every arm (models/arm/description.hpp) into a
/// dae::MechanicalSystem; the papers' models are presets on it.
#include <memory>
#include <optional>

#include "flexarm/analysis/modes.hpp"
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/models/arm/description.hpp"
#include "flexarm/models/beam_theory.hpp"
#include "flexarm/models/modal_arm.hpp"
#include "flexarm/models/structural_damping.hpp"

namespace flexarm::models::arm {

/// The torsion element: two-node linear (fe::TorsionBar) or three-node quadratic
/// (fe::QuadraticTorsionBar, one more dof inside each element).
enum class TorsionElement { linear, quadratic };

/// Where each unknown lives in q = [s if a slider, θ if a motor, then per element e = 0..N−1:
/// (twist at the element's midpoint if quadratic torsion), w, slope, (twist) of node e + 1].
/// Nodes 0..N at x_i = i l/N; node 0 is clamped to the hub (w = slope = twist = 0). slope() is
/// w' on an Euler–Bernoulli beam, the section rotation ψ on a Timoshenko beam. Interleaving
/// keeps the beam part banded; the hub coordinates couple to every dof through the mass.
struct ArmDofMap {
  int n_elements = 0;
  double length = 0.0;
  bool slider = false;
  bool motor = true;
  bool torsion = false;
  TorsionElement torsion_element = TorsionElement::quadratic;

  [[nodiscard]] Eigen::Index s() const { return slider ? 0 : -1; }
  [[nodiscard]] Eigen::Index theta() const { return motor ? Eigen::Index(slider) : -1; }
  /// The hub coordinates come first: 0, 1 or 2 of them.
  [[nodiscard]] Eigen::Index n_hub() const { return Eigen::Index(slider) + Eigen::Index(motor); }
  [[nodiscard]] bool quadratic_torsion() const { return torsion && torsion_element == TorsionElement::quadratic; }
  [[nodiscard]] Eigen::Index per_element() const { return 2 + (torsion ? 1 : 0) + (quadratic_torsion() ? 1 : 0); }
  [[nodiscard]] Eigen::Index n_dofs() const { return n_hub() + per_element() * Eigen::Index(n_elements); }
  [[nodiscard]] Eigen::Index w(int node) const
  {
    return node == 0 ? -1 : n_hub() + per_element() * Eigen::Index(node - 1) + (quadratic_torsion() ? 1 : 0);
  }
  [[nodiscard]] Eigen::Index slope(int node) const { return node == 0 ? -1 : w(node) + 1; }
  [[nodiscard]] Eigen::Index twist(int node) const { return node == 0 || !torsion ? -1 : w(node) + 2; }
  /// The twist at the midpoint of element e (quadratic torsion only), else −1.
  [[nodiscard]] Eigen::Index twist_mid(int element) const
  {
    return quadratic_torsion() ? n_hub() + per_element() * Eigen::Index(element) : -1;
  }
  [[nodiscard]] double element_length() const { return length / n_elements; }
  [[nodiscard]] double node_position(int node) const { return length * node / n_elements; }
};

struct ArmDiscretizationOptions {
  int elements = 16;                                        ///< N ≥ 1
  TimoshenkoVariant timoshenko = TimoshenkoVariant::exact;  ///< with BeamTheory::timoshenko
  TorsionElement torsion = TorsionElement::quadratic;       ///< with torsion
  RayleighDamping damping;                                  ///< on the beam's coordinates (not the hubs')
  /// Where a strain gauge reads the bending moment (reading root_moment_gauge), 0 ≤ r_g ≤ l;
  /// none: no gauge.
  std::optional<double> gauge_position;
  /// Declare root_shear, root_moment and their rates (the first element's strains: what Endo's
  /// boundary controller reads). Morita's preset leaves them out: its traces' root_moment is
  /// the sensor its controller chose, and one name must not carry two meanings.
  bool root_strain_readings = true;
};

struct ArmDiscretization {
  ArmDescription arm;
  ArmDofMap dofs;
  ArmDiscretizationOptions options;  ///< what it was assembled with
  dae::MechanicalSystem system;
};

/// The coordinates assemble_arm gives `arm` with `options` (known before assembling it).
[[nodiscard]] ArmDofMap dof_map(const ArmDescription& arm, const ArmDiscretizationOptions& options);

/// Galerkin projection of the arm's energies on N bending elements (Hermite cubic, or a
/// Timoshenko element) and, with torsion, N torsion elements. With σ = arm.sign():
///   2T = M ṡ² + J θ̇² + ∫ρ(xθ̇ + ṡ + σẇ)² dx + ∫ρI(θ̇ + σψ̇)² dx + ∫ρκ² φ̇² dx
///        + m(lθ̇ + ṡ + σ(ẇ_E + e_zφ̇_E))² + J_x φ̇_E²,
///   2V = ∫EI w''² dx (EI ψ'² + κGA(w' − ψ)² on a Timoshenko beam) + ∫GJ φ'² dx,
/// M and K exact, B the actuators `slider_force` [N] (on s) and `hub_torque` [N·m] (on θ) of
/// the hubs there are (whatever their drive), G the contact row lθ + s + σ(w_E + l_zφ_E), then one row per locked or
/// prescribed hub. Declared readings, those that apply, in this order:
///   s [m], s_dot [m/s] (slider); theta [rad], theta_dot [rad/s] (motor);
///   contact_force = −λ [N];
///   root_shear [N] (with options.root_strain_readings, as the next three): Kγ of the first element (its constant shear strain for the exact
///     Timoshenko element, the one shear point for the linear one), −EI w''' on a Hermite
///     element; root_shear_rate [N/s], the same functional of v;
///   root_moment = EI w''(0) (EI ψ'(0)) [N·m] from the first element; root_moment_rate;
///   root_moment_gauge = the same at options.gauge_position [N·m] (with a gauge);
///   root_shear_reaction = σ(M s̈ − F_s − μ_s) [N] (slider), root_moment_reaction =
///     σ(J θ̈ − τ − μ_θ) [N·m] (motor): the load the discrete arm exerts on the hub, read from
///     its own balance (equal to root_shear and root_moment in statics); F_s, τ include any
///     disturbance, μ is the drive's multiplier of a locked or prescribed hub (else 0);
///   torsion_moment = GJ φ'(0) [N·m] (torsion);
///   w_tip = w(l) [m], rotation_tip = slope(l) [rad]; phi_tip = φ(l) [rad] (torsion);
///   slider_force_reaction [N], hub_torque_reaction [N·m]: the multiplier of a locked or
///     prescribed hub's row.
/// Cost and storage linear in N. Throws ConfigError for N < 1, a gauge off the arm, negative
/// damping, a Timoshenko beam without κGA > 0 and ρI ≥ 0, a prescribed hub without its
/// motion, or tip offsets or J_x without torsion.
[[nodiscard]] ArmDiscretization assemble_arm(const ArmDescription& arm, const ArmDiscretizationOptions& options);

/// Fields along the arm as functionals of q (on the element holding x, the one to its right at
/// a node), 0 ≤ x ≤ l: w_h(x), the slope or section rotation, the twist φ_h(x) (torsion only)
/// and the bending moment EI w_h''(x) (EI ψ_h'(x)). ConfigError off the arm.
[[nodiscard]] dae::Functional displacement_at(const ArmDiscretization& disc, double x);
[[nodiscard]] dae::Functional rotation_at(const ArmDiscretization& disc, double x);
[[nodiscard]] dae::Functional twist_at(const ArmDiscretization& disc, double x);
[[nodiscard]] dae::Functional bending_moment_at(const ArmDiscretization& disc, double x);

/// The hub coordinates of q, in order (for statics, modes and the modal arm), and their
/// names ("slider", "motor").
[[nodiscard]] std::vector<Eigen::Index> hub_coordinates(const ArmDofMap& dofs);
[[nodiscard]] std::vector<std::string> hub_names(const ArmDofMap& dofs);

/// The mesh of `disc` as analysis::FeMesh: its elements and how round-off grows with them (4
/// on an Euler–Bernoulli beam, 2 on a Timoshenko beam); with `reduced` (a modal arm made from
/// disc.system), also disc.system's K and M and the basis.
[[nodiscard]] std::shared_ptr<const analysis::FeMesh> fe_mesh(const ArmDiscretization& disc,
                                                              const ModalArm* reduced = nullptr);

}  // namespace flexarm::models::arm
