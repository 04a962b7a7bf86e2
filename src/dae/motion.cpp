#include "flexarm/dae/motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flexarm/error.hpp"

namespace flexarm::dae {

namespace {

std::string number(double v)
{
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

struct Hold final : Motion {
  double value(double) const override { return 0.0; }
  double rate(double) const override { return 0.0; }
  double acceleration(double) const override { return 0.0; }
  std::string describe() const override { return "locked"; }
  bool holds() const override { return true; }
  bool exosystem(Exosystem& out) const override
  {
    out = {Eigen::MatrixXd::Zero(1, 1), Eigen::RowVectorXd::Zero(1), Eigen::VectorXd::Zero(1)};
    return true;
  }
};

/// w = (1, cos ωt, sin ωt): ẇ = S w, the harmonic oscillator (and a constant).
Exosystem oscillator(double omega, Eigen::RowVectorXd c)
{
  Exosystem e{Eigen::MatrixXd::Zero(3, 3), std::move(c), Eigen::Vector3d(1.0, 1.0, 0.0)};
  e.S(1, 2) = -omega;
  e.S(2, 1) = omega;
  return e;
}

struct CosineRamp final : Motion {
  double a, w;
  CosineRamp(double amplitude, double omega) : a(amplitude), w(omega) {}
  double value(double t) const override { return 0.5 * a * (1.0 - std::cos(w * t)); }
  double rate(double t) const override { return 0.5 * a * w * std::sin(w * t); }
  double acceleration(double t) const override { return 0.5 * a * w * w * std::cos(w * t); }
  std::string describe() const override { return number(a) + " (1 - cos " + number(w) + " t)/2"; }
  bool exosystem(Exosystem& out) const override
  {
    out = oscillator(w, Eigen::RowVector3d(0.5 * a, -0.5 * a, 0.0));
    return true;
  }
};

struct Sine final : Motion {
  double a, w;
  Sine(double amplitude, double omega) : a(amplitude), w(omega) {}
  double value(double t) const override { return a * std::sin(w * t); }
  double rate(double t) const override { return a * w * std::cos(w * t); }
  double acceleration(double t) const override { return -a * w * w * std::sin(w * t); }
  std::string describe() const override { return number(a) + " sin " + number(w) + " t"; }
  bool exosystem(Exosystem& out) const override
  {
    out = oscillator(w, Eigen::RowVector3d(0.0, 0.0, a));
    return true;
  }
};

struct Ramp final : Motion {
  double c;
  explicit Ramp(double rate) : c(rate) {}
  double value(double t) const override { return c * t; }
  double rate(double) const override { return c; }
  double acceleration(double) const override { return 0.0; }
  std::string describe() const override { return number(c) + " t"; }
  bool exosystem(Exosystem& out) const override
  {
    out = {Eigen::MatrixXd::Zero(2, 2), Eigen::RowVector2d(0.0, c), Eigen::Vector2d(1.0, 0.0)};
    out.S(1, 0) = 1.0;  // w = (1, t)
    return true;
  }
};

/// Clamped cubic spline (zero end slopes) in the second-derivative form.
struct Table final : Motion {
  std::vector<double> t, g, m;  // knots, values, second derivatives
  Table(std::vector<double> times, std::vector<double> values) : t(std::move(times)), g(std::move(values))
  {
    const std::size_t n = t.size();
    // Moments m_i from the tridiagonal system of C² continuity with g'(t_0) = g'(t_n) = 0
    // (diagonally dominant: Thomas' elimination without pivoting is stable).
    std::vector<double> lower(n, 0.0), diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double h0 = i > 0 ? t[i] - t[i - 1] : 0.0, h1 = i + 1 < n ? t[i + 1] - t[i] : 0.0;
      lower[i] = h0 / 6;
      diag[i] = (h0 + h1) / 3;
      upper[i] = h1 / 6;
      rhs[i] = (i + 1 < n ? (g[i + 1] - g[i]) / h1 : 0.0) - (i > 0 ? (g[i] - g[i - 1]) / h0 : 0.0);
    }
    for (std::size_t i = 1; i < n; ++i) {
      const double f = lower[i] / diag[i - 1];
      diag[i] -= f * upper[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
    m.assign(n, 0.0);
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
  }
  /// k with t_k ≤ τ < t_k+1 (0 before the first knot).
  std::size_t interval(double tau) const
  {
    const auto it = std::upper_bound(t.begin(), t.end(), tau);
    return std::size_t(std::max<std::ptrdiff_t>(it - t.begin() - 1, 0));
  }
  template <int derivative>
  double eval(double tau) const
  {
    if (tau >= t.back()) return derivative == 0 ? g.back() : 0.0;
    const std::size_t k = interval(tau);
    const double h = t[k + 1] - t[k], A = (t[k + 1] - tau) / h, B = (tau - t[k]) / h;
    if constexpr (derivative == 0)
      return A * g[k] + B * g[k + 1] + ((A * A * A - A) * m[k] + (B * B * B - B) * m[k + 1]) * h * h / 6;
    else if constexpr (derivative == 1)
      return (g[k + 1] - g[k]) / h - (3 * A * A - 1) / 6 * h * m[k] + (3 * B * B - 1) / 6 * h * m[k + 1];
    else return A * m[k] + B * m[k + 1];
  }
  double value(double tau) const override { return eval<0>(tau); }
  double rate(double tau) const override { return eval<1>(tau); }
  double acceleration(double tau) const override { return eval<2>(tau); }
  std::string describe() const override
  {
    return "table of " + std::to_string(t.size()) + " points (clamped cubic spline)";
  }
};

}  // namespace

MotionPtr hold() { return std::make_shared<Hold>(); }
MotionPtr cosine_ramp(double amplitude, double omega) { return std::make_shared<CosineRamp>(amplitude, omega); }
MotionPtr sine(double amplitude, double omega) { return std::make_shared<Sine>(amplitude, omega); }
MotionPtr ramp(double rate) { return std::make_shared<Ramp>(rate); }

MotionPtr table(const std::vector<double>& times, const std::vector<double>& values)
{
  if (times.size() < 2 || times.size() != values.size())
    throw Error("table motion: need at least two points, one value per time");
  if (times[0] != 0.0) throw Error("table motion: the first time must be 0");
  for (std::size_t i = 1; i < times.size(); ++i)
    if (!(times[i] > times[i - 1])) throw Error("table motion: times must increase strictly");
  return std::make_shared<Table>(times, values);
}

}  // namespace flexarm::dae
