#pragma once
/// @file Quadratic (three-node) torsion element.
#include <Eigen/Core>

#include "flexarm/fe/section.hpp"

namespace flexarm::fe {

/// Torsion element of length h on a TorsionSection (GJ, ρκ²), a torsion element
/// (element_traits.hpp) like TorsionBar, with nodes at x = 0, h/2, h and Lagrange shape functions
/// N = ((1 − ξ)(1 − 2ξ), 4ξ(1 − ξ), ξ(2ξ − 1)), ξ = x/h. Local dofs (φ_a, φ_m, φ_b) [rad].
/// K = GJ/(3h) [7 −8 1; −8 16 −8; 1 −8 7],  M = ρκ²h/30 [4 2 −1; 2 16 2; −1 2 4].
/// Its frequencies converge like h⁴ (the two-node bar's like h²); the arm's torsion modes
/// are so stiff next to the tip inertia that this decides how fast the contact force
/// converges (docs/validation.md).
template <class ScalarType = double>
struct QuadraticTorsionBar {
  using Scalar = ScalarType;
  static constexpr int n_nodes = 3;
  static constexpr int n_dofs_per_node = 1;
  static constexpr int n_dofs = n_nodes * n_dofs_per_node;
  using Matrix = Eigen::Matrix<Scalar, n_dofs, n_dofs>;
  using Vector = Eigen::Matrix<Scalar, n_dofs, 1>;

  Scalar length;                   ///< h [m], > 0
  TorsionSection<Scalar> section;  ///< GJ, ρκ²

  [[nodiscard]] Vector shape(Scalar x) const
  {
    const Scalar s = x / length;
    return Vector((1 - s) * (1 - 2 * s), 4 * s * (1 - s), s * (2 * s - 1));
  }
  /// dN/dx at x: φ'(x) = N'(x)ᵀ b.
  [[nodiscard]] Vector twist_rate_shape(Scalar x) const
  {
    const Scalar s = x / length;
    return Vector(4 * s - 3, 4 - 8 * s, 4 * s - 1) / length;
  }
  /// The twisting moment GJ φ'(x).
  [[nodiscard]] Vector torque_shape(Scalar x) const { return Vector(section.GJ * twist_rate_shape(x)); }

  [[nodiscard]] Matrix stiffness() const
  {
    Matrix K;
    K << 7, -8, 1, -8, 16, -8, 1, -8, 7;
    return (section.GJ / (3 * length)) * K;
  }

  [[nodiscard]] Matrix mass() const
  {
    Matrix M;
    M << 4, 2, -1, 2, 16, 2, -1, 2, 4;
    return (section.rho_kappa2 * length / 30) * M;
  }
};

}  // namespace flexarm::fe
