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
#include "stepping/sample_clock.hpp"
#include "stepping/stepper.hpp"

namespace flexarm {

using stepping::ExactUnavailable;
using stepping::starts_open;
using stepping::Stepper;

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
                      const dae::ContactLaw& contact, std::string& reason)
{
  if (requested == Method::automatic && contact.unilateral && system.has_motions()) {
    reason = "auto: a unilateral contact's switches are found on the closed loop's modes, and a prescribed motion "
             "drives it (it has none), so IDA";
    return Method::ida;
  }
  return resolve_method(requested, c, system, reason);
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

/// Stops a run whose contact is where it cannot be: a force that pulls, or a rigid surface
/// penetrated, beyond the round-off of the largest seen so far.
class ContactGuard {
 public:
  explicit ContactGuard(const dae::ClosedLoopDae& dae) : dae_(dae) {}
  void check(double t, double gap, double force)
  {
    if (!dae_.contact_law().unilateral) return;
    largest_force_ = std::max(largest_force_, std::abs(force));
    largest_gap_ = std::max(largest_gap_, std::abs(gap));
    const bool closed = dae_.contact_mode() == dae::ContactMode::closed;
    if (closed && force < -1e-6 * std::max(largest_force_, 1.0))
      throw SolverError(t, formatted("the contact force is %.6g N at t = %.9g s: a closed unilateral contact cannot "
                                     "pull (its release was missed); try solver.method=ida or a tighter solver.rtol",
                                     force, t));
    if (!closed && dae_.contact_law().surface.rigid() && gap < -1e-9 * std::max(largest_gap_, 1e-3))
      throw SolverError(t, formatted("the tip is %.6g m inside the rigid surface at t = %.9g s (its impact was "
                                     "missed); try solver.method=ida or a tighter solver.rtol",
                                     -gap, t));
  }

 private:
  const dae::ClosedLoopDae& dae_;
  double largest_force_ = 0.0, largest_gap_ = 0.0;
};

/// The time loop for both observers: `columns` is null when `observe_state` is the observer.
SimulationResult run(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                     const std::vector<trace::Column>* columns, const Observer& observe_state,
                     const RowObserver& observe_row, const EventObserver& on_event, const SampledControl* sampled)
{
  const dae::ContactLaw& contact = dae.contact_law();
  if (!contact.unilateral && (options.initial_gap != 0.0 || options.approach_velocity != 0.0))
    throw ConfigError("initial.gap and initial.approach_velocity need contact.type: unilateral (a bilateral contact "
                      "cannot start open)");
  if (starts_open(options) && options.start_at_equilibrium)
    throw ConfigError("initial.state: equilibrium has the tip on the surface; it cannot start with a gap or an "
                      "approach velocity");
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
  std::optional<stepping::SampleClock> clock;
  if (sampled) clock.emplace(dae, *sampled, options);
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

  // The bound after a: the next breakpoint, sample or arrival, or t_end.
  auto next_bound = [&](double a, std::size_t& next_breakpoint) {
    while (bounds[next_breakpoint] <= a) ++next_breakpoint;
    double b = bounds[next_breakpoint];
    if (clock) {
      const double c = clock->next_after(a, tolerance(a));
      if (c < b && t_end - c > tolerance(t_end)) {
        b = c;
        if (bounds[next_breakpoint] - b <= tolerance(b)) b = bounds[next_breakpoint];  // one time, the breakpoint's
      }
    }
    return b;
  };
  std::size_t next_breakpoint = 1;
  dae.set_disturbance(disturbance_on(0.0, next_bound(0.0, next_breakpoint)));
  SimulationResult result;
  result.method = resolve_method(options.method, dae.controller(), dae.system(), contact, result.method_reason);
  if (result.method == Method::exact && contact.unilateral && dae.system().has_motions())
    throw ConfigError(
        "solver.method: exact cannot run a unilateral contact with a prescribed motion (its switches "
        "are found on the closed loop's modes, which a driven loop lacks); use solver.method: ida or auto");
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
      try {
        stepper = stepping::exact_stepper(dae, options, columns, std::move(loop),
                                          clock ? &clock->held_by_actuator() : nullptr);
      } catch (const ExactUnavailable& e) {
        if (options.method == Method::exact)
          throw ConfigError(std::string("solver.method: exact: ") + e.what() + "; use solver.method: ida or auto");
        result.method = Method::ida;
        result.method_reason = std::string("auto: ") + e.what() + ", so IDA";
        dae.set_contact_mode(dae::ContactMode::closed);
      }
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
  if (!stepper) stepper = stepping::ida_stepper(dae, options);
  if (sampled && options.method == Method::automatic && result.method == Method::exact)
    result.method_reason = "auto: " + sampled->law.name() +
                           " acts at its samples and its command is held between them, so the loop is LTI there";
  else if (sampled && result.method_reason.rfind("solver.method", 0) != 0)
    result.method_reason += " (" + sampled->law.name() + " at its samples)";
  std::vector<dae::ContactEvent> events = stepper->initial_events;
  for (const auto& e : events)
    if (on_event) on_event(e);
  ContactGuard guard(dae);
  // Advances to t through the switches on the way; each is passed on as it happens.
  auto advance = [&](double t, bool whole_row_interval) {
    while (stepper->advance_to(t, whole_row_interval)) {
      const std::size_t before = events.size();
      stepper->switch_contact(events);
      for (std::size_t i = before; i < events.size(); ++i)
        if (on_event) on_event(events[i]);
      if (long(events.size()) > options.max_events)
        throw SolverError(events.back().t,
                          formatted("the contact switched more than solver.max_events = %ld times by t = %.9g s: it "
                                    "chatters (bounces ever faster, or the force hovers at 0). Raise "
                                    "contact.capture_velocity (now %g m/s) so that slow rebounds close the contact, "
                                    "or solver.max_events",
                                    options.max_events, events.back().t, contact.capture_velocity));
      whole_row_interval = false;
    }
    double gap = 0.0, force = 0.0;
    if (contact.unilateral) stepper->contact_values(gap, force);
    guard.check(t, gap, force);
  };
  std::vector<double> row;
  auto observe = [&](double t) {
    if (columns) {
      stepper->row(dae, *columns, t, row);
      observe_row(row);
    } else {
      observe_state(t, stepper->y(), stepper->yp());
    }
  };
  // At a bound: the samples due read the state there, before the input changes (the
  // disturbance's, then the commands arriving).
  auto input_at = [&](double a, double b) {
    if (clock) clock->sample(a, tolerance(a), dae, *stepper);
    if (a > 0.0) dae.set_disturbance(disturbance_on(a, b));
    if (clock && clock->arrive(a, tolerance(a))) stepper->hold(a, clock->held_by_actuator());
  };
  // The input from bound a on, and the next bound: the samples at a send commands that may
  // arrive before any bound known until then. (Only the breakpoints decide the disturbance.)
  auto start_at = [&](double a) {
    input_at(a, next_bound(a, next_breakpoint));
    return next_bound(a, next_breakpoint);
  };
  double a = 0.0, b = start_at(0.0);
  observe(0.0);
  ++result.rows;

  long k = 1;
  for (bool first = true; a < t_end; first = false) {
    if (!first) b = start_at(a);
    const double near_b = tolerance(b);
    stepper->begin_interval(a, b);
    double t_state = a;
    bool on_grid = first;  // the last state is at an output time (k − 1)Δt
    for (;; ++k) {
      const double t_row = double(k) * dt;
      if (t_row > b + near_b) break;  // a later interval's (or past t_end)
      const bool at_bound = t_row >= b - near_b;
      const double t = at_bound ? b : t_row;
      advance(t, on_grid && !at_bound);
      on_grid = !at_bound;
      t_state = result.t_reached = t;
      observe(t_row);
      ++result.rows;
    }
    if (t_state < b) {
      advance(b, false);
      result.t_reached = b;
    }
    a = b;
  }
  if (clock) result.samples = clock->samples();
  result.stats = stepper->stats();
  result.events = long(events.size());
  return result;
}

}  // namespace

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options, const Observer& observe)
{
  return run(dae, options, nullptr, observe, {}, {}, nullptr);
}

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe)
{
  return run(dae, options, &columns, {}, observe, {}, nullptr);
}

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe,
                          const EventObserver& on_event)
{
  return run(dae, options, &columns, {}, observe, on_event, nullptr);
}

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe,
                          const EventObserver& on_event, const SampledControl& sampled)
{
  return run(dae, options, &columns, {}, observe, on_event, &sampled);
}

}  // namespace flexarm
