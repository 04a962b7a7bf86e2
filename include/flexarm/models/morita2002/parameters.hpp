#pragma once
/// @file Physical parameters of the Morita et al. (2002) arm: motor, uniform arm, rigid tip body.
#include "flexarm/models/arm/description.hpp"

namespace flexarm::models::morita2002 {

/// Rigid body at the arm tip (Morita Fig. 1): arm::TipBody. Offsets are measured from the
/// tip O₂ along the Z₂ axis: the body's centre of gravity Q at e_z, the contact point R at l_z.
using TipBody = arm::TipBody;

/// One-link arm clamped on a motor shaft, bending (Euler–Bernoulli) and torsion, rigid tip
/// body, tip point R held on the surface Y = 0 (Morita eq. (4): Lθ − w_E − l_z φ_E = 0).
struct MoritaArm {
  double length = 0.0;                        ///< L [m], > 0
  double mass_per_length = 0.0;               ///< ρ [kg/m], > 0
  double torsional_inertia_per_length = 0.0;  ///< ρκ² [kg·m], > 0
  double bending_stiffness = 0.0;             ///< EI [N·m²], > 0
  double torsional_stiffness = 0.0;           ///< GJ [N·m²], > 0
  double motor_inertia = 0.0;                 ///< J_m [kg·m²], > 0
  TipBody tip;
  /// For a Timoshenko bending beam only (discretization.beam: timoshenko): κGA [N], > 0, and
  /// the sections' rotary inertia ρI [kg·m], ≥ 0 (Morita's Euler–Bernoulli arm has neither).
  double shear_stiffness = 0.0;
  double rotary_inertia_per_length = 0.0;
};

/// The arm of Morita et al. (2002), Section 5 (the parameters of data/morita2002/*.yaml).
[[nodiscard]] inline MoritaArm morita2002_arm()
{
  MoritaArm a;
  a.length = 0.85;
  a.mass_per_length = 0.307;
  a.torsional_inertia_per_length = 4.11e-5;
  a.bending_stiffness = 5.43;
  a.torsional_stiffness = 7.61;
  a.motor_inertia = 0.137;
  a.tip = {1.34, 4.50e-3, -0.05, 0.13};
  return a;
}

}  // namespace flexarm::models::morita2002
