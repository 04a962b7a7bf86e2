#pragma once
/// @file A uniform beam's section constants from its geometry — a rectangle or a round tube —
/// and an isotropic material's Poisson ratio (docs/config.md, "An arm from geometry and
/// material"). The arm bends in the plane of its motion, about the axis across it.
#include <cmath>

#include "flexarm/math_constants.hpp"

namespace flexarm::models::arm {

/// The geometry of a cross-section [m].
struct CrossSection {
  enum class Shape { rectangle, tube };
  Shape shape = Shape::rectangle;
  double width = 0.0;           ///< rectangle: b, across the plane of motion
  double thickness = 0.0;       ///< rectangle: h, in the plane of motion (the bending direction)
  double outer_diameter = 0.0;  ///< tube: D
  double inner_diameter = 0.0;  ///< tube: d, 0 ≤ d < D (0: a solid round bar)
};

/// What the beam model needs of a section (multiply by the material's E, G, density).
struct SectionConstants {
  double area = 0.0;               ///< A [m²]
  double second_moment = 0.0;      ///< I about the bending axis [m⁴] (EI, ρI)
  double polar_moment = 0.0;       ///< I_p = I_y + I_z [m⁴]: the torsional inertia per length is density × I_p
  double torsion_constant = 0.0;   ///< St-Venant's J [m⁴] (GJ)
  double shear_coefficient = 0.0;  ///< κ of Timoshenko's shear stiffness κGA, Cowper's
};

/// Poisson's ratio of an isotropic material, ν = E/(2G) − 1.
[[nodiscard]] inline double poisson_ratio(double youngs_modulus, double shear_modulus)
{
  return youngs_modulus / (2.0 * shear_modulus) - 1.0;
}

/// β of a solid rectangle's torsion constant J = β a b³, sides a ≥ b, aspect r = a/b ≥ 1:
/// St-Venant's exact series (Timoshenko & Goodier, Theory of Elasticity, 3rd ed., 1970,
/// torsion of rectangular bars),
///   β = 1/3 − (64/π⁵)(1/r) Σ_{n odd} tanh(nπr/2)/n⁵,
/// summed as Σ 1/n⁵ = (31/32)ζ(5) less Σ (1 − tanh(nπr/2))/n⁵, whose terms fall like
/// e^{−nπr}: exact to round-off in a few terms. β(1) = 0.1406, β(2) = 0.229, β(∞) = 1/3.
[[nodiscard]] inline double rectangle_torsion_factor(double r)
{
  const double zeta5 = 1.03692775514336992633;
  double tail = 0.0;  // Σ (1 − tanh x_n)/n⁵ = Σ 2/(n⁵ (e^{nπr} + 1))
  for (int n = 1; n * pi * r < 60.0; n += 2) tail += 2.0 / (std::pow(double(n), 5) * (std::exp(n * pi * r) + 1.0));
  return 1.0 / 3.0 - 64.0 / std::pow(pi, 5) / r * (31.0 / 32.0 * zeta5 - tail);
}

/// A, I, I_p, J and κ of the section for Poisson's ratio ν. κ is Cowper's (The shear
/// coefficient in Timoshenko's beam theory, J. Appl. Mech. 33, 1966, Table 1): rectangle
/// 10(1 + ν)/(12 + 11ν); hollow circle with m = d/D
/// 6(1 + ν)(1 + m²)² / ((7 + 6ν)(1 + m²)² + (20 + 12ν)m²), which is 6(1 + ν)/(7 + 6ν) for a
/// solid one. A round section's J is its I_p (it does not warp).
[[nodiscard]] inline SectionConstants section_constants(const CrossSection& s, double nu)
{
  SectionConstants c;
  if (s.shape == CrossSection::Shape::rectangle) {
    const double b = s.width, h = s.thickness, a = std::fmax(b, h), t = std::fmin(b, h);
    c.area = b * h;
    c.second_moment = b * h * h * h / 12.0;
    c.polar_moment = b * h * (b * b + h * h) / 12.0;
    c.torsion_constant = rectangle_torsion_factor(a / t) * a * t * t * t;
    c.shear_coefficient = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  } else {
    const double D = s.outer_diameter, d = s.inner_diameter;
    const double D2 = D * D, d2 = d * d, m2 = d2 / D2, p = (1.0 + m2) * (1.0 + m2);
    c.area = pi / 4.0 * (D2 - d2);
    c.second_moment = pi / 64.0 * (D2 - d2) * (D2 + d2);
    c.polar_moment = 2.0 * c.second_moment;
    c.torsion_constant = c.polar_moment;
    c.shear_coefficient = 6.0 * (1.0 + nu) * p / ((7.0 + 6.0 * nu) * p + (20.0 + 12.0 * nu) * m2);
  }
  return c;
}

}  // namespace flexarm::models::arm
