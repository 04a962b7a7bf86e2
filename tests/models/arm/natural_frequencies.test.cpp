// Every arm's exact natural frequencies (models/arm/natural_frequencies.hpp), counted by
// Wittrick–Williams on the dynamic stiffness built from the field matrix: against the
// single-shooting determinant in 50-digit arithmetic (tests/reference/arm_roots.py, independent
// of the C++), a published closed form, the FE arm converging to them, and the drives' holds.
#include "flexarm/models/arm/natural_frequencies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "flexarm/analysis/modes.hpp"
#include "flexarm/math_constants.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "../../support/roots.hpp"

using namespace flexarm;
using models::arm::ArmDescription;
using models::arm::BeamTheory;
using models::arm::natural_frequencies;
using models::arm::natural_frequencies_below;

namespace {

/// Morita's arm with a Timoshenko beam whose shear matters (κGA = 500 N, ρI = 1e-4 kg·m):
/// bending, torsion and the tip body together, as arm_roots.py's morita-timoshenko cases.
ArmDescription morita_timoshenko()
{
  auto p = models::morita2002::morita2002_arm();
  p.shear_stiffness = 500.0;
  p.rotary_inertia_per_length = 1e-4;
  return models::morita2002::arm_description(p, BeamTheory::timoshenko);
}

/// Each root within count_error of its 50-digit reference (which solves the same double
/// parameters).
void check_against(const std::vector<double>& roots, const std::vector<double>& reference)
{
  REQUIRE(roots.size() >= reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    INFO("root " << i + 1 << ": " << roots[i] << ", 50 digits " << reference[i]);
    CHECK(std::abs(roots[i] - reference[i]) <= test_support::count_error * reference[i]);
  }
}

}  // namespace

TEST_CASE("natural_frequencies: the 50-digit single-shooting roots of every kind of arm",
          "[models][arm][natural_frequencies]")
{
  SECTION("Morita's arm (Euler-Bernoulli, torsion, tip body), motor free")
  {
    const std::vector<double> reference{10.855619028609469682, 14.54039681499874189,  91.298616843241524125,
                                        291.69721049063715364, 607.50616286390269844, 1038.3203889705083953,
                                        1584.0583990929851522, 1590.5121878011472927};
    check_against(test_support::morita_frequencies(models::morita2002::morita2002_arm(), false, 8), reference);
  }
  SECTION("Morita's arm with a Timoshenko beam, motor locked and free")
  {
    const std::vector<double> locked{13.836608888026841765, 75.848590994619089032, 202.42462901545752626,
                                     350.94456779642221555, 507.24558854421824614, 665.31372578325005929,
                                     822.93729117427531475, 979.5014526606524108};
    const std::vector<double> free{10.695983560736967907, 14.446322201824099688, 76.688307418163830265,
                                   202.58666107606976893, 350.98554928165757988, 507.25779543866459784,
                                   665.31796360904089783, 822.9389689815387187};
    check_against(natural_frequencies(morita_timoshenko(), {true, true}, 8), locked);
    check_against(natural_frequencies(morita_timoshenko(), {true, false}, 8), free);
  }
  SECTION("Endo's arm (Timoshenko, slider, motor, point mass), hubs free: the rigid turn, then")
  {
    const std::vector<double> reference{1925.0198821681058537, 6418.8374607852544236, 14417.243712612182696,
                                        23410.795624892900441, 28982.179428713367392, 32780.453924623072993,
                                        37940.532750142574576, 42478.014209345650484, 49980.984445979908264};
    const auto roots = test_support::endo_frequencies(models::endo::endo_arm(), {false, false}, 10);
    CHECK(roots[0] == 0.0);  // the turn about the contact point
    check_against(std::vector<double>(roots.begin() + 1, roots.end()), reference);
  }
}

TEST_CASE("natural_frequencies: a pinned-pinned Timoshenko beam has the published closed form",
          "[models][arm][natural_frequencies]")
{
  // Motor free without inertia, no slider, no torsion: u(0) = 0, M(0) = 0 at the root, and the
  // contact u(l) = 0 with M(l) = 0 at the tip. With k = nπ/l each n gives two frequencies,
  // (ρ ρI/κGA) ω⁴ − (ρ + ρI k² + ρEIk²/κGA) ω² + EI k⁴ = 0 (Han, Benaroya & Wei, J. Sound Vib.
  // 225 (1999) 935): the bending branch and, above √(κGA/ρI), the shear branch, whose n = 0
  // member (u = 0, ψ uniform, M = 0) sits at √(κGA/ρI) itself.
  ArmDescription a;
  a.motor = {true, 0.0, {}};
  a.beam = {BeamTheory::timoshenko, 1.0, 2.0, 3.0, 4e3, 2e-2};
  const double rho = 2.0, EI = 3.0, K = 4e3, rI = 2e-2;
  std::vector<double> expected{std::sqrt(K / rI)};
  for (int n = 1; n <= 20; ++n) {
    const double k2 = std::pow(n * pi, 2), A = rho * rI / K, B = rho + rI * k2 + rho * EI * k2 / K, C = EI * k2 * k2;
    const double root = std::sqrt(B * B - 4 * A * C);
    expected.push_back(std::sqrt(2 * C / (B + root)));  // the smaller ω², without cancellation
    expected.push_back(std::sqrt((B + root) / (2 * A)));
  }
  std::sort(expected.begin(), expected.end());
  const auto roots = natural_frequencies(a, {true, false}, 16);
  CHECK(expected[12] == std::sqrt(K / rI));  // the shear branch's first three are among them
  CHECK(expected[15] > std::sqrt(K / rI));
  for (std::size_t i = 0; i < 16; ++i) {
    INFO("root " << i + 1);
    CHECK(roots[i] == Approx(expected[i]).epsilon(1e-13));
  }
}

TEST_CASE("natural_frequencies: the FE arm with Timoshenko elements and torsion converges to them at h^2",
          "[models][arm][natural_frequencies]")
{
  // The exact-stiffness Timoshenko element (consistent mass) and quadratic torsion: from above,
  // the bending modes' errors falling like h² (its mass is not exact).
  const ArmDescription a = morita_timoshenko();
  const auto exact = natural_frequencies(a, {true, true}, 4);
  std::vector<double> previous;
  for (int N : {16, 32, 64}) {
    models::arm::ArmDiscretizationOptions o;
    o.elements = N;
    const auto d = models::arm::assemble_arm(a, o);
    const auto fe = analysis::natural_modes(d.system, models::arm::hub_coordinates(d.dofs), 4).omega;
    std::vector<double> errors;
    for (std::size_t j = 0; j < 4; ++j) {
      errors.push_back(fe[Eigen::Index(j)] / exact[j] - 1);
      INFO("N = " << N << ", mode " << j + 1 << ": FE " << fe[Eigen::Index(j)] << ", exact " << exact[j]);
      CHECK(errors[j] > -1e-12);
      if (!previous.empty()) CHECK(std::log2(previous[j] / errors[j]) == Approx(2.0).margin(0.2));
    }
    previous = errors;
  }
}

TEST_CASE("natural_frequencies: a locked or prescribed drive holds its hub, an absent hub does not move",
          "[models][arm][natural_frequencies]")
{
  ArmDescription a = test_support::endo_description(models::endo::endo_arm());
  const auto free = natural_frequencies(a, {false, false}, 4), held = natural_frequencies(a, {true, false}, 4);
  a.slider.drive.drive = models::arm::Drive::locked;
  CHECK(natural_frequencies(a, {false, false}, 4) == held);
  a.slider.drive.drive = models::arm::Drive::actuated;
  a.slider.present = false;  // no slider: u(0) = 0, as held
  CHECK(natural_frequencies(a, {false, false}, 4) == held);
  CHECK(free[0] == 0.0);
  CHECK(held[0] > 0.0);
  CHECK(natural_frequencies_below(a, {false, false}, 0.0) == 0);
  CHECK(natural_frequencies_below(a, {false, false}, 0.5 * (held[1] + held[2])) == 2);
}
