#include <algorithm>
#include <cmath>
#include <optional>

#include "flexarm/dae/contact_switch.hpp"
#include "flexarm/integrator/ida_integrator.hpp"
#include "stepper.hpp"

namespace flexarm::stepping {

namespace {

class IdaStepper final : public Stepper {
 public:
  IdaStepper(dae::ClosedLoopDae& dae, const SimulationOptions& options) : dae_(dae), dt_(options.output_interval)
  {
    Eigen::VectorXd y(dae.size()), yp(dae.size());
    if (dae.contact_law().unilateral) switch_.emplace(dae);
    if (starts_open(options)) {
      switch_->open_start(dae, options.initial_gap, options.approach_velocity, y, yp);
    } else if (options.start_at_equilibrium) {
      y = dae.steady_state(0.0);
      yp.setZero();
      dae.make_consistent(0.0, y, yp);
    } else {
      dae.initial_state(0.0, y, yp);
    }
    if (switch_) switch_->settle(0.0, dae, y, yp, initial_events);
    ida_.emplace(dae, options.ida, 0.0, y, yp);
  }
  void begin_interval(double a, double b) override
  {
    if (a > 0.0 && a != held_at_) {
      Eigen::VectorXd y = ida_->y(), yp = ida_->yp();
      dae_.make_consistent(a, y, yp);
      // The input jumped: start again with a step no longer than the last one, nor than a
      // tenth of an output interval (IDA shortens it further if the error test asks).
      ida_->restart(a, y, yp, std::min(ida_->stats().last_step, 0.1 * dt_));
    }
    b_ = b;
    ida_->set_stop_time(b);
  }
  bool advance_to(double t, bool) override
  {
    if (!switch_) {
      (void)ida_->advance_to(t);
      return false;
    }
    const std::optional<double> at = ida_->advance_to_event(
        t, [this](double, const Eigen::VectorXd& y, const Eigen::VectorXd&) { return switch_->value(dae_, y); });
    if (!at) return false;
    t_ = *at;
    // One Newton step back from the tolerance's root to the quantity's own (1e-12 m over the
    // speed at an impact), where IDA's interpolant still reaches.
    const double back = switch_->root_lag(dae_, ida_->y(), ida_->yp());
    if (back > 0.0 && ida_->interpolate_at(t_ - back)) t_ -= back;
    return true;
  }
  void hold(double t, const Eigen::VectorXd&) override
  {
    Eigen::VectorXd y = ida_->y(), yp = ida_->yp();
    dae_.make_consistent(t, y, yp);
    ida_->restart(t, y, yp, std::min(ida_->stats().last_step, 0.1 * dt_));
    held_at_ = t;  // the interval that begins here needs no second restart
  }
  void switch_contact(std::vector<dae::ContactEvent>& events) override
  {
    Eigen::VectorXd y = ida_->y(), yp = ida_->yp();
    const std::size_t before = events.size();
    switch_->apply(t_, dae_, y, yp, events);
    // As after a jump of the input. A velocity jump starts the arm's fastest modes at once,
    // and IDA halves its way down to their time scale by error-test failures, of which it
    // allows only ten: after an impact, start a thousand times shorter.
    bool jumped = false;
    for (std::size_t i = before; i < events.size(); ++i) jumped = jumped || events[i].impulse != 0.0;
    ida_->restart(t_, y, yp, std::min(ida_->stats().last_step, 0.1 * dt_) * (jumped ? 1e-3 : 1.0));
    ida_->set_stop_time(b_);
  }
  void contact_values(double& gap, double& force) const override
  {
    gap = dae_.gap(ida_->y());
    force = dae_.contact_force(ida_->y());
  }
  const Eigen::VectorXd& y() const override { return ida_->y(); }
  const Eigen::VectorXd& yp() const override { return ida_->yp(); }
  integrator::IdaStats stats() const override { return ida_->stats(); }

 private:
  dae::ClosedLoopDae& dae_;
  double dt_;
  std::optional<dae::ContactSwitch> switch_;      // a unilateral contact's
  std::optional<integrator::IdaIntegrator> ida_;  // after the consistent start
  double t_ = 0.0, b_ = 0.0;
  double held_at_ = -1.0;  // the time of the last hold()
};

}  // namespace

std::unique_ptr<Stepper> ida_stepper(dae::ClosedLoopDae& dae, const SimulationOptions& options)
{
  return std::make_unique<IdaStepper>(dae, options);
}

}  // namespace flexarm::stepping
