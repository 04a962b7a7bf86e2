#pragma once
/// @file How a rigid hub motion couples with a beam element's dofs through the kinetic energy.
#include "flexarm/fe/element_traits.hpp"
#include "flexarm/fe/quadrature.hpp"

namespace flexarm::fe {

/// The element integrals of ½∫ρ(x θ̇ + ṡ ± ẇ)² + ½∫ρI(θ̇ ± ψ̇)² that couple a hub translation s
/// and rotation θ with the element's dofs, for an element starting at radius x₀:
///   by_translation = ∫ρ N_w dx,   by_rotation = ∫ρ(x₀ + x) N_w dx + ∫ρI N_ψ dx,
/// exact by 4-point Gauss (N_w cubic at most, times x), with ρ = section.rhoA, N_w = shape,
/// N_ψ = rotation_shape and ρI = rotary_inertia() of the beam element (0 on the
/// Euler–Bernoulli element, which neglects it).
template <class Beam>
struct HubCoupling {
  static_assert(is_beam_element_v<Beam>, "HubCoupling needs a beam element: see flexarm/fe/element_traits.hpp");
  typename Beam::Vector by_translation;
  typename Beam::Vector first_moment;  ///< ∫ρ x N_w dx from the element's own left node
  typename Beam::Vector section_turn;  ///< ∫ρI N_ψ dx

  explicit HubCoupling(const Beam& beam)
  {
    using Vector = typename Beam::Vector;
    using Rule = GaussLegendre<double, 4>;
    const double h = beam.length, mass_per_length = beam.section.rhoA, rotary_inertia = beam.rotary_inertia();
    by_translation = integrate<Vector, Rule>(h, [&](double x) -> Vector { return mass_per_length * beam.shape(x); });
    first_moment = integrate<Vector, Rule>(h, [&](double x) -> Vector { return mass_per_length * x * beam.shape(x); });
    section_turn = Vector::Zero();
    if (rotary_inertia != 0.0)
      section_turn =
          integrate<Vector, Rule>(h, [&](double x) -> Vector { return rotary_inertia * beam.rotation_shape(x); });
  }

  /// ∂T/∂(θ̇ ∂q̇_e) of an element starting at radius x₀.
  [[nodiscard]] typename Beam::Vector by_rotation(double x0) const
  {
    return first_moment + x0 * by_translation + section_turn;
  }
};

}  // namespace flexarm::fe
