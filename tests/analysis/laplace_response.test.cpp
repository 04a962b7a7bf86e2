#include "flexarm/analysis/laplace_response.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"

using namespace flexarm;
using analysis::Complex;
using analysis::LaplaceInput;
using analysis::LaplaceModel;
using analysis::PoleSet;
using analysis::ResidueSeries;

namespace {

/// Three damped oscillators side by side, one output, one channel:
///   G(s) = Σ_k 1/(s² + 2ζω_k s + ω_k²),  ω_k = 1, 3, 5, ζ = 0.05,
/// whose characteristic function Π_k (s² + 2ζω_k s + ω_k²) vanishes at the poles
/// p_k = −ζω_k + iω_k√(1 − ζ²) and their conjugates. Mode k's step response (height h) is
///   y_k(t) = h/ω_k² (1 − e^{−ζω_k t}(cos ω_dk t + ζω_k/ω_dk sin ω_dk t)),
/// and its transient is the pole pair's residue term 2 Re(c_k e^{p_k t}), c_k = h/(p_k(p_k − p̄_k))
/// (the residue of h/(s (s − p_k)(s − p̄_k)) at p_k).
struct Modes {
  double zeta = 0.05;
  std::vector<double> omega{1.0, 3.0, 5.0};

  [[nodiscard]] Complex pole(std::size_t k) const
  {
    return {-zeta * omega[k], omega[k] * std::sqrt(1.0 - zeta * zeta)};
  }
  [[nodiscard]] LaplaceModel model(int power = 1) const
  {
    return {[this](Complex s) {
              Eigen::MatrixXcd G(1, 1);
              G(0, 0) = 0.0;
              for (double w : omega) G(0, 0) += 1.0 / (s * s + 2.0 * zeta * w * s + w * w);
              return G;
            },
            [this, power](Complex s, int) {
              Complex f = 1.0;
              for (double w : omega) f *= std::pow(s * s + 2.0 * zeta * w * s + w * w, power);
              return f;
            },
            [](double) { return 1; }};
  }
  [[nodiscard]] double step(std::size_t k, double h, double t) const
  {
    const double w = omega[k], wd = w * std::sqrt(1.0 - zeta * zeta);
    return h / (w * w) * (1.0 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t)));
  }
  [[nodiscard]] Complex residue(std::size_t k, double h) const
  {
    const Complex p = pole(k);
    return h / (p * (p - std::conj(p)));
  }
};

/// An expected value within `tol` of its scale (for complex residues, |z − w| ≤ tol |w|).
bool near(Complex z, Complex w, double tol) { return std::abs(z - w) <= tol * std::abs(w); }

}  // namespace

TEST_CASE("find_poles: Newton from the guesses, conjugates and strays dropped, the top in a gap",
          "[analysis][laplace_response]")
{
  const Modes m;
  const LaplaceModel model = m.model();
  // Rough guesses for each pole, one twice, a conjugate, and one far above the rectangle.
  const std::vector<Complex> guesses{m.pole(0) + 0.05,     m.pole(0) - Complex(0.0, 0.03),
                                     std::conj(m.pole(0)), m.pole(1) + Complex(0.1, 0.1),
                                     m.pole(2) - 0.1,      Complex(0.0, 20.0)};
  const PoleSet set = analysis::find_poles(model, guesses, -2.0, 1.0, 4.5);
  // p₃ (im 4.994) is found (its guess lies below 1.2 × 4.5) but sits above the rectangle's
  // top, which moves from 4.5 to the middle of the gap between p₂ and p₃.
  CHECK(set.im_max == Approx(0.5 * (m.pole(1).imag() + m.pole(2).imag())).epsilon(1e-12));
  CHECK(set.re_min == -2.0);
  CHECK(set.re_max == 1.0);
  REQUIRE(set.poles.size() == 2);
  CHECK(set.counted == 2);
  CHECK(near(set.poles[0], m.pole(0), 1e-13));  // by increasing |im|
  CHECK(near(set.poles[1], m.pole(1), 1e-13));
}

TEST_CASE("find_poles: the argument principle finds a pole no guess led to", "[analysis][laplace_response]")
{
  const Modes m;
  const PoleSet set = analysis::find_poles(m.model(), {m.pole(0)}, -2.0, 1.0, 4.0);
  CHECK(set.counted == 2);
  REQUIRE(set.poles.size() == 2);
  CHECK(near(set.poles[0], m.pole(0), 1e-13));
  CHECK(near(set.poles[1], m.pole(1), 1e-12));
}

TEST_CASE("find_poles: a double root is kept twice; a real root is real", "[analysis][laplace_response]")
{
  Modes m;
  m.omega = {1.0};
  // (s² + 2ζs + 1)²: p₁ twice. A double root is fixed to √ε of its size only (f ~ (s − p)²).
  const PoleSet set = analysis::find_poles(m.model(2), {m.pole(0) + 0.01, m.pole(0) - 0.01}, -2.0, 1.0, 2.0);
  CHECK(set.counted == 2);
  REQUIRE(set.poles.size() == 2);
  for (const Complex& p : set.poles) CHECK(near(p, m.pole(0), 1e-7));

  // s + 2: a real pole, its imaginary part exactly 0.
  const LaplaceModel first{[](Complex s) { return Eigen::MatrixXcd::Constant(1, 1, 1.0 / (s + 2.0)); },
                           [](Complex s, int) { return s + 2.0; }, [](double) { return 1; }};
  const PoleSet real = analysis::find_poles(first, {Complex(-1.7, 0.2)}, -5.3, 1.0, 1.0);
  REQUIRE(real.poles.size() == 1);
  CHECK(real.poles[0].imag() == 0.0);
  CHECK(real.poles[0].real() == Approx(-2.0).epsilon(1e-14));
  CHECK_THROWS_WITH(analysis::find_poles(first, {}, 1.0, 1.0, 1.0), Catch::Contains("an empty rectangle"));
  CHECK_THROWS_WITH(analysis::find_poles(first, {}, -1.0, 1.0, 0.0), Catch::Contains("an empty rectangle"));
}

namespace {

/// Π (s − r_k) over real roots r_k and, for complex r_k, their conjugates too: a characteristic
/// function with its roots exactly where a test puts them.
LaplaceModel with_roots(std::vector<Complex> roots)
{
  return {[](Complex) { return Eigen::MatrixXcd::Constant(1, 1, 1.0); },
          [roots](Complex s, int) {
            Complex f = 1.0;
            for (const Complex& r : roots) f *= r.imag() == 0.0 ? s - r : (s - r) * (s - std::conj(r));
            return f;
          },
          [](double) { return 1; }};
}

/// find_poles in the rectangle finds `roots` (upper half, each once), whatever the guesses.
void check_finds(const std::vector<Complex>& roots, const std::vector<Complex>& guesses, double re_min, double re_max,
                 double im_max)
{
  INFO("rectangle [" << re_min << ", " << re_max << "] x [0, " << im_max << "], " << guesses.size() << " guesses");
  PoleSet set;
  REQUIRE_NOTHROW(set = analysis::find_poles(with_roots(roots), guesses, re_min, re_max, im_max));
  CHECK(set.counted == int(roots.size()));
  REQUIRE(set.poles.size() == roots.size());
  for (const Complex& r : roots) {
    INFO("root " << r.real() << " + " << r.imag() << "i");
    const auto at = std::count_if(set.poles.begin(), set.poles.end(),
                                  [&](Complex p) { return std::abs(p - r) <= 1e-12 * std::max(1.0, std::abs(r)); });
    CHECK(at == 1);
    if (r.imag() == 0.0)
      for (const Complex& p : set.poles)
        if (std::abs(p - r) <= 1e-6) CHECK(p.imag() == 0.0);  // a real root stays real
  }
}

}  // namespace

TEST_CASE("find_poles: real poles on the real axis, wherever the contour's samples fall",
          "[analysis][laplace_response]")
{
  // s + 2 in [−5, 1]: −2 = −5 + 8·6/16 is one of the bottom edge's sample points (the strips'
  // edge along the axis used to meet f = 0 there); −5.3 puts it between samples.
  for (double re_min : {-5.0, -5.3, -3.0, -2.5}) {
    check_finds({-2.0}, {Complex(-1.7, 0.2)}, re_min, 1.0, 1.0);
    check_finds({-2.0}, {}, re_min, 1.0, 1.0);  // no guess: the axis's count finds it
  }
  // s(s + 1): −1 at re_min = −1 (a corner), 0 and −1 both samples of [−3, 1].
  for (double re_min : {-1.0, -3.0, -2.0})
    for (const std::vector<Complex>& g : {std::vector<Complex>{-0.9, 0.1}, std::vector<Complex>{}})
      check_finds({0.0, -1.0}, g, re_min, 1.0, 1.0);
  // A pole exactly at re_min and at re_max: the rectangle is closed, the side moves out.
  check_finds({-4.0, 0.5}, {-3.9, 0.4}, -4.0, 0.5, 2.0);
  check_finds({-4.0, 0.5}, {}, -4.0, 0.5, 2.0);
  // At an edge's halving midpoints: (1 + 2k)/32 of the width from re_min.
  check_finds({-5.0 + 6.0 / 32, -5.0 + 6.0 * 7 / 32}, {}, -5.0, 1.0, 1.0);
  check_finds({-5.0 + 6.0 / 64}, {Complex(-4.9, 0.0)}, -5.0, 1.0, 1.0);
  // Real and complex together, the complex pair on the left side and on a sample of the right one.
  check_finds({-2.0, Complex(-0.5, 1.0), Complex(-5.0, 0.75)}, {Complex(-0.4, 1.1), Complex(-4.9, 0.7)}, -5.0, 1.0,
              2.0);
  check_finds({-2.0, Complex(1.0, 1.0)}, {Complex(0.9, 1.1)}, -5.0, 1.0, 2.0);
  check_finds({-2.0, Complex(1.0, 1.0)}, {}, -5.0, 1.0, 2.0);
}

TEST_CASE("find_poles: a zero on the top edge or on a halving line", "[analysis][laplace_response]")
{
  // A pole at im = im_max exactly, none above: the top passes just above it.
  check_finds({Complex(-0.5, 2.0)}, {Complex(-0.45, 1.9)}, -2.0, 1.0, 2.0);
  // A pole no guess leads to exactly on the top edge (a sample of it), and on the strip's first
  // halving line (im = top/2).
  check_finds({Complex(-0.5, 0.3), Complex(-1.25, 2.0)}, {Complex(-0.5, 0.3)}, -2.0, 1.0, 2.0);
  check_finds({Complex(-0.5, 0.3), Complex(-1.25, 1.0)}, {Complex(-0.5, 0.3)}, -2.0, 1.0, 2.0);
  // Outside the rectangle: not found, not counted.
  const PoleSet set = analysis::find_poles(with_roots({-2.0, Complex(-0.5, 1.0)}), {}, -1.0, 1.0, 2.0);
  REQUIRE(set.poles.size() == 1);
  CHECK(std::abs(set.poles[0] - Complex(-0.5, 1.0)) < 1e-12);
}

TEST_CASE("ResidueSeries: the step response of the poles below im_max, and its error estimate",
          "[analysis][laplace_response]")
{
  const Modes m;
  const LaplaceModel model = m.model();
  const PoleSet set = analysis::find_poles(model, {m.pole(0), m.pole(1), m.pole(2)}, -2.0, 1.0, 4.5);
  REQUIRE(set.poles.size() == 2);  // p₃ left out: the series lacks its transient
  const double h = 2.0, y0 = 0.5;
  ResidueSeries series(model, set, {{0, 0.0, {0.0}, {h}}}, Eigen::VectorXd::Constant(1, y0), {0.0}, 10.0);
  CHECK(series.terms() == 3);  // p₁, p₂ (each with its conjugate), the step's pole at 0

  // |c| of each term: the pairs' 2|c_k|, the step's G(0) h.
  const double c1 = 2 * std::abs(m.residue(0, h)), c2 = 2 * std::abs(m.residue(1, h));
  double c0 = 0.0;
  for (double w : m.omega) c0 += h / (w * w);
  const double r = ResidueSeries::roundoff;
  for (double t : {0.0, 0.3, 1.0, 4.0, 9.5}) {
    INFO("t = " << t);
    const ResidueSeries::Value v = series.at(t);
    // Modes 1 and 2 in full, mode 3's final value only (the step's residue holds G(0) h).
    const double expected = y0 + m.step(0, h, t) + m.step(1, h, t) + h / (m.omega[2] * m.omega[2]);
    CHECK(v.y[0] == Approx(expected).margin(1e-12));
    // p₂ (|im| ≈ 3) lies above im_max/2 ≈ 2: its term is the error estimate; the others
    // contribute round-off.
    const double e1 = c1 * std::exp(m.pole(0).real() * t), e2 = c2 * std::exp(m.pole(1).real() * t);
    CHECK(v.error[0] == Approx((1 + r) * e2 + r * (e1 + c0 + y0)).epsilon(1e-9));
  }
  CHECK(series.final_value()[0] == Approx(y0 + c0).epsilon(1e-14));

  // At its start the series jumps by mode 3's missing transient: y(0⁺) − y0 = h/ω₃².
  const ResidueSeries::Onset o = series.onset(0);
  CHECK(o.value[0] == Approx(h / (m.omega[2] * m.omega[2])).epsilon(1e-10));
  CHECK(o.magnitude[0] == Approx(c0 + c1 + c2).epsilon(1e-12));
  CHECK(o.error[0] == Approx((1 + r) * c2 + r * (c0 + c1)).epsilon(1e-9));

  // σ|Y(σ) − Ŷ(σ)|: the transform of what the series leaves out, mode 3's transient,
  // c₃/(σ − p₃) + conj (the step's pole at 0 is in the series).
  for (double sigma : {0.5, 2.0}) {
    const Complex c3 = m.residue(2, h);
    const double gap = sigma * std::abs(2.0 * (c3 / (sigma - m.pole(2))).real());
    CHECK(series.transform_gap(0, sigma)[0] == Approx(gap).epsilon(1e-9));
  }

  // The estimate's knobs: the last octave's share scaled, a decaying share of poles left out.
  series.scale_estimate(0, 3.0);
  series.count_left_out(0, Eigen::VectorXd::Constant(1, 0.25), -2.0);
  const double t = 0.7, e1 = c1 * std::exp(m.pole(0).real() * t), e2 = c2 * std::exp(m.pole(1).real() * t);
  CHECK(series.at(t).error[0] == Approx((3 + r) * e2 + r * (e1 + c0 + y0) + 0.25 * std::exp(-2.0 * t)).epsilon(1e-9));
  CHECK(series.at(t).y[0] == Approx(y0 + m.step(0, h, t) + m.step(1, h, t) + h / 25.0).margin(1e-12));
}

TEST_CASE("ResidueSeries: an input from its start on, a row on it its left limit", "[analysis][laplace_response]")
{
  // G(s) = (s + b)/(s + a): a step of h jumps to G(∞)h = h and settles at G(0)h = hb/a:
  //   y(t) = h (b/a + (1 − b/a) e^{−at}).
  // Two inputs: +h from 0, −h from 1 (a pulse).
  const double a = 2.0, b = 0.5, h = 1.5, t1 = 1.0;
  const LaplaceModel model{[&](Complex s) { return Eigen::MatrixXcd::Constant(1, 1, (s + b) / (s + a)); },
                           [&](Complex s, int) { return s + a; }, [](double) { return 1; }};
  const PoleSet set = analysis::find_poles(model, {Complex(-1.8, 0.0)}, -10.0, 1.0, 1.0);
  REQUIRE(set.poles.size() == 1);
  const ResidueSeries series(model, set, {{0, 0.0, {0.0}, {h}}, {0, t1, {0.0}, {-h}}}, Eigen::VectorXd::Zero(1), {0.0},
                             5.0);
  const auto step = [&](double t) { return t < 0.0 ? 0.0 : h * (b / a + (1 - b / a) * std::exp(-a * t)); };
  CHECK(series.at(-0.1).y[0] == 0.0);                      // before every input
  CHECK(series.at(0.0).y[0] == Approx(h).epsilon(1e-13));  // an input at 0 acts from the first row
  for (double t : {0.2, 0.9, 1.0, 1.0 + 1e-9, 1.5, 4.0}) {
    INFO("t = " << t);
    // At t = t1 exactly the second input does not act yet: the left limit.
    const double expected = step(t) - (t > t1 ? step(t - t1) : 0.0);
    CHECK(series.at(t).y[0] == Approx(expected).margin(1e-13));
  }
  CHECK(series.at(1.0 + 1e-9).y[0] - series.at(1.0).y[0] == Approx(-h).epsilon(1e-8));
  CHECK(series.onset(1).value[0] == Approx(-h).epsilon(1e-13));
  CHECK(series.final_value()[0] == Approx(0.0).margin(1e-15));  // the two steps cancel
}

TEST_CASE("ResidueSeries: close poles are summed by one contour, without the residues' cancellation",
          "[analysis][laplace_response]")
{
  // G = 1/((s + a)(s + b)), b = a + ε, ε = 1e-7: the step response, in a form without
  // cancellation (e^{−at} − e^{−bt} = −e^{−at} expm1(−εt)):
  //   y(t) = h/(ab) (1 − e^{−at} (1 − a expm1(−εt)/ε)).
  // Apart, the residues ±h/(aε) would cancel to 1e-16/ε = 1e-9 of y; the poles lie within
  // 0.05/t_end of each other, so one contour sums them.
  const double a = 1.0, eps = 1e-7, b = a + eps, h = 3.0;
  const LaplaceModel model{[&](Complex s) { return Eigen::MatrixXcd::Constant(1, 1, 1.0 / ((s + a) * (s + b))); },
                           [&](Complex s, int) { return (s + a) * (s + b); }, [](double) { return 1; }};
  PoleSet set;
  set.poles = {Complex(-a, 0.0), Complex(-b, 0.0)};
  set.re_min = -5.0;
  set.re_max = 1.0;
  set.im_max = 1.0;
  set.counted = 2;
  const ResidueSeries series(model, set, {{0, 0.0, {0.0}, {h}}}, Eigen::VectorXd::Zero(1), {0.0}, 10.0);
  for (double t : {0.1, 1.0, 3.0, 10.0}) {
    INFO("t = " << t);
    const double y = h / (a * b) * (1 - std::exp(-a * t) * (1 - a * std::expm1(-eps * t) / eps));
    CHECK(series.at(t).y[0] == Approx(y).margin(1e-12 * h));
  }
}

TEST_CASE("ResidueSeries: an output through the Butterworth low-pass, against the ODEs integrated",
          "[analysis][laplace_response]")
{
  // x' = −a x + h (G = 1/(s + a), a step h), then f'' + √2 ω f' + ω² f = ω² x from rest;
  // classical RK4 at dt = 1e-4 (error ~ (ω dt)⁴ ~ 1e-12) as the independent reference.
  const double a = 3.0, h = 2.0, w = 20.0;
  const LaplaceModel model{[&](Complex s) { return Eigen::MatrixXcd::Constant(1, 1, 1.0 / (s + a)); },
                           [&](Complex s, int) { return s + a; }, [](double) { return 1; }};
  const PoleSet set = analysis::find_poles(model, {Complex(-2.5, 0.0)}, -10.0, 1.0, 1.0);
  const ResidueSeries series(model, set, {{0, 0.0, {0.0}, {h}}}, Eigen::VectorXd::Zero(1), {w}, 2.0);
  CHECK(series.terms() == 4);           // the pole, the step, the filter's two poles
  using State = std::array<double, 3>;  // x, f, f'
  const auto rate = [&](const State& y) {
    return State{-a * y[0] + h, y[2], w * w * (y[0] - y[1]) - std::sqrt(2.0) * w * y[2]};
  };
  State y{0.0, 0.0, 0.0};
  const double dt = 1e-4;
  int n = 0;
  for (double t_check : {0.05, 0.2, 1.0, 2.0}) {
    for (; n * dt < t_check - 0.5 * dt; ++n) {
      const auto axpy = [](const State& u, double c, const State& v) {
        return State{u[0] + c * v[0], u[1] + c * v[1], u[2] + c * v[2]};
      };
      const State k1 = rate(y), k2 = rate(axpy(y, dt / 2, k1)), k3 = rate(axpy(y, dt / 2, k2)),
                  k4 = rate(axpy(y, dt, k3));
      for (int i = 0; i < 3; ++i)
        y[std::size_t(i)] +=
            dt / 6 * (k1[std::size_t(i)] + 2 * k2[std::size_t(i)] + 2 * k3[std::size_t(i)] + k4[std::size_t(i)]);
    }
    INFO("t = " << t_check);
    CHECK(series.at(t_check).y[0] == Approx(y[1]).margin(1e-10));
  }
  CHECK(series.final_value()[0] == Approx(h / a).epsilon(1e-14));
}

TEST_CASE("ResidueSeries: an input's pole on the system's is refused (resonance)", "[analysis][laplace_response]")
{
  const LaplaceModel model{[](Complex s) { return Eigen::MatrixXcd::Constant(1, 1, 1.0 / (s + 2.0)); },
                           [](Complex s, int) { return s + 2.0; }, [](double) { return 1; }};
  PoleSet set;
  set.poles = {Complex(-2.0, 0.0)};
  set.re_min = -5.0;
  set.re_max = 1.0;
  set.im_max = 1.0;
  set.counted = 1;
  // e^{−2t} into the channel: Σ β/(s − ν) with ν = −2.
  CHECK_THROWS_WITH(
      ResidueSeries(model, set, {{0, 0.0, {Complex(-2.0, 0.0)}, {1.0}}}, Eigen::VectorXd::Zero(1), {0.0}, 1.0),
      Catch::Contains("resonance"));
}
