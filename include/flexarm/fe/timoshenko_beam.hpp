#pragma once
/// @file Timoshenko beam elements, free of shear locking: linear interpolation with one-point
/// shear integration, and the interdependent-interpolation element with exact static
/// stiffness.
#include <Eigen/Core>

#include "flexarm/fe/quadrature.hpp"
#include "flexarm/fe/section.hpp"

namespace flexarm::fe {

/// What both Timoshenko elements share: two nodes with dofs (w, ψ), so local dofs
/// (w_a, ψ_a, w_b, ψ_b); the section (BeamSection: strain energy ½∫(EI ψ'² + κGA γ²) dx,
/// γ = w' − ψ, kinetic energy ½∫(ρA ẇ² + ρI ψ̇²) dx); the fields that follow from the
/// derived element's curvature_shape (ψ') and rotation_shape (ψ); and the consistent
/// mass ∫(ρA NᵀN + ρI N_ψᵀN_ψ) dx of the element's own shape functions, by a Gauss rule with
/// `mass_points` points (exact for its polynomial degree). Both are beam elements
/// (element_traits.hpp), built as `E{h, section}`.
template <class Derived, class ScalarType, int mass_points>
struct TimoshenkoElement {
  using Scalar = ScalarType;
  static constexpr int n_nodes = 2;
  static constexpr int n_dofs_per_node = 2;
  static constexpr int n_dofs = n_nodes * n_dofs_per_node;
  using Matrix = Eigen::Matrix<Scalar, n_dofs, n_dofs>;
  using Vector = Eigen::Matrix<Scalar, n_dofs, 1>;

  Scalar length;  ///< h [m], > 0
  BeamSection<Scalar> section;

  /// The bending moment EI ψ'(x).
  [[nodiscard]] Vector moment_shape(Scalar x) const
  {
    return Vector(section.EI * static_cast<const Derived&>(*this).curvature_shape(x));
  }
  /// ρI: the section's rotary inertia, which the mass carries.
  [[nodiscard]] Scalar rotary_inertia() const { return section.rhoI; }

  [[nodiscard]] Matrix mass() const
  {
    const auto& self = static_cast<const Derived&>(*this);
    return integrate<Matrix, GaussLegendre<Scalar, mass_points>>(length, [&](Scalar x) -> Matrix {
      const Vector n = self.shape(x), r = self.rotation_shape(x);
      return section.rhoA * n * n.transpose() + section.rhoI * r * r.transpose();
    });
  }
};

/// Two-node element with linear w and ψ. Full integration of the shear energy would lock
/// (a linear ψ cannot match a linear w' with γ = 0 unless ψ is constant, so slender beams
/// come out far too stiff); one-point (midpoint) integration of the shear term removes that:
/// the element then converges to the Euler–Bernoulli answer as κGA → ∞ at any h, with
/// errors O(h²). Bending and the consistent mass are integrated exactly.
template <class ScalarType = double>
struct TimoshenkoLinearBeam : TimoshenkoElement<TimoshenkoLinearBeam<ScalarType>, ScalarType, 3> {
  using Base = TimoshenkoElement<TimoshenkoLinearBeam<ScalarType>, ScalarType, 3>;
  using typename Base::Matrix, typename Base::Scalar, typename Base::Vector;
  using Base::length, Base::section;

  /// w(x) = shape(x)ᵀ a.
  [[nodiscard]] Vector shape(Scalar x) const
  {
    const Scalar s = x / length;
    return Vector(1 - s, 0, s, 0);
  }
  /// ψ(x) = rotation_shape(x)ᵀ a.
  [[nodiscard]] Vector rotation_shape(Scalar x) const
  {
    const Scalar s = x / length;
    return Vector(0, 1 - s, 0, s);
  }
  /// ψ'(x) (constant): the curvature.
  [[nodiscard]] Vector curvature_shape(Scalar) const { return Vector(0, -1 / length, 0, 1 / length); }
  /// γ(x) = w' − ψ.
  [[nodiscard]] Vector shear_shape(Scalar x) const { return Vector(-1 / length, 0, 1 / length, 0) - rotation_shape(x); }
  /// The shear force κGA γ(h/2) at every x: the one point where the stiffness sees the shear.
  [[nodiscard]] Vector shear_force_shape(Scalar) const { return section.kGA * shear_shape(length / 2); }

  [[nodiscard]] Matrix stiffness() const
  {
    const Scalar h = length;
    const Vector c = curvature_shape(0), g = shear_shape(h / 2);  // the one shear point
    return (section.EI * h) * c * c.transpose() + (section.kGA * h) * g * g.transpose();
  }
};

/// Two-node element with interdependent interpolation (cubic w, quadratic ψ, tied so that the
/// shear strain is constant and the curvature linear along the element): the homogeneous
/// solutions of the static Timoshenko equations, so its stiffness is the exact static
/// stiffness and static nodal values under nodal loads are exact for any h and any κGA,
/// including the Euler–Bernoulli limit (no locking; φ = 12EI/(κGA h²) → 0 gives the Hermite
/// element). With ξ = x/h and μ = 1/(1 + φ):
///
///     w:  μ(2ξ³ − 3ξ² − φξ + 1 + φ),  μh(ξ³ − (2 + φ/2)ξ² + (1 + φ/2)ξ),
///         −μ(2ξ³ − 3ξ² − φξ),          μh(ξ³ − (1 − φ/2)ξ² − (φ/2)ξ)
///     ψ:  (6μ/h)(ξ² − ξ),  μ(3ξ² − (4 + φ)ξ + 1 + φ),  −(6μ/h)(ξ² − ξ),  μ(3ξ² − (2 − φ)ξ)
///
/// K = EI/((1 + φ)h³) [12, 6h, −12, 6h; 6h, (4 + φ)h², −6h, (2 − φ)h²; …] in closed form; the
/// consistent mass from the same functions by 4-point Gauss (exact: degree 6).
template <class ScalarType = double>
struct TimoshenkoExactBeam : TimoshenkoElement<TimoshenkoExactBeam<ScalarType>, ScalarType, 4> {
  using Base = TimoshenkoElement<TimoshenkoExactBeam<ScalarType>, ScalarType, 4>;
  using typename Base::Matrix, typename Base::Scalar, typename Base::Vector;
  using Base::length, Base::section;

  /// φ = 12EI/(κGA h²): the ratio of shear to bending flexibility of the element.
  [[nodiscard]] Scalar shear_ratio() const { return 12 * section.EI / (section.kGA * length * length); }

  [[nodiscard]] Vector shape(Scalar x) const
  {
    const Scalar h = length, s = x / h, p = shear_ratio(), mu = 1 / (1 + p);
    return mu * Vector(2 * s * s * s - 3 * s * s - p * s + 1 + p,
                       h * (s * s * s - (2 + p / 2) * s * s + (1 + p / 2) * s), -(2 * s * s * s - 3 * s * s - p * s),
                       h * (s * s * s - (1 - p / 2) * s * s - (p / 2) * s));
  }
  [[nodiscard]] Vector rotation_shape(Scalar x) const
  {
    const Scalar h = length, s = x / h, p = shear_ratio(), mu = 1 / (1 + p);
    return mu *
           Vector(6 * (s * s - s) / h, 3 * s * s - (4 + p) * s + 1 + p, -6 * (s * s - s) / h, 3 * s * s - (2 - p) * s);
  }
  /// ψ'(x), linear.
  [[nodiscard]] Vector curvature_shape(Scalar x) const
  {
    const Scalar h = length, s = x / h, p = shear_ratio(), mu = 1 / (1 + p);
    return (mu / h) * Vector(6 * (2 * s - 1) / h, 6 * s - (4 + p), -6 * (2 * s - 1) / h, 6 * s - (2 - p));
  }
  /// γ = w' − ψ, constant: −(φμ/h)(1, h/2, −1, h/2).
  [[nodiscard]] Vector shear_shape(Scalar) const
  {
    const Scalar h = length, p = shear_ratio(), mu = 1 / (1 + p);
    return (-p * mu / h) * Vector(1, h / 2, -1, h / 2);
  }
  /// The shear force κGA γ (constant).
  [[nodiscard]] Vector shear_force_shape(Scalar x) const { return section.kGA * shear_shape(x); }

  [[nodiscard]] Matrix stiffness() const
  {
    const Scalar h = length, p = shear_ratio();
    Matrix K;
    // clang-format off
    K << 12,     6 * h,            -12,    6 * h,
         6 * h,  (4 + p) * h * h,  -6 * h, (2 - p) * h * h,
        -12,    -6 * h,             12,   -6 * h,
         6 * h,  (2 - p) * h * h,  -6 * h, (4 + p) * h * h;
    // clang-format on
    return (section.EI / ((1 + p) * h * h * h)) * K;
  }
};

}  // namespace flexarm::fe
