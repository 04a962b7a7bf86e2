// The contract every finite element satisfies, run over every element type. What it knows
// of an element comes through its trait (fe::is_beam_element_v, fe::is_torsion_element_v):
// a new element is one more entry in the list below.
#include <array>
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "flexarm/fe/element_traits.hpp"
#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/fe/quadratic_torsion_bar.hpp"
#include "flexarm/fe/quadrature.hpp"
#include "flexarm/fe/timoshenko_beam.hpp"
#include "flexarm/fe/torsion_bar.hpp"
#include "../support/element_contract.hpp"

namespace fe = flexarm::fe;

// Every check below is one matrix-vector product or a symmetric eigensolve of a matrix of at
// most a few dofs, whose round-off is a small multiple of ε times the matrix norm. 300ε
// leaves a margin over that and is still far below any modelling error (a wrong entry is
// off by O(1) relative).
constexpr double tol = 300 * std::numeric_limits<double>::epsilon();

namespace {

/// Whether the field f reads `expected` on the dofs a, to round-off: |fᵀa − expected| within
/// tol of |f||a| (the size of the terms that cancel) or of |expected|.
template <class Vector>
bool reads(const Vector& f, const Vector& a, double expected)
{
  const double got = f.dot(a);
  INFO("field " << f.transpose() << " on " << a.transpose() << " reads " << got << ", expected " << expected);
  return std::abs(got - expected) <= tol * (f.norm() * a.norm() + std::abs(expected));
}

/// Stations along an element of length h: both ends, the midpoint and two points between.
std::array<double, 5> stations(double h) { return {0.0, 0.21 * h, 0.5 * h, 0.83 * h, h}; }

/// Fixed, non-round element dofs: a state with every strain present.
template <class Vector>
Vector generic_state()
{
  Vector a;
  for (int i = 0; i < a.size(); ++i) a(i) = std::sin(1.0 + 2.3 * i);
  return a;
}

}  // namespace

TEMPLATE_TEST_CASE("Element satisfies the element contract", "[fe][element_contract]", fe::HermiteBeam<double>,
                   fe::TorsionBar<double>, fe::QuadraticTorsionBar<double>, fe::TimoshenkoLinearBeam<double>,
                   fe::TimoshenkoExactBeam<double>)
{
  using E = TestType;
  using C = test_support::ElementContract<E>;
  using Matrix = typename E::Matrix;
  using Vector = typename E::Vector;
  constexpr bool beam = fe::is_beam_element_v<E>;
  static_assert(beam != fe::is_torsion_element_v<E>, "an element is a beam element or a torsion element");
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

  SECTION("M is the kinetic energy of the element's own fields")
  {
    // ∫(ρA NᵀN + ρI N_θᵀN_θ) dx for a beam element (ρI = rotary_inertia()), ∫ρκ² NᵀN dx for a
    // torsion element: 4-point Gauss is exact for fields up to cubic.
    const Matrix exact = fe::integrate<Matrix, fe::GaussLegendre<double, 4>>(h, [&](double x) -> Matrix {
      const Vector n = e.shape(x);
      if constexpr (beam) {
        const Vector r = e.rotation_shape(x);
        return e.section.rhoA * n * n.transpose() + e.rotary_inertia() * r * r.transpose();
      } else {
        return e.section.rho_kappa2 * n * n.transpose();
      }
    });
    INFO("|M - M_exact| / |M| = " << (M - exact).norm() / M.norm());
    CHECK((M - exact).norm() <= tol * M.norm());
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
    const Vector r = C::rigid_modes(h).col(0);
    // ∫ρ (N r)² dx with N r = 1: ρh (ρκ²h for the bars).
    const double exact = C::density * h, computed = r.dot(M * r);
    INFO("r^T M r = " << computed << ", rho h = " << exact << ", relative error " << (computed - exact) / exact);
    CHECK(std::abs(computed - exact) <= tol * exact);
  }

  SECTION("patch test: a uniform-strain state has its exact strain energy")
  {
    const Vector a = C::uniform_strain_state(h);
    const double exact = C::uniform_strain_energy(h), computed = 0.5 * a.dot(K * a);
    INFO("a = " << a.transpose() << "\n1/2 a^T K a = " << computed << ", exact " << exact << ", relative error "
                << (computed - exact) / exact);
    CHECK(std::abs(computed - exact) <= tol * exact);
  }

  SECTION("the fields read the rigid modes and the uniform-strain state exactly")
  {
    const auto modes = C::rigid_modes(h);
    const Vector a = C::uniform_strain_state(h);
    for (const double x : stations(h)) {
      INFO("x = " << x);
      if constexpr (beam) {
        const Vector translation = modes.col(0), turn = modes.col(1);
        // w = 1 and w = x: the rigid motions, no rotation change, no strain, no load.
        CHECK(reads(e.shape(x), translation, 1.0));
        CHECK(reads(e.shape(x), turn, x));
        for (const Vector& r : {translation, turn}) {
          CHECK(reads(e.curvature_shape(x), r, 0.0));
          CHECK(reads(e.moment_shape(x), r, 0.0));
          CHECK(reads(e.shear_force_shape(x), r, 0.0));
        }
        CHECK(reads(e.rotation_shape(x), translation, 0.0));
        CHECK(reads(e.rotation_shape(x), turn, 1.0));
        // Pure bending θ = x: unit curvature, the moment EI, no shear force.
        CHECK(reads(e.rotation_shape(x), a, x));
        CHECK(reads(e.curvature_shape(x), a, 1.0));
        CHECK(reads(e.moment_shape(x), a, C::section.EI));
        CHECK(reads(e.shear_force_shape(x), a, 0.0));
      } else {
        const Vector r = modes.col(0);
        CHECK(reads(e.shape(x), r, 1.0));
        CHECK(reads(e.twist_rate_shape(x), r, 0.0));
        CHECK(reads(e.torque_shape(x), r, 0.0));
        CHECK(reads(e.shape(x), a, x));
        CHECK(reads(e.twist_rate_shape(x), a, 1.0));
        CHECK(reads(e.torque_shape(x), a, C::section.GJ));
      }
    }
    // Nodal values are the dofs' own (an element's w may differ between nodes: the linear
    // Timoshenko element's w is linear).
    for (int i = 0; i < E::n_nodes; ++i) {
      const double x = test_support::node_position<E>(i, h);
      CHECK(reads(e.shape(x), a, a(i * E::n_dofs_per_node)));
    }
  }

  SECTION("the derivative fields are the derivatives of the fields")
  {
    // Central differences with step δ = h/1000: exact on quadratic fields, truncation
    // (δ²/6) f''' ~ 1e-7 of f' on cubic ones; round-off ε|f|/δ ~ 1e-13.
    const double delta = h / 1000;
    for (const double x : {0.25 * h, 0.5 * h, 0.8 * h}) {
      INFO("x = " << x);
      if constexpr (beam) {
        const Vector d = (e.rotation_shape(x + delta) - e.rotation_shape(x - delta)) / (2 * delta),
                     c = e.curvature_shape(x);
        CHECK((d - c).norm() <= 1e-6 * c.norm());
        CHECK((e.moment_shape(x) - C::section.EI * c).norm() <= tol * e.moment_shape(x).norm());
      } else {
        const Vector d = (e.shape(x + delta) - e.shape(x - delta)) / (2 * delta), t = e.twist_rate_shape(x);
        CHECK((d - t).norm() <= 1e-6 * t.norm());
        CHECK((e.torque_shape(x) - C::section.GJ * t).norm() <= tol * e.torque_shape(x).norm());
      }
    }
  }

  if constexpr (beam) {
    SECTION("the stress resultants balance the element's nodal forces K a")
    {
      // For any state a the stiffness's forces at node a are (F, C) = ((K a)_0, (K a)_1). The
      // end shear forces are Q(0) = −F and Q(h) = F at the far node; the moment follows by
      // statics, M(x) = −C + xF, and every element resolves it at the midpoint (the linear
      // Timoshenko element's moment is constant: its midpoint value).
      const Vector a = generic_state<Vector>(), f = K * a;
      const double scale = tol * K.norm() * a.norm() * (1 + h);
      INFO("a = " << a.transpose() << ", K a = " << f.transpose());
      CHECK(std::abs(e.shear_force_shape(0.0).dot(a) + f(0)) <= scale);
      CHECK(std::abs(e.shear_force_shape(h).dot(a) - f(E::n_dofs - 2)) <= scale);
      CHECK(std::abs(e.moment_shape(h / 2).dot(a) - (-f(1) + (h / 2) * f(0))) <= scale);
    }
  }
}
