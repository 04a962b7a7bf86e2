#include "flexarm/analysis/sampled_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "flexarm/analysis/propagator.hpp"
#include "flexarm/control/held_command.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

SampledPlant sampled_plant(const dae::MechanicalSystem& system, const std::vector<std::string>& readings,
                           const std::vector<std::string>& actuators)
{
  const control::HeldCommand hold(actuators);
  SampledPlant p;
  p.loop = linearize(system, hold);
  if (p.loop.driven())
    throw ConfigError("the sampled loop's spectrum: a prescribed motion drives the loop, and its generator's "
                      "states have no stability to speak of");
  const Index nz = p.loop.size(), na = system.n_actuators(), nu = Index(actuators.size());
  p.S = Eigen::MatrixXd::Zero(na, nu);
  for (Index j = 0; j < nu; ++j) p.S(system.actuator(actuators[std::size_t(j)]), j) = 1.0;
  const Index nm = Index(readings.size());
  p.R.resize(nm, nz);
  p.R_u.resize(nm, nu);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz), d = Eigen::VectorXd::Zero(na);
  for (Index k = 0; k < nm; ++k) {
    const dae::Functional& f = system.reading(readings[std::size_t(k)]).functional;
    const double at_zero = read(f, state(p.loop, z, d));
    for (Index i = 0; i < nz; ++i) {
      z[i] = 1.0;
      p.R(k, i) = read(f, state(p.loop, z, d)) - at_zero;
      z[i] = 0.0;
    }
    for (Index j = 0; j < nu; ++j) {
      d = p.S.col(j);
      p.R_u(k, j) = read(f, state(p.loop, z, d)) - at_zero;
    }
    d.setZero();
  }
  return p;
}

Eigen::MatrixXd one_period_map(const SampledPlant& plant, const control::Linearization& law, double period,
                               double delay)
{
  if (!(period > 0.0) || !(delay >= 0.0)) throw Error("one_period_map: the period must be > 0 and the delay >= 0");
  const Index nz = plant.loop.size(), nu = plant.S.cols(), nx = law.rate_by_state.rows();
  // delay = n T + e, 0 <= e < T (an e within round-off of T is the next whole period).
  auto n = Index(std::floor(delay / period));
  double e = delay - double(n) * period;
  if (e >= period * (1.0 - 1e-12)) {
    ++n;
    e = 0.0;
  }
  if (e <= 1e-12 * period) e = 0.0;
  const Index nw = (n + 1) * nu, N = nz + nx + nw;
  // Each period of delay adds the commands in flight as states; the dense eigensolver takes
  // about 20 s at 1000 states (measured on this machine's kind, 2 cores).
  if (double(n + 1) * double(nu) + double(nz + nx) > 4000.0)
    throw ConfigError(formatted("the sampled loop's spectrum: a delay of %g s is %ld periods of %g s, whose commands "
                                "in flight would make the one-period map more than 4000 states; use a longer "
                                "period or a shorter delay",
                                delay, long(n), period));
  // Φ and Γ_u over the part of the period before the oldest command is replaced (e) and after.
  const Propagator late = propagator(plant.loop, period - e);
  const Eigen::MatrixXd gamma_late = late.gamma.rightCols(plant.S.rows()) * plant.S;
  Eigen::MatrixXd P = late.phi, Q = Eigen::MatrixXd::Zero(nz, nu);
  if (e > 0.0) {
    const Propagator early = propagator(plant.loop, e);
    P = late.phi * early.phi;
    Q = late.phi * early.gamma.rightCols(plant.S.rows()) * plant.S;
  }
  // The readings see the command held before t_k: the oldest one still in the state, w_{n+1}.
  const Index oldest = nz + nx + n * nu;
  Eigen::MatrixXd reading = Eigen::MatrixXd::Zero(plant.R.rows(), N);  // m_k in terms of the state
  reading.leftCols(nz) = plant.R;
  reading.middleCols(oldest, nu) = plant.R_u;
  Eigen::MatrixXd command = law.command_by_reading * reading;  // u_k
  if (nx > 0) command.middleCols(nz, nx) += law.command_by_state;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(N, N);
  M.topRows(nz).leftCols(nz) = P;
  M.topRows(nz).middleCols(oldest, nu) += Q;
  if (n == 0) M.topRows(nz) += gamma_late * command;
  else M.topRows(nz).middleCols(oldest - nu, nu) += gamma_late;
  if (nx > 0) {
    M.middleRows(nz, nx) = law.rate_by_reading * reading;
    M.middleRows(nz, nx).middleCols(nz, nx) += law.rate_by_state;
  }
  M.middleRows(nz + nx, nu) = command;  // w_1 ← u_k, w_j ← w_{j−1}
  for (Index j = 1; j <= n; ++j) M.block(nz + nx + j * nu, nz + nx + (j - 1) * nu, nu, nu).setIdentity();
  return M;
}

SampledSpectrum sampled_spectrum(const SampledPlant& plant, const control::SampledController& law, double delay)
{
  if (!law.is_linear())
    throw ConfigError("the sampled loop's spectrum needs a linear law; " + law.name() + " does not declare itself one");
  const Index nm = plant.R.rows(), nu = plant.S.cols(), nx = law.n_states();
  control::Linearization lin;
  lin.resize(nu, nm, nx);
  const Eigen::VectorXd m = Eigen::VectorXd::Zero(nm), x = Eigen::VectorXd::Zero(nx);
  law.linearize(0.0, m, x, lin);
  const double T = law.sample_period();
  const Eigen::MatrixXd M = one_period_map(plant, lin, T, delay);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(M, false);
  if (solver.info() != Eigen::Success) throw NumericalError("the sampled loop's spectrum: the eigensolver failed");
  SampledSpectrum s;
  s.period = T;
  s.delay = delay;
  s.states = M.rows();
  s.roundoff = 10.0 * std::numeric_limits<double>::epsilon() * M.cwiseAbs().colwise().sum().maxCoeff();
  for (Index i = 0; i < M.rows(); ++i) s.multipliers.push_back(solver.eigenvalues()[i]);
  std::sort(s.multipliers.begin(), s.multipliers.end(), [](auto a, auto b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  for (const auto& z : s.multipliers) {
    s.equivalent.push_back(std::log(z) / T);
    s.largest = std::max(s.largest, std::abs(z));
  }
  return s;
}

PeriodScan scan_sample_periods(const SampledPlant& plant, const control::Controller& law,
                               const std::vector<double>& periods, double delay)
{
  PeriodScan scan;
  scan.largest_stable = std::numeric_limits<double>::quiet_NaN();
  auto at = [&](double T) { return sampled_spectrum(plant, control::SampledLaw(law, T), delay); };
  for (const double T : periods) scan.at.push_back(at(T));
  std::size_t first = 0;
  while (first < scan.at.size() && !scan.at[first].unstable()) ++first;
  bool marginal = false;
  for (std::size_t i = 0; i < first; ++i) marginal = marginal || !scan.at[i].stable();
  if (first == scan.at.size()) {
    scan.reason = marginal ? "no period asked is unstable beyond round-off; some are marginal (a multiplier within "
                             "round-off of the unit circle)"
                           : "stable at every period asked";
    return scan;
  }
  if (first == 0) {
    scan.reason = "unstable already at the smallest period asked";
    return scan;
  }
  double lo = periods[first - 1], hi = periods[first];
  while (hi - lo > 1e-6 * lo) {
    const double mid = 0.5 * (lo + hi);
    (at(mid).unstable() ? hi : lo) = mid;
  }
  scan.largest_stable = lo;
  scan.stable_below = at(lo).stable();
  return scan;
}

}  // namespace flexarm::analysis
