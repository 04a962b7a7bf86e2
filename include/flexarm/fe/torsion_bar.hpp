#pragma once
/// @file Linear torsion element.
#include <Eigen/Core>

namespace flexarm::fe {

/// Two-node torsion element of length h, torsional stiffness GJ and polar mass moment of
/// inertia per length ρκ². Local dofs (φ_a, φ_b) [rad], linear shape functions
/// N = (1 − x/h, x/h). K = GJ/h [1 −1; −1 1], consistent M = ρκ²h/6 [2 1; 1 2].
template <class ScalarType = double>
struct TorsionBar {
  using Scalar = ScalarType;
  static constexpr int n_nodes = 2;
  static constexpr int n_dofs_per_node = 1;
  static constexpr int n_dofs = n_nodes * n_dofs_per_node;
  using Matrix = Eigen::Matrix<Scalar, n_dofs, n_dofs>;
  using Vector = Eigen::Matrix<Scalar, n_dofs, 1>;

  Scalar length;      ///< h [m], > 0
  Scalar GJ;          ///< torsional stiffness [N·m²]
  Scalar rho_kappa2;  ///< polar mass moment of inertia per length [kg·m]

  [[nodiscard]] Vector shape(Scalar x) const { return Vector(1 - x / length, x / length); }
  /// dN/dx: φ'(x) = N'ᵀ b.
  [[nodiscard]] Vector shape_d1() const { return Vector(-1 / length, 1 / length); }

  [[nodiscard]] Matrix stiffness() const
  {
    Matrix K;
    K << 1, -1, -1, 1;
    return (GJ / length) * K;
  }

  [[nodiscard]] Matrix mass() const
  {
    Matrix M;
    M << 2, 1, 1, 2;
    return (rho_kappa2 * length / 6) * M;
  }
};

}  // namespace flexarm::fe
