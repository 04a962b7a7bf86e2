#pragma once
/// @file The Endo arm as an instance of the one arm builder (models/arm/discretization.hpp):
/// a Timoshenko beam on a slider and a motor, tip point mass on the surface, w counted along
/// the rotation.
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/endo/parameters.hpp"

namespace flexarm::models::endo {

using arm::Drive;
using arm::HubDrive;

struct EndoDiscretizationOptions {
  int elements = 16;  ///< N ≥ 1
  TimoshenkoVariant element = TimoshenkoVariant::exact;
  RayleighDamping damping;  ///< on the beam's coordinates (not s, θ)
  /// > 0: the model builder projects the arm on s, θ, the contact force's static shape and
  /// this many lowest modes with the hub locked (analysis::craig_bampton_basis); 0: full FE.
  int modes = 0;
  /// ζ ≥ 0 of every locked-hub mode of the modal arm (analysis::modal_damping); modal arm only.
  double modal_ratio = 0.0;
  HubDrive slider;  ///< s
  HubDrive motor;   ///< θ
};

/// Endo's arm in the builder's terms: slider M and motor J with their drives, a Timoshenko
/// beam (EI = E·I, K = κGA, ρ, I_ρ), no torsion, tip point mass m, Deflection::along_rotation
/// (lθ + w(l) + s = 0).
[[nodiscard]] arm::ArmDescription arm_description(const EndoArm& arm, const HubDrive& slider, const HubDrive& motor);

/// Its discretisation in the builder's terms: N elements of the chosen variant, the damping.
[[nodiscard]] arm::ArmDiscretizationOptions arm_options(const EndoDiscretizationOptions& options);

/// arm::assemble_arm of arm_description(arm) with arm_options: the energies of Section II.A,
/// 2E_k = ρ∫(xθ̇ + ẇ + ṡ)² + Jθ̇² + Mṡ² + I_ρ∫(θ̇ + φ̇)² + m(lθ̇ + ẇ(l) + ṡ)²,
/// 2E_p = EI∫φ'² + K∫(φ − w')², on N Timoshenko elements; q = [s, θ, then per node i = 1..N:
/// w_i, φ_i] (dofs.slope() is Endo's φ). Readings: those of arm::assemble_arm, with
/// contact_force = −λ (positive pushes; λ = K[w'(l) − φ(l)] is Endo's multiplier),
/// root_shear = Kγ(0) (Endo's Kw'(0) with φ(0) = 0), root_moment = EIφ'(0),
/// root_shear_reaction = M s̈ − F_s, root_moment_reaction = J θ̈ − τ_m (eq. (1) read
/// backwards), rotation_tip = φ(l). Throws ConfigError for N < 1 or negative damping.
[[nodiscard]] arm::ArmDiscretization assemble_endo(const EndoArm& arm, const EndoDiscretizationOptions& options);

}  // namespace flexarm::models::endo
