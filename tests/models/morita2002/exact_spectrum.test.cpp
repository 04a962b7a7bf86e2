#include <cmath>
#include <iostream>
#include <limits>

#include <catch2/catch.hpp>

#include "flexarm/analysis/modes.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/exact_spectrum.hpp"
#include "../../support/morita.hpp"
#include "../../support/roots.hpp"

using namespace flexarm;
using namespace flexarm::models::morita2002;
using test_support::morita_count_below;
using test_support::morita_frequencies;

namespace {

/// FE frequencies with the motor locked (θ = 0) and the tip on the surface.
std::vector<double> locked_motor_fe(const MoritaArm& arm, int N, TorsionElement torsion, int count)
{
  return analysis::constrained_modes(assemble_morita(arm, {N, torsion}).system, {0} /* θ */, count);
}

}  // namespace

TEST_CASE("Exact spectrum reduces to a clamped-pinned beam when l_z = 0", "[models][morita2002][exact_spectrum]")
{
  // l_z = 0 decouples bending (w_E = 0, EI w''(L) = 0: clamped-pinned, tan β = tanh β) from
  // torsion (tan αL = GJ α / (ω² J_t)). Bending roots β L from the literature
  // (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1).
  auto arm = test_support::morita_arm();
  arm.tip.contact_offset = 0.0;
  const auto roots = morita_frequencies(arm, true, 8);
  const double scale = std::sqrt(arm.bending_stiffness / arm.mass_per_length) / (arm.length * arm.length);
  for (double beta : {3.926602312, 7.068582745, 10.21017612, 13.35176878}) {
    const double omega = beta * beta * scale;
    double nearest = 1e300;
    for (double w : roots) nearest = std::min(nearest, std::abs(w - omega) / omega);
    INFO("clamped-pinned root beta L = " << beta << " (omega = " << omega << " rad/s)");
    CHECK(nearest < 1e-8);
  }
  // The torsion root from its own equation, by bisection here.
  const double Jt = arm.tip.mass * arm.tip.com_offset * arm.tip.com_offset + arm.tip.inertia_x;
  const double c = std::sqrt(arm.torsional_inertia_per_length / arm.torsional_stiffness);
  auto g = [&](double w) {
    const double a = w * c;
    return -w * w * Jt * std::sin(a * arm.length) + arm.torsional_stiffness * a * std::cos(a * arm.length);
  };
  double lo = 1.0, hi = 1.0;
  while (g(hi) > 0) hi *= 1.1;
  lo = hi / 1.1;
  for (int i = 0; i < 200; ++i) ((g(0.5 * (lo + hi)) > 0) ? lo : hi) = 0.5 * (lo + hi);
  double nearest = 1e300;
  for (double w : roots) nearest = std::min(nearest, std::abs(w - lo) / lo);
  INFO("first torsion root " << lo << " rad/s");
  CHECK(nearest < 1e-8);
}

namespace {

/// Relative errors of ω² of the lowest `n_modes` locked-motor modes for N = 2, 4, …, 64
/// (rows for N too coarse to have n_modes modes are NaN),
/// printed with observed orders; checks Rayleigh–Ritz (the FE spectrum never lies below the
/// exact one) on the way.
std::vector<std::vector<double>> convergence(TorsionElement torsion, int n_modes)
{
  const auto arm = test_support::morita_arm();
  const auto exact = morita_frequencies(arm, true, n_modes);
  std::cout << "\nlocked-motor frequencies, " << (torsion == TorsionElement::linear ? "linear" : "quadratic")
            << " torsion: relative error of omega^2 (observed order)\n   N";
  for (int i = 0; i < n_modes; ++i) std::cout << "   mode " << i + 1 << " (" << exact[std::size_t(i)] << ")";
  std::cout << "\n";
  std::vector<std::vector<double>> table;
  for (int N = 2; N <= 64; N *= 2) {
    const auto fe = locked_motor_fe(arm, N, torsion, n_modes);
    std::vector<double> err;
    std::cout << "  " << N;
    if (fe.size() < std::size_t(n_modes)) {
      std::cout << "   (" << fe.size() << " modes only)\n";
      table.emplace_back(std::size_t(n_modes), std::nan(""));
      continue;
    }
    for (std::size_t i = 0; i < std::size_t(n_modes); ++i) {
      const double e = std::abs(fe[i] * fe[i] - exact[i] * exact[i]) / (exact[i] * exact[i]);
      err.push_back(e);
      std::cout << "   " << e;
      if (!table.empty()) std::cout << " (" << std::log2(table.back()[i] / e) << ")";
      INFO("N = " << N << ", mode " << i + 1);
      CHECK(fe[i] >= exact[i] * (1 - 1e-12));
    }
    std::cout << "\n";
    table.push_back(err);
  }
  return table;
}

double order(const std::vector<std::vector<double>>& table, std::size_t row, std::size_t mode)
{
  return std::log2(table[row - 1][mode] / table[row][mode]);
}

}  // namespace

TEST_CASE("FE frequencies with the motor locked converge to the exact roots like h^4",
          "[models][morita2002][exact_spectrum]")
{
  // Hermite bending and the default quadratic torsion elements are both fourth order in ω².
  // Rows: N = 2, 4, …, 64; the asymptotic range starts near N = 8 (mode 4 at N = 4 is not
  // yet resolved), and at N = 64 the lowest modes' errors near 1e-11 meet round-off.
  const auto table = convergence(TorsionElement::quadratic, 4);
  for (std::size_t row = 3; row <= 4; ++row)  // N = 16, 32
    for (std::size_t i = 0; i < 4; ++i) {
      INFO("mode " << i + 1 << ", N = " << (2 << row) << ": observed order " << order(table, row, i));
      CHECK(order(table, row, i) > 3.8);
      CHECK(order(table, row, i) < 4.2);
    }
  for (std::size_t i = 0; i < 4; ++i) CHECK(table.back()[i] < 1e-5);
}

TEST_CASE("With linear torsion elements the torsion-bar mode converges like h^2",
          "[models][morita2002][exact_spectrum]")
{
  // Mode 7 is the torsion-bar mode (docs/validation.md): second order with two-node bars,
  // while the bending-dominated modes stay fourth order.
  const auto table = convergence(TorsionElement::linear, 7);
  for (std::size_t row = 3; row <= 4; ++row) {  // N = 16, 32
    INFO("N = " << (2 << row) << ": mode 7 order " << order(table, row, 6) << ", mode 1 order "
                << order(table, row, 0));
    CHECK(order(table, row, 6) > 1.8);
    CHECK(order(table, row, 6) < 2.2);
    CHECK(order(table, row, 0) > 3.8);
  }
}

TEST_CASE("Exact locked-motor roots: the arm's field-matrix count gives the roots of Appendix A's determinant",
          "[models][morita2002][exact_spectrum]")
{
  // The count (models/arm/natural_frequencies.hpp: the field matrix's members, the tip body,
  // the contact) and the paper's 3 x 3 determinant share no code. Each root of the determinant
  // is its sign change bisected to 4ε, the count's within count_error of the 50-digit roots
  // below. The scan's step of 1 rad/s resolves the closest pair, 6.5 rad/s apart near 1587 rad/s.
  const auto arm = test_support::morita_arm();
  const auto count = morita_frequencies(arm, true, 12);
  const auto oracle =
      test_support::characteristic_roots([&](double w) { return locked_motor_characteristic(arm, w); }, 12, 1.0);
  for (std::size_t i = 0; i < 12; ++i) {
    INFO("root " << i + 1 << ": count " << count[i] << ", determinant " << oracle[i]);
    CHECK(std::abs(count[i] - oracle[i]) <=
          (4 * std::numeric_limits<double>::epsilon() + test_support::count_error) * oracle[i]);
  }
}

TEST_CASE("Exact locked-motor roots: counted by Wittrick-Williams, equal to a 50-digit reference",
          "[models][morita2002][exact_spectrum]")
{
  // tests/reference/morita_locked_roots.py: the characteristic determinant in 50-digit
  // arithmetic (mpmath), independent of the C++.
  const double reference[12] = {13.854125803766724586, 90.260293757628852556, 291.37663844098540461,
                                607.35253051487124651, 1038.2305449779750741, 1583.999605699287862,
                                1590.512100516578115,  2244.6884805323520987, 3020.2680593491228739,
                                3180.8294796847538445, 3910.7487071499196051, 4771.1949891795492589};
  const auto arm = test_support::morita_arm();
  const auto roots = morita_frequencies(arm, true, 12);
  REQUIRE(roots.size() == 12);
  for (int i = 0; i < 12; ++i) {
    INFO("root " << i + 1);
    CHECK(roots[std::size_t(i)] == Approx(reference[i]).epsilon(test_support::count_error + 1e-16));
    // The count steps by one at each root, and only there: below, between and above.
    const double r = roots[std::size_t(i)];
    CHECK(morita_count_below(arm, true, r * (1 - 1e-9)) == i);
    CHECK(morita_count_below(arm, true, r * (1 + 1e-9)) == i + 1);
    if (i + 1 < 12) CHECK(morita_count_below(arm, true, 0.5 * (r + roots[std::size_t(i) + 1])) == i + 1);
  }
  // Modes 6 and 7 (a bending and the torsion mode) lie 0.4 % apart: a coarse sign scan of the
  // characteristic function steps over such pairs; the count does not.
  CHECK(morita_count_below(arm, true, 1587.0) == 6);
  CHECK(morita_count_below(arm, true, 0.0) == 0);
}

TEST_CASE("Exact free-motor roots: the FE arm with its motor free converges to them from above",
          "[models][morita2002][exact_spectrum]")
{
  // The motor's inertia on the root's slope (absolute displacement u = rθ − w): no
  // characteristic function is involved, only the Wittrick–Williams count.
  const auto arm = test_support::morita_arm();
  const auto exact = morita_frequencies(arm, false, 8);
  REQUIRE(exact.size() == 8);
  const auto coarse = analysis::natural_modes(assemble_morita(arm, 16).system, {}, 8).omega;
  const auto fine = analysis::natural_modes(assemble_morita(arm, 32).system, {}, 8).omega;
  for (int i = 0; i < 8; ++i) {
    INFO("mode " << i + 1 << ": exact " << exact[std::size_t(i)] << ", FE " << coarse[i] << ", " << fine[i]);
    const double e16 = coarse[i] / exact[std::size_t(i)] - 1, e32 = fine[i] / exact[std::size_t(i)] - 1;
    CHECK(e32 >= -1e-12);  // consistent mass, conforming elements: from above
    CHECK(e32 < 1e-3);
    if (e32 > 1e-9) CHECK(std::log2(e16 / e32) == Approx(4.0).margin(0.3));  // Hermite: h⁴
    CHECK(morita_count_below(arm, false, exact[std::size_t(i)] * (1 - 1e-9)) == i);
    CHECK(morita_count_below(arm, false, exact[std::size_t(i)] * (1 + 1e-9)) == i + 1);
  }
  // Freeing the motor lowers every frequency, and interlaces with the locked ones (one constraint).
  const auto locked = morita_frequencies(arm, true, 8);
  for (int i = 0; i < 8; ++i) CHECK(exact[std::size_t(i)] <= locked[std::size_t(i)]);
  for (int i = 0; i + 1 < 8; ++i) CHECK(locked[std::size_t(i)] <= exact[std::size_t(i) + 1]);
}
