#include "flexarm/analysis/modes.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "flexarm/error.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "../support/roots.hpp"

using namespace flexarm;

namespace {

/// ΦᵀMΦ = I, G Φ = 0 and Φ = 0 on `locked`, K φ = ω² M φ up to the projection on the constraints.
void check_modes(const dae::MechanicalSystem& S, const analysis::NaturalModes& m,
                 const std::vector<Eigen::Index>& locked)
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
  const auto exact = test_support::morita_frequencies(models::morita2002::morita2002_arm(), true, 12);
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

TEST_CASE("held_by_constraints: a locked or prescribed drive holds its hub, an actuated one does not",
          "[analysis][modes]")
{
  models::endo::EndoDiscretizationOptions o;
  o.elements = 8;
  o.slider.drive = models::endo::Drive::locked;
  o.motor.drive = models::endo::Drive::prescribed;
  o.motor.motion = dae::cosine_ramp(1e-3, 600.0);
  const auto both = models::endo::assemble_endo(models::endo::endo_arm(), o);
  const std::vector<Eigen::Index> hubs = models::arm::hub_coordinates(both.dofs);
  CHECK(analysis::held_by_constraints(both.system, hubs) == hubs);
  o.motor = {};
  const auto slider = models::endo::assemble_endo(models::endo::endo_arm(), o);
  CHECK(analysis::held_by_constraints(slider.system, hubs) == std::vector<Eigen::Index>{slider.dofs.s()});
  o.slider = {};
  const auto none = models::endo::assemble_endo(models::endo::endo_arm(), o);
  CHECK(analysis::held_by_constraints(none.system, hubs).empty());
  // The contact row touches the hubs too, but not alone: it holds neither.
  CHECK(none.system.G.rows() == 1);
}

TEST_CASE("natural_modes: the rigid motions are counted from K's zero rows and the constraints", "[analysis][modes]")
{
  models::endo::EndoDiscretizationOptions o;
  o.elements = 8;
  const auto endo = models::endo::assemble_endo(models::endo::endo_arm(), o);
  CHECK(analysis::natural_modes(endo.system, {}, 3).rigid == 1);  // the turn about the contact point
  CHECK(analysis::natural_modes(endo.system, models::arm::hub_coordinates(endo.dofs), 3).rigid == 0);
  const auto morita = models::morita2002::assemble_morita(models::morita2002::morita2002_arm(), 8);
  CHECK(analysis::natural_modes(morita.system, {}, 3).rigid == 0);  // the contact pins the free motor
}

TEST_CASE("frequency_roundoff bounds the round-off and grows like N^4 (Hermite) and N^2 (Timoshenko)",
          "[analysis][modes]")
{
  const auto arm = models::morita2002::morita2002_arm();
  auto worst = [](const analysis::NaturalModes& m, const Eigen::VectorXd& bound) {
    double w = 0.0;
    for (Eigen::Index j = 0; j < m.omega.size(); ++j) w = std::max(w, bound[j] / m.omega[j]);
    return w;
  };
  auto morita = [&](int N, analysis::EigenMethod method) {
    const auto d = models::morita2002::assemble_morita(arm, N);
    const auto m = analysis::natural_modes(d.system, {d.dofs.theta()}, 3, method);
    return std::pair{m, analysis::frequency_roundoff(m, d.system)};
  };
  const auto [m32, b32] = morita(32, analysis::EigenMethod::dense);
  const auto [m64, b64] = morita(64, analysis::EigenMethod::dense);
  CHECK(worst(m64, b64) / worst(m32, b32) == Approx(16.0).epsilon(0.1));
  // At N = 1000 round-off exceeds the discretisation error (docs/validation.md §11); the error
  // against the exact roots stays below the bound, which is not vacuous (below 1e-4).
  const auto exact = test_support::morita_frequencies(arm, true, 3);
  const auto [m, b] = morita(1000, analysis::EigenMethod::lanczos);
  for (Eigen::Index j = 0; j < 3; ++j) {
    INFO("mode " << j + 1);
    CHECK(std::abs(m.omega[j] - exact[std::size_t(j)]) <= b[j]);
    CHECK(b[j] <= 1e-4 * m.omega[j]);
    CHECK(b[j] >= 1e-7 * m.omega[j]);
  }
  // A modal arm's bound is its mesh's (through the basis), not its reduced K's.
  models::endo::EndoDiscretizationOptions o;
  auto endo = [&](int N) {
    o.elements = N;
    const auto d = models::endo::assemble_endo(models::endo::endo_arm(), o);
    const auto hubs = models::arm::hub_coordinates(d.dofs);
    const auto modes = analysis::natural_modes(d.system, hubs, 3);
    return worst(modes, analysis::frequency_roundoff(modes, d.system));
  };
  CHECK(endo(64) / endo(32) == Approx(4.0).epsilon(0.1));
}

TEST_CASE("plan_natural_modes: the method, the modes it gives, and its cost grow as measured", "[analysis][modes]")
{
  const auto d = models::morita2002::assemble_morita(models::morita2002::morita2002_arm(), 400);  // 1601 dofs
  const std::vector<Eigen::Index> locked{d.dofs.theta()};
  const auto lanczos = analysis::plan_natural_modes(d.system, locked, 10);
  CHECK(lanczos.method == analysis::EigenMethod::lanczos);
  CHECK(lanczos.coordinates == 1599);  // less the contact and the locked motor
  CHECK(lanczos.modes == 10);
  const auto dense = analysis::plan_natural_modes(d.system, locked, 600);  // 3·600 + 40 ≥ 1599
  CHECK(dense.method == analysis::EigenMethod::dense);
  CHECK(dense.seconds == Approx(6e-9 * std::pow(1599.0, 3)));
  CHECK(dense.memory_bytes > 48.0 * 1599.0 * 1599.0);
  CHECK(analysis::plan_natural_modes(d.system, locked, 100000, analysis::EigenMethod::dense).modes == 1599);
  CHECK(analysis::plan_natural_modes(d.system, locked, 100000, analysis::EigenMethod::lanczos).modes == 1598);
  CHECK_THROWS_AS(analysis::plan_natural_modes(d.system, locked, 0), ConfigError);
}
