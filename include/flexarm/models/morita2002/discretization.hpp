#pragma once
/// @file The Morita arm as an instance of the one arm builder (models/arm/discretization.hpp):
/// motor, Euler–Bernoulli (or Timoshenko) bending, torsion, rigid tip body, w counted against
/// the rotation.
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/morita2002/parameters.hpp"

namespace flexarm::models::morita2002 {

using arm::BeamTheory;
using arm::TorsionElement;

/// Structural damping on the arm's elastic coordinates (all but θ): models::RayleighDamping.
using RayleighDamping = models::RayleighDamping;

struct MoritaDiscretizationOptions {
  MoritaDiscretizationOptions() = default;
  MoritaDiscretizationOptions(int n_elements, TorsionElement torsion_element = TorsionElement::quadratic)
      : elements(n_elements), torsion(torsion_element)
  {
  }

  int elements = 16;  ///< N
  TorsionElement torsion = TorsionElement::quadratic;
  /// Morita's Euler–Bernoulli beam (Hermite cubic elements, dofs w and w' per node) or a
  /// Timoshenko beam (dofs w and the section rotation ψ in the same places; κGA and ρI from
  /// MoritaArm). With κGA → ∞ and ρI = 0 the exact Timoshenko element is the Hermite element.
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

/// Morita's arm in the builder's terms: an actuated motor J_m, no slider, the beam, torsion
/// GJ and ρκ², the tip body, Deflection::against_rotation (eq. (4): Lθ − w_E − l_zφ_E = 0).
[[nodiscard]] arm::ArmDescription arm_description(const MoritaArm& arm, BeamTheory beam);

/// Its discretisation in the builder's terms: the strain gauge at sensors.gauge_position and no
/// root-strain readings (the trace's root_moment is the sensor the controller chose).
[[nodiscard]] arm::ArmDiscretizationOptions arm_options(const MoritaDiscretizationOptions& options,
                                                        const MoritaSensors& sensors);

/// arm::assemble_arm of arm_description(arm) with arm_options: the energies (5)–(6) on N
/// Hermite bending (or Timoshenko) and N torsion elements; q = [θ, then per element (φ at its
/// midpoint if quadratic), w, w', φ of its right node] (dofs.twist() is Morita's φ). Among the
/// readings:
///   theta, theta_dot, contact_force = −λ [N],
///   root_moment_gauge = EI w_h''(r_g) [N·m] (strain gauge at sensors.gauge_position),
///   root_moment_reaction = τ + d − J_m θ̈ [N·m] (the load the discrete arm exerts on the motor),
///   torsion_moment = GJ φ_h'(0) [N·m], w_tip = w(L) [m], phi_tip = φ(L) [rad].
/// Throws ConfigError for N < 1, a gauge off the arm or a Timoshenko beam without κGA > 0.
[[nodiscard]] arm::ArmDiscretization assemble_morita(const MoritaArm& arm, const MoritaDiscretizationOptions& options,
                                                     const MoritaSensors& sensors = {});

/// Same, with the default (quadratic) torsion element.
[[nodiscard]] inline arm::ArmDiscretization assemble_morita(const MoritaArm& arm, int n_elements,
                                                            const MoritaSensors& sensors = {})
{
  return assemble_morita(arm, MoritaDiscretizationOptions(n_elements), sensors);
}

}  // namespace flexarm::models::morita2002
