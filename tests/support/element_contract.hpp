#pragma once
// Per-kind data for the element contract in tests/fe/element_contract.test.cpp, read through
// the traits of flexarm/fe/element_traits.hpp: every beam element (fe::is_beam_element_v) and
// every torsion element (fe::is_torsion_element_v) gets its sample, rigid modes and patch
// state from its kind alone, so a new element needs only its entry in that file's
// TEMPLATE_TEST_CASE list.
#include <type_traits>

#include <Eigen/Core>

#include "flexarm/fe/element_traits.hpp"

namespace test_support {

/// The sections every sample element is built from. The constants are arbitrary non-round
/// numbers, so that a misplaced factor cannot cancel. κGA/EI = 3.1e3 /m²: shear flexibility
/// matters at h ~ 0.1 m and is negligible at 2.5 m.
inline constexpr flexarm::fe::BeamSection<double> contract_beam_section{5.43, 1.68e4, 0.307, 2.9e-6};
inline constexpr flexarm::fe::TorsionSection<double> contract_torsion_section{7.61, 4.11e-5};

/// x of node i on an element of length h: nodes are equally spaced from 0 to h in dof order
/// (the traits' convention).
template <class E>
double node_position(int i, double h)
{
  return h * i / (E::n_nodes - 1);
}

/// The element dofs whose node values are `at(x)` (n_dofs_per_node values at node x).
template <class E, class At>
typename E::Vector nodal(double h, At at)
{
  typename E::Vector a;
  for (int i = 0; i < E::n_nodes; ++i)
    a.template segment<E::n_dofs_per_node>(i * E::n_dofs_per_node) = at(node_position<E>(i, h));
  return a;
}

/// What the contract must know about an element type E, from its kind:
///   n_rigid_modes            dimension of the stiffness null space
///   density                  mass (or polar inertia) per length of make()
///   make(h)                  a sample element of length h
///   rigid_modes(h)           columns spanning the null space; column 0 is the unit
///                            translation (uniform twist), whose rᵀMr is density·h
///   uniform_strain_state(h)  nodal values of a field of unit constant strain: pure bending
///                            w = x²/2, θ = x (curvature 1, no shear), or twist φ = x
///   uniform_strain_energy(h) its strain energy, integrated by hand
template <class E, class = void>
struct ElementContract {
  static_assert(flexarm::fe::is_beam_element_v<E> || flexarm::fe::is_torsion_element_v<E>,
                "the contract knows beam and torsion elements: see flexarm/fe/element_traits.hpp");
};

template <class E>
struct ElementContract<E, std::enable_if_t<flexarm::fe::is_beam_element_v<E>>> {
  using Node = Eigen::Vector2d;  // (w, θ)
  static constexpr int n_rigid_modes = 2;
  static constexpr auto section = contract_beam_section;
  static constexpr double density = section.rhoA;
  static E make(double h) { return E{h, section}; }
  /// Translation w = 1, θ = 0; rotation about node a w = x, θ = 1 (no strain, no shear).
  static Eigen::Matrix<double, E::n_dofs, 2> rigid_modes(double h)
  {
    Eigen::Matrix<double, E::n_dofs, 2> r;
    r.col(0) = nodal<E>(h, [](double) { return Node(1, 0); });
    r.col(1) = nodal<E>(h, [](double x) { return Node(x, 1); });
    return r;
  }
  static typename E::Vector uniform_strain_state(double h)
  {
    return nodal<E>(h, [](double x) { return Node(x * x / 2, x); });
  }
  /// θ' = 1, γ = 0: U = ½EI·h.
  static double uniform_strain_energy(double h) { return section.EI * h / 2; }
};

template <class E>
struct ElementContract<E, std::enable_if_t<flexarm::fe::is_torsion_element_v<E>>> {
  using Node = Eigen::Matrix<double, 1, 1>;  // (φ)
  static constexpr int n_rigid_modes = 1;
  static constexpr auto section = contract_torsion_section;
  static constexpr double density = section.rho_kappa2;
  static E make(double h) { return E{h, section}; }
  static Eigen::Matrix<double, E::n_dofs, 1> rigid_modes(double h)  // φ = 1
  {
    return nodal<E>(h, [](double) { return Node(1); });
  }
  static typename E::Vector uniform_strain_state(double h)  // φ = x
  {
    return nodal<E>(h, [](double x) { return Node(x); });
  }
  /// φ' = 1 everywhere: U = ½∫GJ (φ')² dx = ½GJ·h.
  static double uniform_strain_energy(double h) { return section.GJ * h / 2; }
};

}  // namespace test_support
