#include <cmath>
#include <iostream>

#include <catch2/catch.hpp>

#include "flexarm/analysis/exact_spectrum.hpp"
#include "flexarm/analysis/modes.hpp"
#include "../support/morita.hpp"

using namespace flexarm;

TEST_CASE("Exact spectrum reduces to a clamped-pinned beam when l_z = 0", "[analysis][spectrum]")
{
  // l_z = 0 decouples bending (w_E = 0, EI w''(L) = 0: clamped-pinned, tan β = tanh β) from
  // torsion (tan αL = GJ α / (ω² J_t)). Bending roots β L from the literature
  // (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1).
  auto arm = test_support::morita_arm();
  arm.tip.contact_offset = 0.0;
  const auto roots = analysis::exact_locked_motor_frequencies(arm, 8);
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

TEST_CASE("FE frequencies with the motor locked converge to the exact roots", "[analysis][spectrum]")
{
  const auto arm = test_support::morita_arm();
  constexpr int n_modes = 4;
  const auto exact = analysis::exact_locked_motor_frequencies(arm, n_modes);
  std::cout << "\nlocked-motor frequencies: relative error of omega^2 (observed order)\n   N";
  for (int i = 0; i < n_modes; ++i) std::cout << "   mode " << i + 1 << " (" << exact[std::size_t(i)] << ")";
  std::cout << "\n";
  std::vector<double> previous;
  for (int N = 2; N <= 64; N *= 2) {
    const auto fe = analysis::locked_motor_frequencies(assembly::assemble_morita(arm, N), n_modes);
    std::vector<double> err;
    std::cout << "  " << N;
    for (int i = 0; i < n_modes; ++i) {
      const double e = std::abs(fe[std::size_t(i)] * fe[std::size_t(i)] - exact[std::size_t(i)] * exact[std::size_t(i)]) /
                       (exact[std::size_t(i)] * exact[std::size_t(i)]);
      err.push_back(e);
      std::cout << "   " << e;
      if (!previous.empty()) std::cout << " (" << std::log2(previous[std::size_t(i)] / e) << ")";
      // Rayleigh–Ritz: a conforming Galerkin model never lies below the exact spectrum.
      CHECK(fe[std::size_t(i)] >= exact[std::size_t(i)] * (1 - 1e-12));
    }
    std::cout << "\n";
    if (!previous.empty() && N <= 32)
      for (int i = 0; i < n_modes; ++i) {
        // Hermite bending ~h⁴; the linear torsion elements ~h², so the coupled modes
        // converge at least at second order (docs/validation.md shows the table).
        INFO("mode " << i + 1 << " N = " << N);
        CHECK(std::log2(previous[std::size_t(i)] / err[std::size_t(i)]) > 1.8);
      }
    previous = err;
  }
  for (int i = 0; i < n_modes; ++i) CHECK(previous[std::size_t(i)] < 1e-5);
}
