#include "flexarm/fe/torsion_bar.hpp"

#include <catch2/catch.hpp>

using flexarm::fe::TorsionBar;

TEST_CASE("TorsionBar matrices equal the closed forms", "[fe][torsion_bar]")
{
  const double h = 0.2, GJ = 7.61, J = 4.11e-5;
  const TorsionBar<double> e{h, GJ, J};
  CHECK(e.stiffness()(0, 0) == Approx(GJ / h));
  CHECK(e.stiffness()(0, 1) == Approx(-GJ / h));
  CHECK(e.mass()(0, 0) == Approx(J * h / 3));
  CHECK(e.mass()(0, 1) == Approx(J * h / 6));
  // Rigid rotation: no strain energy; kinetic energy of the whole element.
  const TorsionBar<double>::Vector one(1, 1);
  CHECK((e.stiffness() * one).norm() == Approx(0.0).margin(1e-14));
  CHECK(one.dot(e.mass() * one) == Approx(J * h));
  CHECK(e.shape(0.05).sum() == Approx(1.0));
  CHECK(e.shape_d1().dot(TorsionBar<double>::Vector(0.0, 0.3)) == Approx(0.3 / h));
}
