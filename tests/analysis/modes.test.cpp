#include "flexarm/analysis/modes.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "flexarm/error.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/exact_spectrum.hpp"

using namespace flexarm;

namespace {

/// ΦᵀMΦ = I, G Φ = 0 and Φ = 0 on `locked`, K φ = ω² M φ up to the projection on the constraints.
void check_modes(const dae::MechanicalSystem& S, const analysis::NaturalModes& m, const std::vector<Eigen::Index>& locked)
{
  const Eigen::MatrixXd M(S.M), K(S.K), G(S.G);
  const Eigen::MatrixXd& X = m.shapes;
  CHECK((X.transpose() * M * X - Eigen::MatrixXd::Identity(X.cols(), X.cols())).cwiseAbs().maxCoeff() <= 1e-9);
  CHECK((G * X).cwiseAbs().maxCoeff() <= 1e-12 * X.cwiseAbs().maxCoeff());
  for (const Eigen::Index i : locked) CHECK(X.row(i).cwiseAbs().maxCoeff() <= 1e-14);
  for (Eigen::Index j = 1; j < m.omega.size(); ++j) CHECK(m.omega[j] >= m.omega[j - 1]);
  // The Rayleigh quotient of each shape is its ω².
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    CHECK(X.col(j).dot(K * X.col(j)) == Approx(m.omega[j] * m.omega[j]).epsilon(1e-8).margin(1e-6));
}

}  // namespace

TEST_CASE("natural_modes: dense and shift-invert Lanczos give the same modes", "[analysis][modes]")
{
  // Morita's arm, motor locked, N = 120 (481 coordinates): both solvers, the lowest 12 modes.
  const auto disc = models::morita2002::assemble_morita(models::morita2002::morita2002_arm(), 120);
  const std::vector<Eigen::Index> locked{disc.dofs.theta()};
  const auto dense = analysis::natural_modes(disc.system, locked, 12, analysis::EigenMethod::dense);
  const auto lanczos = analysis::natural_modes(disc.system, locked, 12, analysis::EigenMethod::lanczos);
  REQUIRE(dense.omega.size() == 12);
  REQUIRE(lanczos.omega.size() == 12);
  CHECK(dense.method == "dense");
  CHECK(lanczos.method == "shift-invert Lanczos");
  for (Eigen::Index j = 0; j < 12; ++j) CHECK(lanczos.omega[j] == Approx(dense.omega[j]).epsilon(1e-9));
  check_modes(disc.system, dense, locked);
  check_modes(disc.system, lanczos, locked);
  // Same shapes up to round-off (each sign fixed by its largest entry).
  CHECK((dense.shapes - lanczos.shapes).cwiseAbs().maxCoeff() <= 1e-6 * dense.shapes.cwiseAbs().maxCoeff());
  // And the exact roots (Appendix A), from above: consistent mass and conforming elements.
  const auto exact = models::morita2002::exact_locked_motor_frequencies(models::morita2002::morita2002_arm(), 12);
  for (Eigen::Index j = 0; j < 12; ++j) {
    CHECK(dense.omega[j] >= exact[std::size_t(j)] * (1 - 1e-10));
    CHECK(dense.omega[j] == Approx(exact[std::size_t(j)]).epsilon(1e-4));
  }
}

TEST_CASE("natural_modes: a free hub gives the rigid turn about the contact point", "[analysis][modes]")
{
  // Endo's arm with slider and motor free: s + lθ + w(l) = 0 leaves one rigid motion, the
  // turn about the tip (s = −lθ, w = 0), at ω = 0; both solvers find it.
  models::endo::EndoDiscretizationOptions o;
  o.elements = 40;
  const auto disc = models::endo::assemble_endo(models::endo::endo_arm(), o);
  for (const auto method : {analysis::EigenMethod::dense, analysis::EigenMethod::lanczos}) {
    const auto m = analysis::natural_modes(disc.system, {}, 5, method);
    INFO(m.method);
    REQUIRE(m.omega.size() == 5);
    CHECK(m.omega[0] <= 1e-6 * m.omega[1]);
    CHECK(m.omega[1] > 1000.0);
    const Eigen::VectorXd rigid = m.shapes.col(0);
    CHECK(rigid[disc.dofs.s()] == Approx(-disc.arm.beam.length * rigid[disc.dofs.theta()]).epsilon(1e-6));
    double beam = 0.0;
    for (int i = 1; i <= o.elements; ++i) beam = std::max(beam, std::abs(rigid[disc.dofs.w(i)]));
    CHECK(beam <= 1e-6 * std::abs(rigid[disc.dofs.s()]));
    check_modes(disc.system, m, {});
  }
}

TEST_CASE("natural_modes refuses a request for no modes", "[analysis][modes]")
{
  const auto disc = models::morita2002::assemble_morita(models::morita2002::morita2002_arm(), 4);
  CHECK_THROWS_AS(analysis::natural_modes(disc.system, {0}, 0), ConfigError);
}
