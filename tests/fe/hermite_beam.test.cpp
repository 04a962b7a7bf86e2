#include "flexarm/fe/hermite_beam.hpp"

#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>

using flexarm::fe::HermiteBeam;

TEST_CASE("HermiteBeam matrices equal the hand-derived closed forms", "[fe][hermite_beam]")
{
  const double h = 0.3, EI = 5.43, rho = 0.307;
  const HermiteBeam<double> e{h, {EI, 0.0, rho, 0.0}};
  // Hand integration of ∫EI N''ᵀN'' and ∫ρ NᵀN for N₁..N₄ (Przemieniecki, Theory of Matrix
  // Structural Analysis, §11): entries written out, not built from the same expression.
  const double k = EI / (h * h * h);
  CHECK(e.stiffness()(0, 0) == Approx(12 * k));
  CHECK(e.stiffness()(0, 1) == Approx(6 * h * k));
  CHECK(e.stiffness()(1, 1) == Approx(4 * h * h * k));
  CHECK(e.stiffness()(1, 3) == Approx(2 * h * h * k));
  CHECK(e.stiffness()(2, 3) == Approx(-6 * h * k));
  const double m = rho * h / 420;
  CHECK(e.mass()(0, 0) == Approx(156 * m));
  CHECK(e.mass()(0, 2) == Approx(54 * m));
  CHECK(e.mass()(0, 3) == Approx(-13 * h * m));
  CHECK(e.mass()(1, 1) == Approx(4 * h * h * m));
  CHECK(e.mass()(1, 3) == Approx(-3 * h * h * m));

  // ∫ρ(r₀ + x)N dx by hand: r₀ρh(1/2, h/12, 1/2, −h/12) + ρh²(3/20, h/30, 7/20, −h/20).
  const double r0 = 0.2;
  const HermiteBeam<double>::Vector f = e.first_moment(r0);
  CHECK(f(0) == Approx(r0 * rho * h / 2 + rho * h * h * 3 / 20));
  CHECK(f(1) == Approx(r0 * rho * h * h / 12 + rho * h * h * h / 30));
  CHECK(f(2) == Approx(r0 * rho * h / 2 + rho * h * h * 7 / 20));
  CHECK(f(3) == Approx(-r0 * rho * h * h / 12 - rho * h * h * h / 20));
}

TEST_CASE("HermiteBeam stiffness has exactly the two rigid-body modes", "[fe][hermite_beam]")
{
  const HermiteBeam<double> e{0.5, {2.0, 0.0, 1.0, 0.0}};
  const Eigen::SelfAdjointEigenSolver<HermiteBeam<double>::Matrix> eig(e.stiffness());
  INFO("eigenvalues " << eig.eigenvalues().transpose());
  const double scale = eig.eigenvalues()(3);
  CHECK(std::abs(eig.eigenvalues()(0)) < 1e-12 * scale);
  CHECK(std::abs(eig.eigenvalues()(1)) < 1e-12 * scale);
  CHECK(eig.eigenvalues()(2) > 1e-3 * scale);
  // Translation and rotation about node a are in the null space.
  HermiteBeam<double>::Vector translation(1, 0, 1, 0), rotation(0, 1, 0.5, 1);
  CHECK((e.stiffness() * translation).norm() < 1e-12 * scale);
  CHECK((e.stiffness() * rotation).norm() < 1e-12 * scale);
  // Mass: symmetric positive definite, total mass ρh for a unit translation.
  const HermiteBeam<double>::Matrix M = e.mass();
  CHECK((M - M.transpose()).norm() == Approx(0.0).margin(1e-15));
  CHECK(Eigen::SelfAdjointEigenSolver<HermiteBeam<double>::Matrix>(M).eigenvalues()(0) > 0.0);
  CHECK(translation.dot(M * translation) == Approx(1.0 * 0.5));
}

TEST_CASE("HermiteBeam interpolates cubics exactly", "[fe][hermite_beam]")
{
  const double h = 0.7;
  const double EI = 2.3;
  const HermiteBeam<double> e{h, {EI, 0.0, 1.0, 0.0}};
  auto w = [](double x) { return 0.3 - 0.2 * x + 1.5 * x * x - 0.8 * x * x * x; };
  auto dw = [](double x) { return -0.2 + 3.0 * x - 2.4 * x * x; };
  auto d2w = [](double x) { return 3.0 - 4.8 * x; };
  const HermiteBeam<double>::Vector a(w(0), dw(0), w(h), dw(h));
  for (double x : {0.0, 0.1, 0.35, 0.6, 0.7}) {
    CHECK(e.shape(x).dot(a) == Approx(w(x)).margin(1e-14));
    CHECK(e.rotation_shape(x).dot(a) == Approx(dw(x)).margin(1e-13));
    CHECK(e.curvature_shape(x).dot(a) == Approx(d2w(x)).margin(1e-13));
    CHECK(e.moment_shape(x).dot(a) == Approx(EI * d2w(x)).margin(1e-12));
    CHECK(e.shear_force_shape(x).dot(a) == Approx(-EI * -4.8));  // -EI times the third derivative
  }
}

TEST_CASE("HermiteBeam is templated on the scalar type", "[fe][hermite_beam]")
{
  const HermiteBeam<long double> e{0.25L, {3.0L, 0.0L, 2.0L, 0.0L}};
  const HermiteBeam<float> f{0.25f, {3.0f, 0.0f, 2.0f, 0.0f}};
  CHECK(double(e.mass()(0, 0)) == Approx(double(f.mass()(0, 0))).epsilon(1e-6));
  CHECK(double(e.first_moment(0.0L)(0)) == Approx(2.0 * 0.25 * 0.25 * 3 / 20));
}

TEST_CASE("HermiteBeam reads EI and rho A of its section, not kGA or rho I", "[fe][hermite_beam]")
{
  // Euler–Bernoulli: no shear deformation, no rotary inertia, whatever the section carries.
  const HermiteBeam<double> plain{0.4, {5.43, 0.0, 0.307, 0.0}}, full{0.4, {5.43, 1.68e4, 0.307, 2.9e-3}};
  CHECK(full.stiffness() == plain.stiffness());
  CHECK(full.mass() == plain.mass());
  CHECK(full.rotary_inertia() == 0.0);
  CHECK(full.shear_force_shape(0.1) == plain.shear_force_shape(0.1));
}
