// The contract every finite element satisfies, run over every element type.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "flexarm/fe/element_traits.hpp"
#include "../support/element_contract.hpp"

namespace fe = flexarm::fe;

// Every check below is one matrix-vector product or a symmetric eigensolve of a matrix of at
// most a few dofs, whose round-off is a small multiple of ε times the matrix norm. 300ε
// leaves a margin over that and is still far below any modelling error (a wrong entry is
// off by O(1) relative).
constexpr double tol = 300 * std::numeric_limits<double>::epsilon();

TEMPLATE_TEST_CASE("Element satisfies the element contract", "[fe][element_contract]",
                   fe::HermiteBeam<double>, fe::TorsionBar<double>, fe::QuadraticTorsionBar<double>,
                   fe::TimoshenkoLinearBeam<double>, fe::TimoshenkoExactBeam<double>)
{
  using E = TestType;
  using C = test_support::ElementContract<E>;
  using Matrix = typename E::Matrix;
  static_assert(fe::is_element_v<E>);
  static_assert(C::n_rigid_modes < E::n_dofs);

  // Short, medium and long elements: the entries scale like h⁻³..h, so an h in the wrong
  // place shows at one of them.
  const double h = GENERATE(0.01, 0.37, 2.5);
  const E e = C::make(h);
  const Matrix K = e.stiffness(), M = e.mass();
  INFO("h = " << h << "\nK =\n" << K << "\nM =\n" << M);

  SECTION("K and M are symmetric")
  {
    INFO("|K - K^T| / |K| = " << (K - K.transpose()).norm() / K.norm());
    CHECK((K - K.transpose()).norm() <= tol * K.norm());
    INFO("|M - M^T| / |M| = " << (M - M.transpose()).norm() / M.norm());
    CHECK((M - M.transpose()).norm() <= tol * M.norm());
  }

  SECTION("M is positive definite")
  {
    const auto lambda = Eigen::SelfAdjointEigenSolver<Matrix>(M).eigenvalues();
    INFO("eigenvalues of M: " << lambda.transpose());
    // Positive beyond round-off of the largest, not merely positive.
    CHECK(lambda(0) > tol * lambda(E::n_dofs - 1));
  }

  SECTION("K is positive semi-definite with exactly the rigid-body null space")
  {
    const auto lambda = Eigen::SelfAdjointEigenSolver<Matrix>(K).eigenvalues();
    const double largest = lambda(E::n_dofs - 1);
    INFO("eigenvalues of K: " << lambda.transpose());
    for (int i = 0; i < C::n_rigid_modes; ++i) CHECK(std::abs(lambda(i)) <= tol * largest);
    for (int i = C::n_rigid_modes; i < E::n_dofs; ++i) CHECK(lambda(i) > tol * largest);

    // The listed modes are independent (so they span that null space) and strain-free.
    const auto modes = C::rigid_modes(h);
    INFO("rigid modes (columns):\n" << modes);
    CHECK(Eigen::FullPivLU<Eigen::MatrixXd>(modes).rank() == C::n_rigid_modes);
    for (int j = 0; j < C::n_rigid_modes; ++j) {
      const double residual = (K * modes.col(j)).norm() / (K.norm() * modes.col(j).norm());
      INFO("mode " << j << ": |K r| / (|K| |r|) = " << residual);
      CHECK(residual <= tol);
    }
  }

  SECTION("a unit translation (uniform twist) carries the element's total mass")
  {
    const typename E::Vector r = C::rigid_modes(h).col(0);
    // ∫ρ (N r)² dx with N r = 1: ρh (ρκ²h for the bars).
    const double exact = C::density * h, computed = r.dot(M * r);
    INFO("r^T M r = " << computed << ", rho h = " << exact
                      << ", relative error " << (computed - exact) / exact);
    CHECK(std::abs(computed - exact) <= tol * exact);
  }

  SECTION("patch test: a uniform-strain state has its exact strain energy")
  {
    const typename E::Vector a = C::uniform_strain_state(h);
    const double exact = C::uniform_strain_energy(h), computed = 0.5 * a.dot(K * a);
    INFO("a = " << a.transpose() << "\n1/2 a^T K a = " << computed << ", exact " << exact
                << ", relative error " << (computed - exact) / exact);
    CHECK(std::abs(computed - exact) <= tol * exact);
  }
}
