#include "flexarm/fe/quadratic_torsion_bar.hpp"
#include "flexarm/fe/torsion_bar.hpp"

#include <catch2/catch.hpp>

using flexarm::fe::TorsionBar;

TEST_CASE("TorsionBar matrices equal the closed forms", "[fe][torsion_bar]")
{
  const double h = 0.2, GJ = 7.61, J = 4.11e-5;
  const TorsionBar<double> e{h, {GJ, J}};
  CHECK(e.stiffness()(0, 0) == Approx(GJ / h));
  CHECK(e.stiffness()(0, 1) == Approx(-GJ / h));
  CHECK(e.mass()(0, 0) == Approx(J * h / 3));
  CHECK(e.mass()(0, 1) == Approx(J * h / 6));
  // Rigid rotation: no strain energy; kinetic energy of the whole element.
  const TorsionBar<double>::Vector one(1, 1);
  CHECK((e.stiffness() * one).norm() == Approx(0.0).margin(1e-14));
  CHECK(one.dot(e.mass() * one) == Approx(J * h));
  CHECK(e.shape(0.05).sum() == Approx(1.0));
  for (double x : {0.0, 0.1, 0.2}) {
    CHECK(e.twist_rate_shape(x).dot(TorsionBar<double>::Vector(0.0, 0.3)) == Approx(0.3 / h));
    CHECK(e.torque_shape(x).dot(TorsionBar<double>::Vector(0.0, 0.3)) == Approx(GJ * 0.3 / h));
  }
}

TEST_CASE("QuadraticTorsionBar matrices equal the hand-integrated closed forms", "[fe][torsion_bar]")
{
  using flexarm::fe::QuadraticTorsionBar;
  const double h = 0.3, GJ = 2.0, J = 0.5;
  const QuadraticTorsionBar<double> e{h, {GJ, J}};
  // ∫GJ N'ᵀN' and ∫ρκ² NᵀN with N = ((1−ξ)(1−2ξ), 4ξ(1−ξ), ξ(2ξ−1)), integrated by hand.
  CHECK(e.stiffness()(0, 0) == Approx(7 * GJ / (3 * h)));
  CHECK(e.stiffness()(0, 1) == Approx(-8 * GJ / (3 * h)));
  CHECK(e.stiffness()(1, 1) == Approx(16 * GJ / (3 * h)));
  CHECK(e.mass()(0, 0) == Approx(4 * J * h / 30));
  CHECK(e.mass()(0, 2) == Approx(-J * h / 30));
  CHECK(e.mass()(1, 1) == Approx(16 * J * h / 30));
  // Rigid rotation: no strain, kinetic energy of the whole element; linear fields exact.
  const QuadraticTorsionBar<double>::Vector one(1, 1, 1), ramp(0, 0.5 * h, h);
  CHECK((e.stiffness() * one).norm() == Approx(0.0).margin(1e-13));
  CHECK(one.dot(e.mass() * one) == Approx(J * h));
  CHECK(ramp.dot(e.stiffness() * ramp) == Approx(GJ * h));  // ∫GJ (φ' = 1)² dx
  for (double x : {0.0, 0.1, 0.3}) {
    CHECK(e.twist_rate_shape(x).dot(ramp) == Approx(1.0));
    CHECK(e.torque_shape(x).dot(ramp) == Approx(GJ));
  }
  CHECK(e.shape(0.15).sum() == Approx(1.0));
}
