#include "flexarm/control/controller.hpp"

#include <algorithm>
#include <cmath>

namespace flexarm::control {

void Linearization::resize(Eigen::Index n_commands, Eigen::Index n_readings, Eigen::Index n_states)
{
  command_by_reading.setZero(n_commands, n_readings);
  command_by_state.setZero(n_commands, n_states);
  rate_by_reading.setZero(n_states, n_readings);
  rate_by_state.setZero(n_states, n_states);
  work.m.setZero(n_readings);
  work.x.setZero(n_states);
  work.u0.setZero(n_commands);
  work.u.setZero(n_commands);
  work.g0.setZero(n_states);
  work.g.setZero(n_states);
}

void Controller::state_rates(double /*t*/, const ConstVector& /*m*/, const ConstVector& /*x*/, Vector x_dot) const
{
  x_dot.setZero();
}

void Controller::linearize(double t, const ConstVector& m, const ConstVector& x, Linearization& lin) const
{
  const Eigen::Index ns = x.size(), nm = m.size();
  auto& w = lin.work;
  command(t, m, x, w.u0);
  if (ns > 0) state_rates(t, m, x, w.g0);
  auto step_for = [](double value) { return 1e-7 * std::max(1.0, std::abs(value)); };
  w.m = m;
  for (Eigen::Index k = 0; k < nm; ++k) {
    const double h = step_for(m[k]);
    w.m[k] += h;
    command(t, w.m, x, w.u);
    lin.command_by_reading.col(k) = (w.u - w.u0) / h;
    if (ns > 0) {
      state_rates(t, w.m, x, w.g);
      lin.rate_by_reading.col(k) = (w.g - w.g0) / h;
    }
    w.m[k] = m[k];
  }
  w.x = x;
  for (Eigen::Index s = 0; s < ns; ++s) {
    const double h = step_for(x[s]);
    w.x[s] += h;
    command(t, m, w.x, w.u);
    state_rates(t, m, w.x, w.g);
    lin.command_by_state.col(s) = (w.u - w.u0) / h;
    lin.rate_by_state.col(s) = (w.g - w.g0) / h;
    w.x[s] = x[s];
  }
}

}  // namespace flexarm::control
