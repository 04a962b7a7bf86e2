#include "flexarm/control/controller.hpp"

#include <algorithm>
#include <cmath>

namespace flexarm::control {

void Controller::state_rates(double /*t*/, const Measurement& /*m*/, const ConstVector& /*x*/,
                             Vector x_dot) const
{
  x_dot.setZero();
}

Linearization Controller::linearize(double t, const Measurement& m, const ConstVector& x) const
{
  const Eigen::Index ns = n_states(), na = Eigen::Index(n_actuators), nm = Eigen::Index(n_channels);
  Linearization lin;
  lin.command_by_measurement.resize(na, nm);
  lin.command_by_state.resize(na, ns);
  lin.rate_by_measurement.resize(ns, nm);
  lin.rate_by_state.resize(ns, ns);

  const Command c0 = command(t, m, x);
  Eigen::VectorXd g0(ns), g(ns);
  if (ns > 0) state_rates(t, m, x, g0);
  auto step_for = [](double value) { return 1e-7 * std::max(1.0, std::abs(value)); };
  auto record = [&](Eigen::Index col, double h, const Command& c, bool by_state) {
    for (Eigen::Index a = 0; a < na; ++a) {
      const double d = (c[Actuator(a)] - c0[Actuator(a)]) / h;
      (by_state ? lin.command_by_state : lin.command_by_measurement)(a, col) = d;
    }
    if (ns > 0) (by_state ? lin.rate_by_state : lin.rate_by_measurement).col(col) = (g - g0) / h;
  };
  for (Eigen::Index k = 0; k < nm; ++k) {
    Measurement mk = m;
    const double h = step_for(m[Channel(k)]);
    mk[Channel(k)] += h;
    if (ns > 0) state_rates(t, mk, x, g);
    record(k, h, command(t, mk, x), false);
  }
  Eigen::VectorXd xk = x;
  for (Eigen::Index s = 0; s < ns; ++s) {
    const double h = step_for(x[s]);
    xk[s] += h;
    state_rates(t, m, xk, g);
    record(s, h, command(t, m, xk), true);
    xk[s] = x[s];
  }
  return lin;
}

}  // namespace flexarm::control
