// IdaIntegrator on a DAE with a closed-form solution: a constrained two-mass oscillator in
// the stabilised index-2 (Gear–Gupta–Leimkuhler) form the arm model uses.
#include "flexarm/integrator/ida_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"
#include "flexarm/math_constants.hpp"

using flexarm::integrator::IdaIntegrator;
using flexarm::integrator::IdaOptions;

namespace {

using flexarm::pi;

/// Masses m1, m2 on springs k1, k2 to ground, tied by G q = x1 − x2 = 0. Unknowns
/// y = (x1, x2, v1, v2, λ, μ); residual
///   q̇ − v + Gᵀμ = 0,  M v̇ + K q − Gᵀλ = 0,  G q = 0,  G v = 0,  with Gᵀ = (1, −1).
///
/// Exact solution: with x1 = x2 = x the sum of the two force rows gives
/// (m1 + m2) ẍ + (k1 + k2) x = 0, so x = X cos ωt, ω² = (k1 + k2)/(m1 + m2), v = ẋ and μ = 0.
/// The first force row, m1 ẍ + k1 x = λ, gives λ = (k1 − m1 ω²) X cos ωt (the second,
/// m2 ẍ + k2 x = −λ, gives the same since (k1 + k2) = (m1 + m2) ω²).
struct ConstrainedOscillator final : flexarm::dae::ResidualProblem {
  double m1 = 1.0, m2 = 3.0, k1 = 5.0, k2 = 7.0, X = 0.2;  // ω² = 3, λ = 2X cos ωt
  double omega = std::sqrt((k1 + k2) / (m1 + m2));
  flexarm::dae::JacobianPattern pattern;

  ConstrainedOscillator()
  {
    // Column j lists the rows where y_j or ẏ_j appears; jacobian_values follows this layout.
    pattern.n = 6;
    pattern.col_ptr = {0, 3, 6, 9, 12, 14, 16};
    pattern.row_index = {0, 2, 4,  // x1
                         1, 3, 4,  // x2
                         0, 2, 5,  // v1
                         1, 3, 5,  // v2
                         2, 3,     // λ
                         0, 1};    // μ
  }

  Eigen::Index size() const override { return 6; }

  void residual(double, const ConstVector& y, const ConstVector& yp, Vector r) const override
  {
    const double x1 = y[0], x2 = y[1], v1 = y[2], v2 = y[3], lambda = y[4], mu = y[5];
    r[0] = yp[0] - v1 + mu;
    r[1] = yp[1] - v2 - mu;
    r[2] = m1 * yp[2] + k1 * x1 - lambda;
    r[3] = m2 * yp[3] + k2 * x2 + lambda;
    r[4] = x1 - x2;
    r[5] = v1 - v2;
  }

  const flexarm::dae::JacobianPattern& jacobian_pattern() const override { return pattern; }

  void jacobian_values(double, double cj, const ConstVector&, const ConstVector&, double* v) const override
  {
    // ∂F_i/∂y_j + cj ∂F_i/∂ẏ_j at the pattern's (row i, column j), column by column.
    const double values[16] = {cj, k1,      1,   // x1: rows 0, 2, 4
                               cj, k2,      -1,  // x2: rows 1, 3, 4
                               -1, cj * m1, 1,   // v1: rows 0, 2, 5
                               -1, cj * m2, -1,  // v2: rows 1, 3, 5
                               -1, 1,            // λ: rows 2, 3
                               1,  -1};          // μ: rows 0, 1
    std::copy(values, values + 16, v);
  }

  Eigen::VectorXd differential_ids() const override { return (Eigen::VectorXd(6) << 1, 1, 1, 1, 0, 0).finished(); }

  /// The exact (y, ẏ) at time t.
  void exact(double t, Eigen::VectorXd& y, Eigen::VectorXd& yp) const
  {
    const double c = std::cos(omega * t), s = std::sin(omega * t), w2 = omega * omega;
    const double lambda_amp = (k1 - m1 * w2) * X;
    y.resize(6);
    yp.resize(6);
    y << X * c, X * c, -omega * X * s, -omega * X * s, lambda_amp * c, 0;
    yp << -omega * X * s, -omega * X * s, -w2 * X * c, -w2 * X * c, -omega * lambda_amp * s, 0;
  }
};

IdaOptions tight_options()
{
  IdaOptions o;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  return o;
}

/// Largest deviations from the exact solution seen at the output times, each relative to
/// its amplitude (X, ωX, |λ| amplitude), and the constraints relative to the same.
struct Errors {
  double q = 0, v = 0, lambda = 0, mu = 0, Gq = 0, Gv = 0;
};

void accumulate(const ConstrainedOscillator& p, double t, const Eigen::VectorXd& y, Errors& e)
{
  Eigen::VectorXd ye, ype;
  p.exact(t, ye, ype);
  const double v_amp = p.omega * p.X, lambda_amp = std::abs(p.k1 - p.m1 * p.omega * p.omega) * p.X;
  e.q = std::max(e.q, (y.head(2) - ye.head(2)).lpNorm<Eigen::Infinity>() / p.X);
  e.v = std::max(e.v, (y.segment(2, 2) - ye.segment(2, 2)).lpNorm<Eigen::Infinity>() / v_amp);
  e.lambda = std::max(e.lambda, std::abs(y[4] - ye[4]) / lambda_amp);
  e.mu = std::max(e.mu, std::abs(y[5]) / v_amp);
  e.Gq = std::max(e.Gq, std::abs(y[0] - y[1]) / p.X);
  e.Gv = std::max(e.Gv, std::abs(y[2] - y[3]) / v_amp);
}

// Bounds on the errors relative to amplitude over 10 periods at rtol 1e-8, atol 1e-10.
// The global (mostly phase) error grows with the number of periods; measured: q, v and λ
// 8e-7 in one run, 1.1e-6 with the restart (which starts again at order 1). 1e-5 leaves a
// margin of ~10× for other compilers and SUNDIALS builds, yet fails if the tolerances are
// not passed on (rtol 1e-6 gives 4e-5 to 7e-5) or the restart misses its state.
constexpr double q_bound = 1e-5, v_bound = 1e-5, lambda_bound = 1e-5;
// G q = 0 and G v = 0 are rows without ẏ that every Newton iterate satisfies to round-off:
// measured 6e-16 (3ε), bound 1e-12. μ is exactly 0 up to round-off of G q̇ from the BDF
// differences: measured 3e-13, bound 1e-10. Both fail (G q 4e-12, μ 2e-6) when
// ida_integrator.cpp's IDASetLinearSolutionScaling(SUNFALSE) is switched back on, and fail
// for an inexact constraint row in the Jacobian.
constexpr double constraint_bound = 1e-12, mu_bound = 1e-10;

void check_errors(const Errors& e)
{
  INFO("max relative errors: q " << e.q << ", v " << e.v << ", lambda " << e.lambda << ", mu " << e.mu << ", G q "
                                 << e.Gq << ", G v " << e.Gv);
  CHECK(e.q < q_bound);
  CHECK(e.v < v_bound);
  CHECK(e.lambda < lambda_bound);
  CHECK(e.mu < mu_bound);
  CHECK(e.Gq < constraint_bound);
  CHECK(e.Gv < constraint_bound);
}

}  // namespace

TEST_CASE("ConstrainedOscillator: the test problem's Jacobian matches its residual", "[integrator][ida]")
{
  // The residual is linear, so a unit difference quotient along (e_j, c_j e_j) is exact up
  // to round-off of O(1) numbers: 1e-12 absolute.
  const ConstrainedOscillator p;
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(6, 0.1, 0.6), yp = -y;
  const double cj = 37.0;
  std::vector<double> values(p.pattern.nnz());
  p.jacobian_values(0.0, cj, y, yp, values.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 6);
  for (Eigen::Index j = 0; j < 6; ++j)
    for (auto k = p.pattern.col_ptr[std::size_t(j)]; k < p.pattern.col_ptr[std::size_t(j) + 1]; ++k)
      J(p.pattern.row_index[std::size_t(k)], j) = values[std::size_t(k)];
  Eigen::VectorXd r0(6), r1(6);
  p.residual(0.0, y, yp, r0);
  for (Eigen::Index j = 0; j < 6; ++j) {
    Eigen::VectorXd y1 = y, yp1 = yp;
    y1[j] += 1.0;
    yp1[j] += cj;
    p.residual(0.0, y1, yp1, r1);
    INFO("column " << j << ": difference " << (r1 - r0).transpose() << ", Jacobian " << J.col(j).transpose());
    CHECK((r1 - r0 - J.col(j)).norm() < 1e-12 * cj);
  }
}

TEST_CASE("IdaIntegrator follows the exact solution of a constrained oscillator", "[integrator][ida]")
{
  const ConstrainedOscillator p;
  Eigen::VectorXd y0, yp0;
  p.exact(0.0, y0, yp0);  // consistent: q = (X, X), v = 0, v̇ = −ω² q, λ(0) = (k1 − m1ω²)X, μ = 0
  IdaIntegrator ida(p, tight_options(), 0.0, y0, yp0);

  const double period = 2 * pi / p.omega, t_end = 10 * period;
  const int n_out = 200;
  Errors e;
  for (int i = 1; i <= n_out; ++i) {
    const double t = t_end * i / n_out;
    CHECK(ida.advance_to(t) == t);
    accumulate(p, t, ida.y(), e);
  }
  check_errors(e);
}

TEST_CASE("IdaIntegrator stops at a stop time and restarts from a new state there", "[integrator][ida]")
{
  // The first leg runs at half the amplitude (by linearity also an exact solution); the
  // restart then switches to the full one, so a restart that kept IDA's own history would
  // be off by X/2 instead of passing unnoticed.
  const ConstrainedOscillator p;
  ConstrainedOscillator half;
  half.X = p.X / 2;
  const double period = 2 * pi / p.omega, t_mid = 3.3 * period, t_end = 10 * period;
  Eigen::VectorXd y, yp;
  half.exact(0.0, y, yp);
  IdaIntegrator ida(p, tight_options(), 0.0, y, yp);

  ida.set_stop_time(t_mid);
  Errors e;
  for (double t : {0.5 * t_mid, t_mid}) {
    CHECK(ida.advance_to(t) == t);
    accumulate(half, t, ida.y(), e);
  }
  // Past the stop time is refused until it is moved.
  CHECK_THROWS_AS(ida.advance_to(t_mid + 0.1), flexarm::Error);

  p.exact(t_mid, y, yp);
  ida.restart(t_mid, y, yp, 1e-3 * period);
  ida.set_stop_time(t_end);
  for (int i = 1; i <= 100; ++i) {
    const double t = t_mid + (t_end - t_mid) * i / 100;
    CHECK(ida.advance_to(t) == t);
    accumulate(p, t, ida.y(), e);
  }
  check_errors(e);
}

TEST_CASE("IdaIntegrator throws SolverError when max_steps run out before the output time", "[integrator][ida]")
{
  const ConstrainedOscillator p;
  Eigen::VectorXd y0, yp0;
  p.exact(0.0, y0, yp0);
  IdaOptions o = tight_options();
  o.max_steps = 5;  // a period needs hundreds of steps at rtol 1e-8
  IdaIntegrator ida(p, o, 0.0, y0, yp0);
  const double t_target = 2 * pi / p.omega;
  try {
    ida.advance_to(t_target);
    FAIL("advance_to returned although max_steps = 5 cannot reach one period");
  } catch (const flexarm::SolverError& err) {
    // It reports where the integrator stood after its 5 steps: past t0, short of the target.
    INFO("SolverError at t = " << err.time() << ": " << err.what());
    CHECK(err.time() > 0.0);
    CHECK(err.time() < t_target);
    CHECK(ida.stats().steps == o.max_steps);  // all the steps allowed, and no more
    CHECK(std::string(err.what()).find("max_steps") != std::string::npos);
  }
}

TEST_CASE("IdaIntegrator says why it cannot start from rates too large to weigh", "[integrator][ida]")
{
  // The oscillator at X = 1e300 rad, ω² = 3: |v̇| = 3e300, and |v̇|/(rtol |v| + atol) overflows.
  // IDA's first step, 0.5/‖ẏ‖ with that norm infinite, is then 0, which IDA reports as
  // "tstop = … is behind current t" (IDA_ILL_INPUT).
  ConstrainedOscillator p;
  p.X = 1e300;
  Eigen::VectorXd y0, yp0;
  p.exact(0.0, y0, yp0);
  IdaIntegrator ida(p, tight_options(), 0.0, y0, yp0);
  ida.set_stop_time(1.0);
  try {
    ida.advance_to(0.1);
    FAIL("advance_to returned from an unweighable start");
  } catch (const flexarm::SolverError& err) {
    const std::string what = err.what();
    INFO(what);
    CHECK(err.time() == 0.0);
    CHECK(what.find("cannot take a first step") != std::string::npos);
    CHECK(what.find("component 2 of the state") != std::string::npos);  // v̇₁ = −ω² X, the first of the largest
    CHECK(what.find("3e+300") != std::string::npos);
    CHECK(what.find("tstop") == std::string::npos);
  }
}
