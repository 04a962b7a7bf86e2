#pragma once
/// @file Linear torsion element.
#include <Eigen/Core>

#include "flexarm/fe/section.hpp"

namespace flexarm::fe {

/// Two-node torsion element of length h on a TorsionSection (torsional stiffness GJ, polar
/// mass moment of inertia per length ρκ²). Local dofs (φ_a, φ_b) [rad], linear shape
/// functions N = (1 − x/h, x/h). K = GJ/h [1 −1; −1 1], consistent M = ρκ²h/6 [2 1; 1 2].
/// A torsion element (element_traits.hpp), built as `TorsionBar<>{h, {GJ, rho_kappa2}}`.
template <class ScalarType = double>
struct TorsionBar {
  using Scalar = ScalarType;
  static constexpr int n_nodes = 2;
  static constexpr int n_dofs_per_node = 1;
  static constexpr int n_dofs = n_nodes * n_dofs_per_node;
  using Matrix = Eigen::Matrix<Scalar, n_dofs, n_dofs>;
  using Vector = Eigen::Matrix<Scalar, n_dofs, 1>;

  Scalar length;                   ///< h [m], > 0
  TorsionSection<Scalar> section;  ///< GJ, ρκ²

  [[nodiscard]] Vector shape(Scalar x) const { return Vector(1 - x / length, x / length); }
  /// dN/dx (constant on the element): φ'(x) = N'ᵀ b.
  [[nodiscard]] Vector twist_rate_shape(Scalar) const { return Vector(-1 / length, 1 / length); }
  /// The twisting moment GJ φ'(x).
  [[nodiscard]] Vector torque_shape(Scalar x) const { return Vector(section.GJ * twist_rate_shape(x)); }

  [[nodiscard]] Matrix stiffness() const
  {
    Matrix K;
    K << 1, -1, -1, 1;
    return (section.GJ / length) * K;
  }

  [[nodiscard]] Matrix mass() const
  {
    Matrix M;
    M << 2, 1, 1, 2;
    return (section.rho_kappa2 * length / 6) * M;
  }
};

}  // namespace flexarm::fe
