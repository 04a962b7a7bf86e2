#include "flexarm/control/sampled_controller.hpp"

#include <algorithm>
#include <cmath>

#include "flexarm/error.hpp"

namespace flexarm::control {

void SampledController::linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const
{
  const Eigen::Index ns = x.size(), nm = m.size();
  auto& w = lin.work;
  w.x = x;
  command(t, m, w.x, w.u0);
  w.g0 = w.x;
  auto step_for = [](double value) { return 1e-7 * std::max(1.0, std::abs(value)); };
  w.m = m;
  for (Eigen::Index k = 0; k < nm; ++k) {
    const double h = step_for(m[k]);
    w.m[k] += h;
    w.x = x;
    command(t, w.m, w.x, w.u);
    lin.command_by_reading.col(k) = (w.u - w.u0) / h;
    if (ns > 0) lin.rate_by_reading.col(k) = (w.x - w.g0) / h;
    w.m[k] = m[k];
  }
  for (Eigen::Index s = 0; s < ns; ++s) {
    const double h = step_for(x[s]);
    w.x = x;
    w.x[s] += h;
    command(t, m, w.x, w.u);
    lin.command_by_state.col(s) = (w.u - w.u0) / h;
    lin.rate_by_state.col(s) = (w.x - w.g0) / h;
  }
}

SampledLaw::SampledLaw(const Controller& law, double period) : law_(law), period_(period)
{
  if (!(period > 0.0) || !std::isfinite(period)) throw Error("SampledLaw: the sample period must be positive");
  rate_.setZero(law.n_states());
}

void SampledLaw::command(double t_k, const ConstVector& m, Vector x, Vector u) const
{
  law_.command(t_k, m, x, u);
  if (x.size() == 0) return;
  law_.state_rates(t_k, m, x, rate_);
  x += period_ * rate_;
}

void SampledLaw::linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const
{
  law_.linearize(t, m, x, lin);
  lin.rate_by_reading *= period_;
  lin.rate_by_state *= period_;
  lin.rate_by_state.diagonal().array() += 1.0;
}

}  // namespace flexarm::control
