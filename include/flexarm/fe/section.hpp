#pragma once
/// @file The cross-section constants every element of a uniform beam is built from: one
/// section for the bending elements, one for the torsion elements (element_traits.hpp).

namespace flexarm::fe {

/// The section constants of a planar beam in bending: bending EI, shear κGA, translational
/// and rotary inertia per length ρA, ρI. Strain energy ½∫(EI ψ'² + κGA γ²) dx with the shear
/// strain γ = w' − ψ (w the transverse displacement, ψ the section rotation); kinetic energy
/// ½∫(ρA ẇ² + ρI ψ̇²) dx. κGA → ∞ is the Euler–Bernoulli beam (γ = 0, ψ = w'). Each element
/// reads what its theory models: the Euler–Bernoulli element (HermiteBeam) only EI and ρA.
template <class Scalar>
struct BeamSection {
  Scalar EI;    ///< bending stiffness [N·m²]
  Scalar kGA;   ///< shear stiffness κGA [N], > 0 (Timoshenko elements)
  Scalar rhoA;  ///< mass per length [kg/m]
  Scalar rhoI;  ///< rotary inertia per length [kg·m] (Timoshenko elements)
};

/// The section constants of St Venant torsion: strain energy ½∫GJ φ'² dx, kinetic energy
/// ½∫ρκ² φ̇² dx, φ the twist.
template <class Scalar>
struct TorsionSection {
  Scalar GJ;          ///< torsional stiffness [N·m²]
  Scalar rho_kappa2;  ///< polar mass moment of inertia per length ρκ² [kg·m]
};

}  // namespace flexarm::fe
