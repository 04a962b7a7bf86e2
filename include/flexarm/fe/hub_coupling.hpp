#pragma once
/// @file How a rigid hub motion couples with a beam element's dofs through the kinetic energy.
#include <type_traits>
#include <utility>

#include "flexarm/fe/quadrature.hpp"

namespace flexarm::fe {

/// Whether an element has a rotation field (rotation_shape): the Timoshenko elements do.
template <class Beam, class = void>
struct has_rotation_field : std::false_type {};
template <class Beam>
struct has_rotation_field<Beam, std::void_t<decltype(std::declval<const Beam&>().rotation_shape(0.0))>>
    : std::true_type {};

/// The element integrals of ½∫ρ(x θ̇ + ṡ ± ẇ)² + ½∫ρI(θ̇ ± ψ̇)² that couple a hub translation s
/// and rotation θ with the element's dofs, for an element starting at radius x₀:
///   by_translation = ∫ρ N_w dx,   by_rotation = ∫ρ(x₀ + x) N_w dx + ∫ρI N_ψ dx,
/// exact by 4-point Gauss (N_w cubic at most, times x). `rotary_inertia` ρI needs an element
/// with a rotation field (rotation_shape, the Timoshenko elements); pass 0 for the
/// Euler–Bernoulli element, which has none.
template <class Beam>
struct HubCoupling {
  typename Beam::Vector by_translation;
  typename Beam::Vector first_moment;  ///< ∫ρ x N_w dx from the element's own left node
  typename Beam::Vector section_turn;  ///< ∫ρI N_ψ dx

  HubCoupling(const Beam& beam, double mass_per_length, double rotary_inertia)
  {
    using Vector = typename Beam::Vector;
    using Rule = GaussLegendre<double, 4>;
    const double h = beam.length;
    by_translation = integrate<Vector, Rule>(h, [&](double x) -> Vector { return mass_per_length * beam.shape(x); });
    first_moment = integrate<Vector, Rule>(h, [&](double x) -> Vector { return mass_per_length * x * beam.shape(x); });
    section_turn = Vector::Zero();
    if constexpr (has_rotation_field<Beam>::value)
      if (rotary_inertia != 0.0)
        section_turn = integrate<Vector, Rule>(h, [&](double x) -> Vector { return rotary_inertia * beam.rotation_shape(x); });
  }

  /// ∂T/∂(θ̇ ∂q̇_e) of an element starting at radius x₀.
  [[nodiscard]] typename Beam::Vector by_rotation(double x0) const
  {
    return first_moment + x0 * by_translation + section_turn;
  }
};

}  // namespace flexarm::fe
