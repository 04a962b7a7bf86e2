#include "flexarm/analysis/propagator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <unsupported/Eigen/MatrixFunctions>

namespace flexarm::analysis {

using Index = Eigen::Index;

namespace {

/// l·e^{N} for a few rows l and ‖N‖₁ ≲ 3, by the Taylor series (terms until they stop
/// counting).
Eigen::MatrixXd rows_times_exp(const Eigen::MatrixXd& l, const Eigen::MatrixXd& N)
{
  Eigen::MatrixXd sum = l, term = l;
  for (int k = 1; k <= 60; ++k) {
    term = term * N / double(k);
    sum += term;
    if (term.cwiseAbs().maxCoeff() <= 0x1p-60 * sum.cwiseAbs().maxCoeff()) break;
  }
  return sum;
}

/// The level s of Eigen's scaling and squaring of a matrix with 1-norm `norm`: e^{N} is its
/// Padé approximant at N/2^s, squared s times (MatrixExponential.h's rule, so that
/// (2^{−s}N).exp() squared s times is bit for bit N.exp()).
int eigen_squarings(double norm)
{
  if (norm < 2.097847961257068) return 0;
  int s = 0;
  std::frexp(norm / 5.371920351148152, &s);
  return std::max(s, 0);
}

/// The instrument's rows [X Φ_F] of e^{[N 0; K F]·τ} at the finest level, where both ‖Nτ‖₁ and
/// ‖Fτ‖₁ are at most 1/2: a short series. `input`: f = input · (z, 1, d); `wh` = ωh.
struct InstrumentRows {
  Eigen::MatrixXd X;
  Eigen::Matrix2d Phi;
};

InstrumentRows finest_rows(const Eigen::MatrixXd& augmented, const Eigen::RowVectorXd& input, double wh, double tau)
{
  const Eigen::Matrix2d Fhat{{0.0, 1.0}, {-1.0, -dae::OutputFilter::two_zeta()}};
  InstrumentRows rows{Eigen::MatrixXd::Zero(2, augmented.cols()), Eigen::Matrix2d::Identity()};
  Eigen::MatrixXd xterm = rows.X;
  Eigen::Matrix2d yterm = rows.Phi;
  for (int k = 1; k <= 60; ++k) {
    xterm = (xterm * augmented * tau + yterm.col(1) * input * (wh * tau)) / double(k);
    yterm = yterm * Fhat * (wh * tau) / double(k);
    rows.X += xterm;
    rows.Phi += yterm;
    if (xterm.cwiseAbs().maxCoeff() <= 0x1p-60 * rows.X.cwiseAbs().maxCoeff() &&
        yterm.cwiseAbs().maxCoeff() <= 0x1p-60 * rows.Phi.cwiseAbs().maxCoeff())
      break;
  }
  return rows;
}

/// With the instrument, e^{[N 0; K F]} = [e^N 0; X e^F] (N the mechanics, K its input row, F
/// its own block, all times h). One exponential of the whole matrix would scale and square the
/// mechanics as often as the instrument's ωh asks, and an instrument much faster than the arm
/// then spoils the arm (measured: ω = 1e8 rad/s moved θ(0.2 s) from 0.088 to 0.025 rad). Here
/// e^N is the mechanics' own exponential, untouched by the instrument, and the instrument's
/// rows follow the squaring from a level fine enough for both blocks: X ← X e^N + e^F X,
/// e^F ← (e^F)², with e^N at the finer levels applied to X by its series.
Propagator with_instrument(const LtiClosedLoop& loop, const Eigen::MatrixXd& augmented, double h)
{
  const Index n = loop.n_mechanics(), m = 1 + loop.E.cols(), nm = n + m;
  const int sN = eigen_squarings(augmented.cwiseAbs().colwise().sum().maxCoeff());
  const double wh = loop.instrument.omega * h;
  Eigen::RowVectorXd input = Eigen::RowVectorXd::Zero(nm);  // f = input · (z, 1, d)
  input.head(n) = loop.instrument.by_z;
  input[n] = loop.instrument.f0;
  input.tail(m - 1) = loop.instrument.by_d;
  int s = sN;
  const double normN = augmented.cwiseAbs().colwise().sum().maxCoeff(),
               normF = (1.0 + dae::OutputFilter::two_zeta()) * wh;
  while (std::ldexp(std::max(normN, normF), -s) > 0.5) ++s;
  auto [X, Phi] = finest_rows(augmented, input, wh, std::ldexp(1.0, -s));
  Eigen::MatrixXd E = (std::ldexp(1.0, -sN) * augmented).exp();  // e^{N/2^sN}: Eigen's own Padé
  for (int level = s - 1; level >= 0; --level) {
    const Eigen::MatrixXd Xe = level + 1 > sN ? rows_times_exp(X, std::ldexp(1.0, -(level + 1)) * augmented)
                                              : Eigen::MatrixXd(X * E);
    X = Xe + Phi * X;
    Phi = Phi * Phi;
    if (level + 1 <= sN) E *= E;  // now e^{N/2^level}
  }
  Propagator out;
  out.phi = Eigen::MatrixXd::Zero(n + 2, n + 2);
  out.phi.topLeftCorner(n, n) = E.topLeftCorner(n, n);
  out.phi.bottomLeftCorner(2, n) = X.leftCols(n);
  out.phi.bottomRightCorner(2, 2) = Phi;
  out.gamma = Eigen::MatrixXd::Zero(n + 2, m);
  out.gamma.topRows(n) = E.topRightCorner(n, m);
  out.gamma.bottomRows(2) = X.rightCols(m);
  return out;
}

}  // namespace

Propagator propagator(const LtiClosedLoop& loop, double h)
{
  const Index n = loop.n_mechanics(), m = 1 + loop.E.cols(), nm = n + m;
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(nm, nm);
  augmented.topLeftCorner(n, n) = h * loop.A;
  augmented.block(0, n, n, 1) = h * loop.b;
  augmented.topRightCorner(n, m - 1) = h * loop.E;
  if (loop.instrument.active()) return with_instrument(loop, augmented, h);
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

void nudge(const LtiClosedLoop& loop, Eigen::VectorXd& z, double delta, const Eigen::VectorXd& d)
{
  const Index nz = loop.n_mechanics();
  const Eigen::VectorXd zdot = rate(loop, z, d);
  z.head(nz) += delta * zdot.head(nz);
  // ẋ = ω(…) carries ω times the round-off of x₂ = ṡ/ω: only a slow filter may take it.
  if (loop.instrument.active() && loop.instrument.omega * std::abs(delta) <= 1e-8) z.tail(2) += delta * zdot.tail(2);
}

double roundoff_drift(const LtiClosedLoop& loop, double horizon)
{
  return std::numeric_limits<double>::epsilon() * loop.A.cwiseAbs().colwise().sum().maxCoeff() * horizon;
}

}  // namespace flexarm::analysis
