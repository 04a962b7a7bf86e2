#include "flexarm/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "flexarm/error.hpp"

namespace flexarm {

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const Observer& observe)
{
  const double t_end = options.t_end, dt = options.output_interval;
  if (!(t_end > 0.0) || !(dt > 0.0)) throw Error("simulate: t_end and output_interval must be positive");
  std::vector<double> bounds{0.0};
  for (double b : options.disturbance.breakpoints())
    if (b > 0.0 && b < t_end) bounds.push_back(b);
  bounds.push_back(t_end);
  std::vector<Eigen::Index> target;  // actuator of each pulse, bound once
  for (const auto& p : options.disturbance.pulses) target.push_back(dae.system().actuator(p.actuator));
  Eigen::VectorXd d(dae.system().n_actuators());
  auto disturbance_on = [&](double a, double b) -> const Eigen::VectorXd& {
    d.setZero();
    for (std::size_t i = 0; i < target.size(); ++i)
      if (control::InputDisturbance::acts_on(options.disturbance.pulses[i], a, b))
        d[target[i]] += options.disturbance.pulses[i].value;
    return d;
  };

  Eigen::VectorXd y(dae.size()), yp(dae.size());
  dae.set_disturbance(disturbance_on(bounds[0], bounds[1]));
  if (options.start_at_equilibrium) {
    y = dae.steady_state(0.0);
    yp.setZero();
    dae.make_consistent(0.0, y, yp);
  } else {
    dae.initial_state(0.0, y, yp);
  }
  integrator::IdaIntegrator ida(dae, options.ida, 0.0, y, yp);
  SimulationResult result;
  observe(0.0, y, yp);
  ++result.rows;

  const double eps = 1e-9 * dt;  // output times this close to a bound are the bound
  long k = 1;
  for (std::size_t s = 0; s + 1 < bounds.size(); ++s) {
    const double a = bounds[s], b = bounds[s + 1];
    if (s > 0) {
      y = ida.y();
      yp = ida.yp();
      dae.set_disturbance(disturbance_on(a, b));
      dae.make_consistent(a, y, yp);
      // The input jumped: start again with a step no longer than the last one, nor than a
      // tenth of an output interval (IDA shortens it further if the error test asks).
      ida.restart(a, y, yp, std::min(ida.stats().last_step, 0.1 * dt));
    }
    ida.set_stop_time(b);
    double t_reached = a;
    for (;; ++k) {
      double t_out = double(k) * dt;
      if (t_out > b + eps) break;
      if (std::abs(t_out - b) <= eps) t_out = b;
      t_reached = ida.advance_to(t_out);
      result.t_reached = t_reached;
      observe(t_out, ida.y(), ida.yp());
      ++result.rows;
    }
    if (t_reached < b) result.t_reached = ida.advance_to(b);
  }
  result.stats = ida.stats();
  return result;
}

}  // namespace flexarm
