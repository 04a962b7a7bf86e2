#pragma once
/// @file Finite-element discretisation of the Morita arm into a dae::MechanicalSystem.
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/models/arm_options.hpp"
#include "flexarm/models/morita2002/parameters.hpp"

namespace flexarm::models::morita2002 {

/// The torsion element: two-node linear (fe::TorsionBar) or three-node quadratic
/// (fe::QuadraticTorsionBar, one more dof inside each element).
enum class TorsionElement { linear, quadratic };

/// Where each unknown lives in q. Nodes 0..N at r_i = iL/N; node 0 is clamped
/// (w = w' = φ = 0). slope() is w' on the Euler–Bernoulli beam, the section rotation ψ on a
/// Timoshenko beam. q = [θ, then per element e = 0..N−1: (φ at the element's midpoint if
/// quadratic), w, w', φ of node e + 1]: interleaving keeps the beam part banded; θ couples to
/// every bending dof through the mass.
struct MoritaDofMap {
  int n_elements = 0;
  double length = 0.0;
  TorsionElement torsion = TorsionElement::quadratic;

  static constexpr Eigen::Index theta = 0;
  [[nodiscard]] Eigen::Index per_element() const { return torsion == TorsionElement::quadratic ? 4 : 3; }
  [[nodiscard]] Eigen::Index n_dofs() const { return 1 + per_element() * Eigen::Index(n_elements); }
  [[nodiscard]] Eigen::Index w(int node) const
  {
    return node == 0 ? -1 : 1 + per_element() * Eigen::Index(node - 1) + (per_element() - 3);
  }
  [[nodiscard]] Eigen::Index slope(int node) const { return node == 0 ? -1 : w(node) + 1; }
  [[nodiscard]] Eigen::Index phi(int node) const { return node == 0 ? -1 : w(node) + 2; }
  /// φ at the midpoint of element e (quadratic torsion only), else −1.
  [[nodiscard]] Eigen::Index phi_mid(int element) const
  {
    return torsion == TorsionElement::quadratic ? 1 + per_element() * Eigen::Index(element) : -1;
  }
  [[nodiscard]] double element_length() const { return length / n_elements; }
  [[nodiscard]] double node_position(int node) const { return length * node / n_elements; }
};

/// Structural damping on the arm's elastic coordinates (all but θ): models::RayleighDamping.
using RayleighDamping = models::RayleighDamping;

/// The bending beam: Morita's Euler–Bernoulli (Hermite cubic elements, dofs w and w' per
/// node) or a Timoshenko beam (fe/timoshenko_beam.hpp, dofs w and the section rotation ψ in
/// the same places; κGA and ρI from MoritaArm). With κGA → ∞ and ρI = 0 the exact
/// Timoshenko element is the Hermite element.
enum class BeamTheory { euler_bernoulli, timoshenko };

struct MoritaDiscretizationOptions {
  MoritaDiscretizationOptions() = default;
  MoritaDiscretizationOptions(int n_elements, TorsionElement torsion_element = TorsionElement::quadratic)
      : elements(n_elements), torsion(torsion_element)
  {
  }

  int elements = 16;  ///< N
  TorsionElement torsion = TorsionElement::quadratic;
  BeamTheory beam = BeamTheory::euler_bernoulli;
  TimoshenkoVariant timoshenko = TimoshenkoVariant::exact;  ///< with BeamTheory::timoshenko
  RayleighDamping damping;
  /// > 0: the model builder projects the arm on θ, the contact force's static shape and this
  /// many lowest modes with the hub fixed (analysis::craig_bampton_basis); 0: the full FE model.
  int modes = 0;
  /// ζ ≥ 0 of every mode of the modal arm with the motor locked and the tip on the surface
  /// (analysis::modal_damping, added by the model builder on top of `damping`); modal arm only.
  double modal_ratio = 0.0;
};

struct MoritaSensors {
  double gauge_position = 0.0;  ///< r_g [m] of the strain gauge, 0 ≤ r_g ≤ L
};

struct MoritaDiscretization {
  MoritaArm arm;
  MoritaDofMap dofs;
  BeamTheory beam = BeamTheory::euler_bernoulli;
  TimoshenkoVariant timoshenko = TimoshenkoVariant::exact;
  dae::MechanicalSystem system;
};

/// Galerkin projection of the energies (5)–(6) on N Hermite bending (or Timoshenko, with its
/// shear energy ½∫κGA(w' − ψ)² and rotary inertia ½∫ρI(θ̇ − ψ̇)²) and N torsion elements:
/// M is the exact mass of T (motor, arm with its rigid–flexible coupling −∫ρ r N dr, tip
/// body), K of the strain energy, B the motor torque (actuator `hub_torque`, N·m), G the
/// contact row Lθ − w_E − l_zφ_E. Cost and storage are linear in N. Declared readings:
///   theta [rad], theta_dot [rad/s], contact_force = −λ [N],
///   root_moment_gauge = EI w_h''(r_g) [N·m] (strain gauge at sensors.gauge_position),
///   root_moment_reaction = τ + d − J_m θ̈ [N·m] (the load the discrete arm exerts on the motor),
///   torsion_moment = GJ φ_h'(0) [N·m], w_tip = w(L) [m], phi_tip = φ(L) [rad].
/// Throws ConfigError for N < 1 or a gauge off the arm.
[[nodiscard]] MoritaDiscretization assemble_morita(const MoritaArm& arm,
                                                   const MoritaDiscretizationOptions& options,
                                                   const MoritaSensors& sensors = {});
/// EI w_h''(r) (EI ψ_h'(r) on a Timoshenko beam) as a functional of q, on the element holding
/// r (the one to its right at a node): what a strain gauge at r reads. 0 ≤ r ≤ L.
[[nodiscard]] dae::Functional bending_moment_at(const MoritaDiscretization& disc, double r);

/// w_h(r) and the torsion angle φ_h(r) as functionals of q (on the element holding r, the one
/// to its right at a node), 0 ≤ r ≤ L: the field output.
[[nodiscard]] dae::Functional displacement_at(const MoritaDiscretization& disc, double r);
[[nodiscard]] dae::Functional torsion_at(const MoritaDiscretization& disc, double r);

/// Same, with the default (quadratic) torsion element.
[[nodiscard]] inline MoritaDiscretization assemble_morita(const MoritaArm& arm, int n_elements,
                                                          const MoritaSensors& sensors = {})
{
  return assemble_morita(arm, MoritaDiscretizationOptions(n_elements), sensors);
}

}  // namespace flexarm::models::morita2002
