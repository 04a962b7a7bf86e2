#pragma once
/// @file Compile-time sizes of a 1-D beam element, read generically by assembly.
#include <type_traits>
#include <utility>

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
struct is_element : std::false_type {};

template <class E>
struct is_element<E, std::void_t<decltype(E::n_nodes), decltype(E::n_dofs_per_node),
                                 decltype(std::declval<const E&>().shape(0.0)),
                                 decltype(std::declval<const E&>().stiffness()),
                                 decltype(std::declval<const E&>().mass())>>
    : std::bool_constant<
          std::is_same_v<decltype(std::declval<const E&>().stiffness()), typename E::Matrix> &&
          std::is_same_v<decltype(std::declval<const E&>().mass()), typename E::Matrix>> {};

template <class E>
inline constexpr bool is_element_v = is_element<E>::value;

}  // namespace flexarm::fe
