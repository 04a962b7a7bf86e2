#pragma once
/// @file Compile-time sizes of a 1-D element, read generically by assembly, and the two
/// interfaces every beam element and every torsion element has.
#include <type_traits>
#include <utility>

#include "flexarm/fe/section.hpp"

namespace flexarm::fe {

/// Reads the sizes and matrix types from the element type. Specialise to adapt a type
/// you cannot edit.
template <class Element>
struct ElementTraits {
  static constexpr int n_nodes = Element::n_nodes;
  static constexpr int n_dofs_per_node = Element::n_dofs_per_node;
  static constexpr int n_dofs = Element::n_dofs;
  using Scalar = typename Element::Scalar;
  using Matrix = typename Element::Matrix;
  using Vector = typename Element::Vector;
};

/// An element provides n_nodes, n_dofs_per_node, n_dofs, Matrix, Vector, shape(x),
/// mass() and stiffness().
template <class E, class = void>
struct is_element : std::false_type {
};

template <class E>
struct is_element<
    E, std::void_t<decltype(E::n_nodes), decltype(E::n_dofs_per_node), decltype(std::declval<const E&>().shape(0.0)),
                   decltype(std::declval<const E&>().stiffness()), decltype(std::declval<const E&>().mass())>>
    : std::bool_constant<std::is_same_v<decltype(std::declval<const E&>().stiffness()), typename E::Matrix> &&
                         std::is_same_v<decltype(std::declval<const E&>().mass()), typename E::Matrix>> {
};

template <class E>
inline constexpr bool is_element_v = is_element<E>::value;

namespace detail {
/// Whether E is built as `E{h, section}` and keeps them as the members `length` and `section`.
template <class E, class Section, class = void>
struct built_from : std::false_type {
};
template <class E, class Section>
struct built_from<E, Section,
                  std::void_t<decltype(E{std::declval<typename E::Scalar>(), std::declval<Section>()}),
                              decltype(std::declval<const E&>().length)>>
    : std::is_same<decltype(std::declval<const E&>().section), Section> {
};

/// Whether `F` is E::Vector: every field below is a row of coefficients on the local dofs.
template <class E, class F>
inline constexpr bool is_field_v = std::is_same_v<F, typename E::Vector>;
}  // namespace detail

/// A beam element (planar bending): an element built as `E{h, section}` from its length h [m]
/// and a BeamSection, which it keeps as the members `length` and `section`, with local dofs
/// (w, θ) node by node, nodes equally spaced from x = 0 to h in dof order, θ the slope w'
/// (Euler–Bernoulli) or the section rotation ψ (Timoshenko). Every field is a row of
/// coefficients on those dofs, f(x) = field(x)ᵀ a, for 0 ≤ x ≤ h:
///   shape(x)              w, the transverse displacement [m]
///   rotation_shape(x)     θ [rad]
///   curvature_shape(x)    θ' = w'' or ψ' [1/m]
///   moment_shape(x)       the bending moment M = EI θ' [N·m]
///   shear_force_shape(x)  the shear force Q = −dM/dx as the element's stiffness sees it [N]
///                         (−EI w''' on an Euler–Bernoulli element, κGA γ on a Timoshenko one)
/// and rotary_inertia(), the ρI [kg·m] its mass carries (0 where the theory neglects it). A
/// beam element with these is assembled, read and contract-tested by the generic code.
template <class E, class = void>
struct is_beam_element : std::false_type {
};

template <class E>
struct is_beam_element<E, std::void_t<decltype(std::declval<const E&>().rotation_shape(0.0)),
                                      decltype(std::declval<const E&>().curvature_shape(0.0)),
                                      decltype(std::declval<const E&>().moment_shape(0.0)),
                                      decltype(std::declval<const E&>().shear_force_shape(0.0)),
                                      decltype(std::declval<const E&>().rotary_inertia())>>
    : std::bool_constant<is_element<E>::value && E::n_dofs_per_node == 2 &&
                         detail::built_from<E, BeamSection<typename E::Scalar>>::value &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().shape(0.0))> &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().rotation_shape(0.0))> &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().curvature_shape(0.0))> &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().moment_shape(0.0))> &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().shear_force_shape(0.0))>> {
};

template <class E>
inline constexpr bool is_beam_element_v = is_beam_element<E>::value;

/// A torsion element: an element built as `E{h, section}` from its length h [m] and a
/// TorsionSection, kept as `length` and `section`, with one dof per node, the twist φ [rad],
/// nodes equally spaced from x = 0 to h in dof order. Its fields, for 0 ≤ x ≤ h:
///   shape(x)             φ [rad]
///   twist_rate_shape(x)  φ' [rad/m]
///   torque_shape(x)      the twisting moment T = GJ φ' [N·m]
template <class E, class = void>
struct is_torsion_element : std::false_type {
};

template <class E>
struct is_torsion_element<E, std::void_t<decltype(std::declval<const E&>().twist_rate_shape(0.0)),
                                         decltype(std::declval<const E&>().torque_shape(0.0))>>
    : std::bool_constant<is_element<E>::value && E::n_dofs_per_node == 1 &&
                         detail::built_from<E, TorsionSection<typename E::Scalar>>::value &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().shape(0.0))> &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().twist_rate_shape(0.0))> &&
                         detail::is_field_v<E, decltype(std::declval<const E&>().torque_shape(0.0))>> {
};

template <class E>
inline constexpr bool is_torsion_element_v = is_torsion_element<E>::value;

}  // namespace flexarm::fe
