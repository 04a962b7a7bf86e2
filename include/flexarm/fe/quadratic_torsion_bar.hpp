#pragma once
/// @file Quadratic (three-node) torsion element.
#include <Eigen/Core>

namespace flexarm::fe {

/// Torsion element of length h with nodes at x = 0, h/2, h and Lagrange shape functions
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

  Scalar length;      ///< h [m], > 0
  Scalar GJ;          ///< torsional stiffness [N·m²]
  Scalar rho_kappa2;  ///< polar mass moment of inertia per length [kg·m]

  [[nodiscard]] Vector shape(Scalar x) const
  {
    const Scalar s = x / length;
    return Vector((1 - s) * (1 - 2 * s), 4 * s * (1 - s), s * (2 * s - 1));
  }
  /// dN/dx at x: φ'(x) = N'(x)ᵀ b.
  [[nodiscard]] Vector shape_d1(Scalar x) const
  {
    const Scalar s = x / length;
    return Vector(4 * s - 3, 4 - 8 * s, 4 * s - 1) / length;
  }

  [[nodiscard]] Matrix stiffness() const
  {
    Matrix K;
    K << 7, -8, 1, -8, 16, -8, 1, -8, 7;
    return (GJ / (3 * length)) * K;
  }

  [[nodiscard]] Matrix mass() const
  {
    Matrix M;
    M << 4, 2, -1, 2, 16, 2, -1, 2, 4;
    return (rho_kappa2 * length / 30) * M;
  }
};

}  // namespace flexarm::fe
