#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "flexarm/analysis/modes.hpp"
#include "flexarm/math_constants.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/endo/exact_spectrum.hpp"
#include "../../support/roots.hpp"

using namespace flexarm::models::endo;
namespace analysis = flexarm::analysis;
using test_support::endo_count_below;
using test_support::endo_frequencies;

namespace {

using flexarm::pi;

double cutoff(const EndoArm& arm) { return std::sqrt(arm.shear_stiffness() / arm.rotary_inertia_per_length); }

/// Clamped–pinned Euler–Bernoulli roots βₙl of tan x = tanh x, by bisection on
/// sin x − cos x·tanh x, which changes sign once on [nπ, nπ + π/2], n ≥ 1.
std::vector<double> clamped_pinned_roots(int count)
{
  std::vector<double> r;
  for (int n = 1; n <= count; ++n) {
    auto g = [](double x) { return std::sin(x) - std::cos(x) * std::tanh(x); };
    double lo = n * pi, hi = n * pi + pi / 2;
    const bool lo_neg = g(lo) < 0;
    for (int i = 0; i < 200; ++i) ((g(0.5 * (lo + hi)) < 0) == lo_neg ? lo : hi) = 0.5 * (lo + hi);
    r.push_back(0.5 * (lo + hi));
  }
  return r;
}

/// Lowest `count` frequencies from Chebyshev collocation of the two ODEs on N + 1 Gauss–Lobatto
/// points, independent of the determinant: ω² u = L u with
///   L = [ −(K/ρ)D²   (K/ρ)D ;  −(K/I_ρ)D   (K − EI D²)/I_ρ ],  u = (w, φ),
/// and w(0) = φ(0) = w(l) = φ'(l) = 0 eliminated (φ(l) from the last one).
std::vector<double> collocation_frequencies(const EndoArm& arm, int N, int count)
{
  const double l = arm.length, K = arm.shear_stiffness(), EI = arm.bending_stiffness();
  const double rho = arm.mass_per_length, Ir = arm.rotary_inertia_per_length;
  Eigen::VectorXd xi(N + 1);
  for (int j = 0; j <= N; ++j) xi(j) = std::cos(pi * j / N);  // x = l(1 − ξ)/2: j = 0 ↔ x = 0
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(N + 1, N + 1);
  auto cj = [&](int j) { return ((j == 0 || j == N) ? 2.0 : 1.0) * ((j % 2) ? -1.0 : 1.0); };
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j)
      if (i != j) D(i, j) = cj(i) / cj(j) / (xi(i) - xi(j));
  for (int i = 0; i <= N; ++i) D(i, i) = -D.row(i).sum();  // negative-sum trick
  const Eigen::MatrixXd D1 = (-2.0 / l) * D, D2 = D1 * D1, I = Eigen::MatrixXd::Identity(N + 1, N + 1);
  Eigen::MatrixXd L(2 * N + 2, 2 * N + 2);
  L << -(K / rho) * D2, (K / rho) * D1, -(K / Ir) * D1, (K * I - EI * D2) / Ir;
  // u = T v, v = interior w then interior φ; w₀ = w_N = φ₀ = 0, φ_N = −Σ D1(N, j) φ_j / D1(N, N).
  const int n = N - 1;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(2 * N + 2, 2 * n), R = Eigen::MatrixXd::Zero(2 * n, 2 * N + 2);
  for (int k = 0; k < n; ++k) {
    T(1 + k, k) = 1.0;
    T(N + 2 + k, n + k) = 1.0;
    T(2 * N + 1, n + k) = -D1(N, 1 + k) / D1(N, N);
    R(k, 1 + k) = 1.0;
    R(n + k, N + 2 + k) = 1.0;
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(R * L * T, false);
  std::vector<double> w;
  for (int k = 0; k < es.eigenvalues().size(); ++k) {
    const auto e = es.eigenvalues()(k);
    if (e.real() > 0 && std::abs(e.imag()) < 1e-8 * e.real()) w.push_back(std::sqrt(e.real()));
  }
  std::sort(w.begin(), w.end());
  w.resize(std::min<std::size_t>(w.size(), count));
  return w;
}

}  // namespace

TEST_CASE("endo exact spectrum: Euler-Bernoulli limit is the clamped-pinned beam", "[endo]")
{
  // K → K·s and I_ρ → I_ρ/s. Timoshenko corrections to ω are first order in
  // (βl)²(EI/(Kl²) + I_ρ/(ρl²)) ≈ (βl)²·4.5e-2/s for endo_arm(): below 3e-5 at s = 1e6 and
  // 3e-8 at s = 1e9 for βl ≤ 17.3 (n ≤ 5). The deviation must therefore fall by ≈ 1e3 from
  // s = 1e6 to s = 1e9 (the Timoshenko term, not round-off) and be < 1e-7 at s = 1e9.
  const auto beta = clamped_pinned_roots(5);
  CHECK(beta[0] == Approx(3.926602312).epsilon(1e-9));  // Blevins, table 8-1
  CHECK(beta[1] == Approx(7.068582745).epsilon(1e-9));
  std::vector<double> dev6, dev9;
  for (double s : {1e6, 1e9}) {
    auto arm = endo_arm();
    arm.shear_coefficient *= s;
    arm.rotary_inertia_per_length /= s;
    const double scale = std::sqrt(arm.bending_stiffness() / arm.mass_per_length) / (arm.length * arm.length);
    const auto w = endo_frequencies(arm, {true, true}, 5);
    REQUIRE(w.size() == 5);
    for (int i = 0; i < 5; ++i) (s == 1e6 ? dev6 : dev9).push_back(w[i] / (beta[i] * beta[i] * scale) - 1);
  }
  for (int i = 0; i < 5; ++i) {
    INFO("mode " << i + 1 << ": relative deviation " << dev6[i] << " (s = 1e6), " << dev9[i] << " (s = 1e9)");
    CHECK(dev6[i] < 0);  // shear flexibility and rotary inertia only lower the frequencies
    CHECK(std::abs(dev6[i]) < 3e-5);
    CHECK(std::abs(dev9[i]) < 1e-7);
    CHECK(dev6[i] / dev9[i] == Approx(1e3).epsilon(0.01));
  }
}

TEST_CASE("endo exact spectrum: matches Chebyshev collocation for the paper's arm", "[endo]")
{
  // Collocation converges spectrally: N = 60 and N = 80 agree to ≈2e-13 on these modes (the
  // round-off of D² ~ N⁴ε shows at ≈1e-12 in mode 1), so 1e-10 relative bounds the
  // collocation error with margin. Ten modes, so a root missed by the scan would show here.
  const auto arm = endo_arm();
  const auto exact = endo_frequencies(arm, {true, true}, 10);
  const auto c60 = collocation_frequencies(arm, 60, 10), c80 = collocation_frequencies(arm, 80, 10);
  REQUIRE(c60.size() == 10);
  REQUIRE(c80.size() == 10);
  for (int i = 0; i < 10; ++i) {
    INFO("mode " << i + 1 << ": exact " << exact[i] << ", collocation " << c60[i] << " / " << c80[i]);
    CHECK(c80[i] == Approx(c60[i]).epsilon(1e-11));
    CHECK(exact[i] == Approx(c80[i]).epsilon(1e-10));
  }
  // Modes above the cutoff ω_c = √(K/I_ρ) ≈ 27549 rad/s (both families oscillatory) are found
  // and agree too: only the first three lie below it.
  CHECK(exact[2] < cutoff(arm));
  CHECK(exact[3] > cutoff(arm));
}

TEST_CASE("endo exact spectrum: roots are ascending, simple and as many as asked", "[endo]")
{
  const auto arm = endo_arm();
  for (int count : {1, 3, 12}) {
    const auto w = endo_frequencies(arm, {true, true}, count);
    REQUIRE(int(w.size()) == count);
    for (int i = 0; i < count; ++i) {
      if (i > 0) CHECK(w[i] > w[i - 1]);
      // A simple root: the characteristic changes sign across it, and is finite near it.
      const double fl = locked_hub_characteristic(arm, w[i] * (1 - 1e-9));
      const double fr = locked_hub_characteristic(arm, w[i] * (1 + 1e-9));
      CHECK(std::isfinite(fl));
      CHECK((fl < 0) != (fr < 0));
    }
  }
  // Continuous through the cutoff: both branches meet the μ₁ = 0 value.
  const double wc = cutoff(arm), f0 = locked_hub_characteristic(arm, wc);
  CHECK(locked_hub_characteristic(arm, wc * (1 - 1e-12)) == Approx(f0).epsilon(1e-9));
  CHECK(locked_hub_characteristic(arm, wc * (1 + 1e-12)) == Approx(f0).epsilon(1e-9));
}

TEST_CASE("endo exact spectrum: the Wittrick-Williams count steps by one at each root", "[endo]")
{
  const EndoArm arm = endo_arm();
  const auto roots = endo_frequencies(arm, {true, true}, 10);
  REQUIRE(roots.size() == 10);
  for (int i = 0; i < 10; ++i) {
    INFO("root " << i + 1 << " = " << roots[std::size_t(i)]);
    const double r = roots[std::size_t(i)];
    CHECK(endo_count_below(arm, {true, true}, r * (1 - 1e-8)) == i);
    CHECK(endo_count_below(arm, {true, true}, r * (1 + 1e-8)) == i + 1);
    // And each root is a sign change of the characteristic function.
    CHECK((locked_hub_characteristic(arm, r * (1 - 1e-8)) < 0) != (locked_hub_characteristic(arm, r * (1 + 1e-8)) < 0));
  }
}

TEST_CASE("endo exact spectrum: one hub held, one free, against the FE arm", "[endo]")
{
  // Slider held (a locked drive), motor free: neither the locked nor the free spectrum. The FE
  // arm with the same hub held converges to it from above at h² (Timoshenko elements).
  const EndoArm arm = endo_arm();
  const auto exact = endo_frequencies(arm, {true, false}, 3);
  REQUIRE(exact.size() == 3);
  CHECK(exact[0] == Approx(1895.0441442).epsilon(1e-9));
  EndoDiscretizationOptions o;
  o.elements = 64;
  const auto d = assemble_endo(arm, o);
  const auto fe = analysis::natural_modes(d.system, {d.dofs.s()}, 3);
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(fe.omega[Eigen::Index(j)] >= exact[j]);
    CHECK(fe.omega[Eigen::Index(j)] == Approx(exact[j]).epsilon(3e-4));
  }
  // Holding a hub is one constraint more: the spectra interlace.
  const auto free = endo_frequencies(arm, {false, false}, 4), locked = endo_frequencies(arm, {true, true}, 3);
  for (std::size_t j = 0; j < 3; ++j) {
    CHECK(free[j] <= exact[j]);
    CHECK(exact[j] <= locked[j]);
    CHECK(exact[j] <= free[j + 1]);
  }
}

TEST_CASE("endo exact spectrum: the arm's field-matrix count gives the roots of the characteristic function", "[endo]")
{
  // The count (models/arm/natural_frequencies.hpp) and locked_hub_characteristic share no code;
  // the characteristic's sign change is bisected to 4ε, the count's root is within
  // count_error. Modes 1-3 lie below the cutoff, 4-12 above.
  const EndoArm arm = endo_arm();
  const auto count = endo_frequencies(arm, {true, true}, 12);
  const auto oracle =
      test_support::characteristic_roots([&](double w) { return locked_hub_characteristic(arm, w); }, 12, 100.0);
  for (std::size_t i = 0; i < 12; ++i) {
    INFO("root " << i + 1 << ": count " << count[i] << ", characteristic " << oracle[i]);
    CHECK(std::abs(count[i] - oracle[i]) <=
          (4 * std::numeric_limits<double>::epsilon() + test_support::count_error) * oracle[i]);
  }
}
