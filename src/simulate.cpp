#include "flexarm/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/analysis/propagator.hpp"
#include "flexarm/error.hpp"
#include "flexarm/trace/linear_rows.hpp"

namespace flexarm {

namespace {

/// How a method moves the closed loop: a start, a new interval (the input jumped), and an
/// advance to a later time within the interval, after which y and yp hold the state there
/// and row() the trace row of the columns it was given.
struct Stepper {
  virtual ~Stepper() = default;
  virtual void begin_interval(double a, double b) = 0;
  /// `whole_row_interval`: from one output time kΔt to the next, (k+1)Δt.
  virtual void advance_to(double t, bool whole_row_interval) = 0;
  virtual const Eigen::VectorXd& y() const = 0;
  virtual const Eigen::VectorXd& yp() const = 0;
  virtual void row(const dae::ClosedLoopDae& dae, const std::vector<trace::Column>& columns, double t,
                   std::vector<double>& out) const
  {
    trace::evaluate(columns, dae, t, y(), yp(), out);
  }
  [[nodiscard]] virtual integrator::IdaStats stats() const { return {}; }
};

class IdaStepper final : public Stepper {
 public:
  IdaStepper(dae::ClosedLoopDae& dae, const SimulationOptions& options) : dae_(dae), dt_(options.output_interval)
  {
    Eigen::VectorXd y(dae.size()), yp(dae.size());
    if (options.start_at_equilibrium) {
      y = dae.steady_state(0.0);
      yp.setZero();
      dae.make_consistent(0.0, y, yp);
    } else {
      dae.initial_state(0.0, y, yp);
    }
    ida_.emplace(dae, options.ida, 0.0, y, yp);
  }
  void begin_interval(double a, double b) override
  {
    if (a > 0.0) {
      Eigen::VectorXd y = ida_->y(), yp = ida_->yp();
      dae_.make_consistent(a, y, yp);
      // The input jumped: start again with a step no longer than the last one, nor than a
      // tenth of an output interval (IDA shortens it further if the error test asks).
      ida_->restart(a, y, yp, std::min(ida_->stats().last_step, 0.1 * dt_));
    }
    ida_->set_stop_time(b);
  }
  void advance_to(double t, bool) override { (void)ida_->advance_to(t); }
  const Eigen::VectorXd& y() const override { return ida_->y(); }
  const Eigen::VectorXd& yp() const override { return ida_->yp(); }
  integrator::IdaStats stats() const override { return ida_->stats(); }

 private:
  dae::ClosedLoopDae& dae_;
  double dt_;
  std::optional<integrator::IdaIntegrator> ida_;  // after the consistent start
};

/// z(t + h) = Φ(h) z + Γ(h)(1, d): the full output interval's propagator is computed once,
/// the partial ones at breakpoints as they come. (y, ẏ) are formed only when asked for; rows
/// of trace columns come straight from z (trace::LinearRows).
class ExactStepper final : public Stepper {
 public:
  /// `loop`: dae's closed loop (analysis::linearize of its system, controller, filter).
  ExactStepper(dae::ClosedLoopDae& dae, const SimulationOptions& options, const std::vector<trace::Column>* columns,
               analysis::LtiClosedLoop&& loop)
      : dae_(dae), loop_(std::move(loop)), dt_(options.output_interval)
  {
    full_ = analysis::propagator(loop_, dt_);
    input_.setZero(1 + dae.disturbance().size());
    input_[0] = 1.0;
    input_.tail(dae.disturbance().size()) = dae.disturbance();
    z_ = options.start_at_equilibrium ? analysis::equilibrium(loop_, dae.disturbance())
                                      : analysis::rest(loop_, dae.disturbance());
    if (columns) rows_.emplace(loop_, dae, *columns);
    check();
  }
  void begin_interval(double, double) override
  {
    input_.tail(dae_.disturbance().size()) = dae_.disturbance();  // z is continuous; u, λ follow d
    if (rows_) rows_->update_disturbance();
    formed_ = false;
  }
  void advance_to(double t, bool whole_row_interval) override
  {
    // Whole intervals are told, not inferred from t − t_: at t ~ 1e5 Δt that difference
    // differs from Δt by more than round-off of Δt.
    const double h = t - t_;
    if (whole_row_interval) {
      next_.noalias() = full_.phi * z_;
      next_.noalias() += full_.gamma * input_;
      z_.swap(next_);
    } else if (std::abs(h - dt_) <= 1e-6 * dt_) {
      // An interval within round-off of Δt (a row moved onto a breakpoint or t_end): the full
      // step and a first-order correction, exact to ((h − Δt)·|A|)², far below round-off.
      z_ = full_.phi * z_ + full_.gamma * input_;
      analysis::nudge(loop_, z_, h - dt_, dae_.disturbance());
    } else if (h > 0.0) {
      const auto partial = analysis::propagator(loop_, h);
      z_ = partial.phi * z_ + partial.gamma * input_;
    }
    t_ = t;
    formed_ = false;
    check();
  }
  const Eigen::VectorXd& y() const override
  {
    form();
    return y_;
  }
  const Eigen::VectorXd& yp() const override
  {
    form();
    return yp_;
  }
  void row(const dae::ClosedLoopDae& dae, const std::vector<trace::Column>& columns, double t,
           std::vector<double>& out) const override
  {
    if (rows_) rows_->evaluate(t, z_, out);
    else Stepper::row(dae, columns, t, out);
  }

 private:
  void check() const
  {
    if (!z_.allFinite()) throw SolverError(t_, "exact propagation: the state is not finite");
  }
  void form() const
  {
    if (formed_) return;
    analysis::to_dae(loop_, z_, dae_.disturbance(), dae_.layout(), y_, yp_);
    formed_ = true;
  }

  dae::ClosedLoopDae& dae_;
  analysis::LtiClosedLoop loop_;
  double dt_;
  analysis::Propagator full_;
  std::optional<trace::LinearRows> rows_;  // with the columns it was given
  Eigen::VectorXd input_, z_, next_;
  mutable Eigen::VectorXd y_, yp_;
  mutable bool formed_ = false;
  double t_ = 0.0;
};

}  // namespace

double exact_roundoff_drift(const dae::MechanicalSystem& system, const control::Controller& controller,
                            const dae::OutputFilter& filter, double t_end)
{
  return analysis::roundoff_drift(analysis::linearize(system, controller, filter), t_end);
}

bool motions_propagate_exactly(const dae::MechanicalSystem& system)
{
  for (const auto& m : system.motions) {
    dae::Exosystem e;
    if (m && !m->exosystem(e)) return false;
  }
  return true;
}

Method resolve_method(Method requested, const control::Controller& c, const dae::MechanicalSystem& system,
                      std::string& reason)
{
  const bool lti = propagates_exactly(c);
  if (requested == Method::automatic) {
    if (!motions_propagate_exactly(system)) {
      reason = "auto: a prescribed motion (a spline table) has no linear generator for exact propagation";
      return Method::ida;
    }
    reason = lti ? "auto: " + c.name() + " is linear and stateless, so the closed loop is LTI between breakpoints"
                 : "auto: " + c.name() + " does not declare itself linear and stateless";
    return lti ? Method::exact : Method::ida;
  }
  reason = std::string("solver.method: ") + method_name(requested);
  return requested;
}

namespace {

/// The time loop for both observers: `columns` is null when `observe_state` is the observer.
SimulationResult run(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                     const std::vector<trace::Column>* columns, const Observer& observe_state,
                     const RowObserver& observe_row)
{
  const double t_end = options.t_end, dt = options.output_interval;
  if (!(t_end > 0.0) || !(dt > 0.0)) throw Error("simulate: t_end and output_interval must be positive");
  // Rows are at t_k = kΔt, a product, never a sum. A time within rounding of a bound (a
  // breakpoint, t_end) is that bound: one test decides it, so a row is either the bound's
  // (its state is the bound's left limit, its time stays kΔt) or lies in one interval.
  const auto tolerance = [dt](double t) { return time_tolerance(t, dt); };
  std::vector<double> bounds{0.0};
  for (double b : options.disturbance.breakpoints())  // a breakpoint within rounding of another is that one
    if (b - bounds.back() > tolerance(b) && t_end - b > tolerance(t_end)) bounds.push_back(b);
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

  dae.set_disturbance(disturbance_on(bounds[0], bounds[1]));
  SimulationResult result;
  result.method = resolve_method(options.method, dae.controller(), dae.system(), result.method_reason);
  std::unique_ptr<Stepper> stepper;
  if (result.method == Method::exact && !motions_propagate_exactly(dae.system()))
    throw ConfigError("solver.method: exact cannot carry a spline-table motion (it has no linear generator); use "
                      "solver.method: ida or auto");
  if (result.method == Method::exact) {
    if (!propagates_exactly(dae.controller()))
      throw ConfigError("solver.method: exact needs a stateless controller that declares itself linear; " +
                        dae.controller().name() + " does not (use solver.method: ida)");
    analysis::LtiClosedLoop loop = analysis::linearize(dae.system(), dae.controller(), dae.filter());
    const double drift = analysis::roundoff_drift(loop, t_end);
    if (drift <= exact_drift_limit) {
      stepper = std::make_unique<ExactStepper>(dae, options, columns, std::move(loop));
    } else {
      char why[400];
      std::snprintf(why, sizeof why,
                    "exact propagation would lose %.2g of the trace to round-off over t_end = %g s "
                    "(eps x %.3g 1/s, the closed loop's fastest rate, x t_end; at most %.0e)",
                    drift, t_end, drift / (std::numeric_limits<double>::epsilon() * t_end), exact_drift_limit);
      if (options.method == Method::exact)
        throw ConfigError(std::string("solver.method: exact: ") + why +
                          ": shorten solver.t_end, make the fastest "
                          "rate slower (fewer elements, less damping, smaller gains) or use solver.method: ida");
      result.method = Method::ida;
      result.method_reason = std::string("auto: ") + why + ", so IDA";
    }
  }
  if (!stepper) stepper = std::make_unique<IdaStepper>(dae, options);
  std::vector<double> row;
  auto observe = [&](double t) {
    if (columns) {
      stepper->row(dae, *columns, t, row);
      observe_row(row);
    } else {
      observe_state(t, stepper->y(), stepper->yp());
    }
  };
  observe(0.0);
  ++result.rows;

  long k = 1;
  for (std::size_t s = 0; s + 1 < bounds.size(); ++s) {
    const double a = bounds[s], b = bounds[s + 1], near_b = tolerance(b);
    if (s > 0) dae.set_disturbance(disturbance_on(a, b));
    stepper->begin_interval(a, b);
    double t_state = a;
    bool on_grid = s == 0;  // the last state is at an output time (k − 1)Δt
    for (;; ++k) {
      const double t_row = double(k) * dt;
      if (t_row > b + near_b) break;  // a later interval's (or past t_end)
      const bool at_bound = t_row >= b - near_b;
      const double t = at_bound ? b : t_row;
      stepper->advance_to(t, on_grid && !at_bound);
      on_grid = !at_bound;
      t_state = result.t_reached = t;
      observe(t_row);
      ++result.rows;
    }
    if (t_state < b) {
      stepper->advance_to(b, false);
      result.t_reached = b;
    }
  }
  result.stats = stepper->stats();
  return result;
}

}  // namespace

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options, const Observer& observe)
{
  return run(dae, options, nullptr, observe, {});
}

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe)
{
  return run(dae, options, &columns, {}, observe);
}

}  // namespace flexarm
