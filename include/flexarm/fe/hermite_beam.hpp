#pragma once
/// @file Euler–Bernoulli beam element with cubic Hermite shape functions.
#include <Eigen/Core>

#include "flexarm/fe/quadrature.hpp"
#include "flexarm/fe/section.hpp"

namespace flexarm::fe {

/// Planar Euler–Bernoulli bending element of length h on a BeamSection, of which it reads the
/// bending stiffness EI and the mass per length ρ = ρA (no shear deformation, no rotary
/// inertia: the κGA → ∞, ρI = 0 limit). A beam element (element_traits.hpp).
///
/// Local dofs, in this order: (w_a, w'_a, w_b, w'_b), w the transverse displacement [m],
/// w' = dw/dx [rad]. With ξ = x/h the shape functions are
/// N₁ = 1 − 3ξ² + 2ξ³, N₂ = h(ξ − 2ξ² + ξ³), N₃ = 3ξ² − 2ξ³, N₄ = h(ξ³ − ξ²),
/// and the matrices are the exact integrals K = ∫EI N''ᵀN'' dx, M = ∫ρ NᵀN dx.
/// Static nodal values are exact for polynomial loads up to cubic deflection.
///
/// \code
///   const HermiteBeam<double> e{0.1, {EI, 0.0, rho, 0.0}};  // h = 0.1 m
///   const double root_moment = e.moment_shape(0.0).dot(a);  // EI w''(0) for element dofs a
/// \endcode
template <class ScalarType = double>
struct HermiteBeam {
  using Scalar = ScalarType;
  static constexpr int n_nodes = 2;
  static constexpr int n_dofs_per_node = 2;
  static constexpr int n_dofs = n_nodes * n_dofs_per_node;
  using Matrix = Eigen::Matrix<Scalar, n_dofs, n_dofs>;
  using Vector = Eigen::Matrix<Scalar, n_dofs, 1>;

  Scalar length;                ///< h [m], > 0
  BeamSection<Scalar> section;  ///< EI and ρA are read; κGA and ρI are not (see above)

  /// Shape function values N(x), 0 ≤ x ≤ h.
  [[nodiscard]] Vector shape(Scalar x) const
  {
    const Scalar h = length, s = x / h;
    return Vector(1 - 3 * s * s + 2 * s * s * s, h * (s - 2 * s * s + s * s * s), 3 * s * s - 2 * s * s * s,
                  h * (s * s * s - s * s));
  }

  /// Slopes N'(x): w'(x) = N'(x)ᵀ a, the rotation of an Euler–Bernoulli section.
  [[nodiscard]] Vector rotation_shape(Scalar x) const
  {
    const Scalar h = length, s = x / h;
    return Vector((-6 * s + 6 * s * s) / h, 1 - 4 * s + 3 * s * s, (6 * s - 6 * s * s) / h, 3 * s * s - 2 * s);
  }

  /// Curvatures N''(x): w''(x) = N''(x)ᵀ a for element dofs a.
  [[nodiscard]] Vector curvature_shape(Scalar x) const
  {
    const Scalar h = length, s = x / h;
    return Vector((-6 + 12 * s) / (h * h), (-4 + 6 * s) / h, (6 - 12 * s) / (h * h), (-2 + 6 * s) / h);
  }

  /// The bending moment EI w''(x).
  [[nodiscard]] Vector moment_shape(Scalar x) const { return Vector(section.EI * curvature_shape(x)); }

  /// The shear force −EI w''' (constant on the element): −EI N''' with
  /// N''' = (12/h³, 6/h², −12/h³, 6/h²).
  [[nodiscard]] Vector shear_force_shape(Scalar) const
  {
    const Scalar h = length;
    return Vector(-section.EI * Vector(12 / (h * h * h), 6 / (h * h), -12 / (h * h * h), 6 / (h * h)));
  }

  /// 0: the Euler–Bernoulli mass has no rotary inertia.
  [[nodiscard]] Scalar rotary_inertia() const { return Scalar(0); }

  [[nodiscard]] Matrix stiffness() const
  {
    const Scalar h = length;
    Matrix K;
    // clang-format off
    K << 12,     6 * h,     -12,     6 * h,
         6 * h,  4 * h * h, -6 * h,  2 * h * h,
        -12,    -6 * h,      12,    -6 * h,
         6 * h,  2 * h * h, -6 * h,  4 * h * h;
    // clang-format on
    return (section.EI / (h * h * h)) * K;
  }

  /// Consistent mass ρh/420 · [...].
  [[nodiscard]] Matrix mass() const
  {
    const Scalar h = length;
    Matrix M;
    // clang-format off
    M << 156,     22 * h,     54,     -13 * h,
         22 * h,  4 * h * h,  13 * h, -3 * h * h,
         54,      13 * h,     156,    -22 * h,
        -13 * h, -3 * h * h, -22 * h,  4 * h * h;
    // clang-format on
    return (section.rhoA * h / 420) * M;
  }

  /// ∫ρ (r₀ + x) N(x) dx: the coupling of a rigid hub rotation (transverse velocity r·θ̇ at
  /// radius r) with the element dofs, for an element starting at radius r₀ [m].
  /// The integrand is quartic, so the 3-point Gauss rule is exact.
  [[nodiscard]] Vector first_moment(Scalar r0) const
  {
    return integrate<Vector, GaussLegendre<Scalar, 3>>(
        length, [&](Scalar x) -> Vector { return (section.rhoA * (r0 + x)) * shape(x); });
  }
};

}  // namespace flexarm::fe
