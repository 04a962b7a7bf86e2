#pragma once
/// @file Physical parameters of the Endo–Sasaki–Matsuno arm: a Timoshenko beam clamped on a
/// rotary motor that rides a linear slider, with a point mass at the tip.

namespace flexarm::models::endo {

/// The arm of Endo, Sasaki and Matsuno (Section II.A, Fig. 1). The beam moves in the plane of
/// the slider: w(x) is the transverse displacement and φ(x) the rotation of the cross section
/// in the frame that translates with the slider (s) and rotates with the motor (θ); the tip
/// point mass is held on the surface: lθ + w(l) + s = 0. The section enters only through
/// EI = E·I and K = κ·G·A.
struct EndoArm {
  double length = 0.0;                     ///< l [m], > 0
  double mass_per_length = 0.0;            ///< ρ [kg/m], > 0
  double rotary_inertia_per_length = 0.0;  ///< I_ρ [kg·m], > 0
  double youngs_modulus = 0.0;             ///< E [Pa], > 0
  double shear_modulus = 0.0;              ///< G [Pa], > 0
  double area = 0.0;                       ///< A [m²], > 0
  double second_moment = 0.0;              ///< I [m⁴], > 0
  double shear_coefficient = 0.0;          ///< κ [-], > 0
  double slider_mass = 0.0;                ///< M [kg], > 0
  double motor_inertia = 0.0;              ///< J [kg·m²], > 0
  double tip_mass = 0.0;                   ///< m [kg], ≥ 0

  [[nodiscard]] double bending_stiffness() const { return youngs_modulus * second_moment; }          ///< EI [N·m²]
  [[nodiscard]] double shear_stiffness() const { return shear_coefficient * shear_modulus * area; }  ///< K = κGA [N]
};

/// The beam of Endo et al., Section V (an aluminium tube: l = 1 m, ρ = 2.54 kg/m,
/// I_ρ = 2.83e-2 kg·m, A = 9.39e-4 m², I = 1.05e-5 m⁴, E = 69 GPa, G = 25.7 GPa, κ = 0.89).
/// The paper gives no slider mass, motor inertia or tip mass; flexarm's choices (docs/models.md)
/// are M = 5 kg, J = 0.5 kg·m², m = 0.5 kg: with gains given as the paper's k_i the closed
/// loop does not depend on M and J (tests/models/endo/model.test.cpp shows it).
[[nodiscard]] inline EndoArm endo_arm()
{
  EndoArm a;
  a.length = 1.0;
  a.mass_per_length = 2.54;
  a.rotary_inertia_per_length = 2.83e-2;
  a.youngs_modulus = 69.0e9;
  a.shear_modulus = 2.57e10;
  a.area = 9.39e-4;
  a.second_moment = 1.05e-5;
  a.shear_coefficient = 0.89;
  a.slider_mass = 5.0;
  a.motor_inertia = 0.5;
  a.tip_mass = 0.5;
  return a;
}

}  // namespace flexarm::models::endo
