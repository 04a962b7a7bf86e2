#pragma once
// Per-element data for the element contract in tests/fe/element_contract.test.cpp.
// A new element type needs one ElementContract specialisation here and one entry in that
// file's TEMPLATE_TEST_CASE list.
#include <Eigen/Core>

#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/fe/quadratic_torsion_bar.hpp"
#include "flexarm/fe/timoshenko_beam.hpp"
#include "flexarm/fe/torsion_bar.hpp"

namespace test_support {

/// What the contract must know about an element type E:
///   n_rigid_modes           dimension of the stiffness null space
///   density                 mass (or polar inertia) per length of make()
///   make(h)                 a sample element of length h
///   rigid_modes(h)          columns spanning the null space; column 0 is the unit
///                           translation (uniform twist), whose rᵀMr is the total mass density·h
///   uniform_strain_state(h) nodal values of a field of constant strain
///   uniform_strain_energy(h) its strain energy, integrated by hand
/// The stiffness parameters are arbitrary non-round numbers, so that a misplaced factor
/// cannot cancel.
template <class E>
struct ElementContract;

template <>
struct ElementContract<flexarm::fe::HermiteBeam<double>> {
  using E = flexarm::fe::HermiteBeam<double>;
  static constexpr int n_rigid_modes = 2;
  static constexpr double EI = 5.43, density = 0.307;
  static E make(double h) { return {h, EI, density}; }
  /// Dofs (w_a, w'_a, w_b, w'_b): translation w = 1, rotation about node a w = x.
  static Eigen::Matrix<double, 4, 2> rigid_modes(double h)
  {
    Eigen::Matrix<double, 4, 2> r;
    // clang-format off
    r << 1, 0,
         0, 1,
         1, h,
         0, 1;
    // clang-format on
    return r;
  }
  /// w = x²/2: (w, w') = (0, 0) at x = 0 and (h²/2, h) at x = h.
  static E::Vector uniform_strain_state(double h) { return {0, 0, h * h / 2, h}; }
  /// w'' = 1 everywhere: U = ½∫EI (w'')² dx = ½EI·h.
  static double uniform_strain_energy(double h) { return EI * h / 2; }
};

template <>
struct ElementContract<flexarm::fe::TorsionBar<double>> {
  using E = flexarm::fe::TorsionBar<double>;
  static constexpr int n_rigid_modes = 1;
  static constexpr double GJ = 7.61, density = 4.11e-5;
  static E make(double h) { return {h, GJ, density}; }
  static Eigen::Matrix<double, 2, 1> rigid_modes(double) { return {1, 1}; }  // φ = 1
  static E::Vector uniform_strain_state(double h) { return {0, h}; }         // φ = x at 0, h
  /// φ' = 1 everywhere: U = ½∫GJ (φ')² dx = ½GJ·h.
  static double uniform_strain_energy(double h) { return GJ * h / 2; }
};

template <>
struct ElementContract<flexarm::fe::QuadraticTorsionBar<double>> {
  using E = flexarm::fe::QuadraticTorsionBar<double>;
  static constexpr int n_rigid_modes = 1;
  static constexpr double GJ = 2.17, density = 0.53;
  static E make(double h) { return {h, GJ, density}; }
  static Eigen::Matrix<double, 3, 1> rigid_modes(double) { return {1, 1, 1}; }  // φ = 1
  static E::Vector uniform_strain_state(double h) { return {0, h / 2, h}; }     // φ = x at 0, h/2, h
  /// φ' = 1 everywhere: U = ½∫GJ (φ')² dx = ½GJ·h.
  static double uniform_strain_energy(double h) { return GJ * h / 2; }
};

/// Both Timoshenko elements share dofs (w_a, ψ_a, w_b, ψ_b) and their rigid and patch states.
template <class E>
struct TimoshenkoContract {
  static constexpr int n_rigid_modes = 2;
  // κGA/EI = 3.1e3 /m²: shear flexibility matters at h ~ 0.1 m, is negligible at 2.5 m.
  static constexpr double EI = 5.43, kGA = 1.68e4, density = 0.307, rho_I = 2.9e-6;
  static E make(double h) { return {h, {EI, kGA, density, rho_I}}; }
  /// Translation w = 1, ψ = 0; rotation w = x, ψ = 1 (γ = 0): the Hermite element's modes.
  static Eigen::Matrix<double, 4, 2> rigid_modes(double h)
  {
    return ElementContract<flexarm::fe::HermiteBeam<double>>::rigid_modes(h);
  }
  /// Pure bending, no shear: ψ = x, w = x²/2 (w' = ψ): (0, 0) at x = 0, (h²/2, h) at x = h.
  static typename E::Vector uniform_strain_state(double h) { return {0, 0, h * h / 2, h}; }
  /// ψ' = 1, γ = 0: U = ½EI·h.
  static double uniform_strain_energy(double h) { return EI * h / 2; }
};

template <>
struct ElementContract<flexarm::fe::TimoshenkoLinearBeam<double>>
    : TimoshenkoContract<flexarm::fe::TimoshenkoLinearBeam<double>> {};
template <>
struct ElementContract<flexarm::fe::TimoshenkoExactBeam<double>>
    : TimoshenkoContract<flexarm::fe::TimoshenkoExactBeam<double>> {};

}  // namespace test_support
