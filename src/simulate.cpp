#include "flexarm/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "flexarm/analysis/crossing_search.hpp"
#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/analysis/propagator.hpp"
#include "flexarm/dae/contact_switch.hpp"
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
  /// `whole_row_interval`: from one output time kΔt to the next, (k+1)Δt. Returns true where
  /// it stopped at a switch of a unilateral contact (at a time <= t) instead of reaching t.
  virtual bool advance_to(double t, bool whole_row_interval) = 0;
  /// At the switch advance_to stopped at: the contact's new mode and state (dae::ContactSwitch),
  /// its events appended to `events`.
  virtual void switch_contact(std::vector<dae::ContactEvent>& events) { (void)events; }
  /// The switches the start made (a closed start whose force pulls opens at t = 0).
  std::vector<dae::ContactEvent> initial_events;
  /// The contact's gap [m] and force [N] now.
  virtual void contact_values(double& gap, double& force) const = 0;
  virtual const Eigen::VectorXd& y() const = 0;
  virtual const Eigen::VectorXd& yp() const = 0;
  virtual void row(const dae::ClosedLoopDae& dae, const std::vector<trace::Column>& columns, double t,
                   std::vector<double>& out) const
  {
    trace::evaluate(columns, dae, t, y(), yp(), out);
  }
  [[nodiscard]] virtual integrator::IdaStats stats() const { return {}; }
};

/// Whether a run starts with the contact open (an initial gap or approach velocity).
bool starts_open(const SimulationOptions& options)
{
  return options.contact.unilateral && (options.initial_gap != 0.0 || options.approach_velocity != 0.0);
}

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
    if (a > 0.0) {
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
    if (at) t_ = *at;
    return at.has_value();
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
};

/// Exact propagation is not available for this run (a reason for `auto` to run IDA).
struct ExactUnavailable : Error {
  using Error::Error;
};

/// z(t + h) = Φ(h) z + Γ(h)(1, d): the full output interval's propagator is computed once per
/// contact mode, the partial ones at breakpoints and switches as they come. (y, ẏ) are formed
/// only when asked for; rows of trace columns come straight from z (trace::LinearRows). A
/// unilateral contact has one loop per mode (analysis::linearize's contact overload), its
/// switches found between rows on that loop's modes (analysis::CrossingSearch) and its state
/// carried across a switch through the DAE's coordinates (dae::ContactSwitch,
/// analysis::coordinates).
class ExactStepper final : public Stepper {
 public:
  /// `closed`: dae's closed loop (analysis::linearize of its system, controller, filter).
  ExactStepper(dae::ClosedLoopDae& dae, const SimulationOptions& options, const std::vector<trace::Column>* columns,
               analysis::LtiClosedLoop&& closed)
      : dae_(dae), dt_(options.output_interval), columns_(columns)
  {
    input_.setZero(1 + dae.disturbance().size());
    input_[0] = 1.0;
    input_.tail(dae.disturbance().size()) = dae.disturbance();
    if (!dae.contact_law().unilateral) {
      current_ = build(dae::ContactMode::closed, std::move(closed));
      z_ = options.start_at_equilibrium ? analysis::equilibrium(current_->loop, dae.disturbance())
                                        : analysis::rest(current_->loop, dae.disturbance());
      check();
      return;
    }
    switch_.emplace(dae);
    const dae::ContactMode first = starts_open(options) ? dae::ContactMode::open : dae::ContactMode::closed;
    for (const dae::ContactMode mode : {dae::ContactMode::open, dae::ContactMode::closed}) {
      dae.set_contact_mode(mode);  // LinearRows read the mode's columns (contact) as they are in it
      // The closed loop given is the rigid surface's; a compliant one's has the surface's spring.
      analysis::LtiClosedLoop loop =
          mode == dae::ContactMode::closed && dae.contact_law().surface.rigid()
              ? std::move(closed)
              : analysis::linearize(dae.system(), dae.controller(), dae.filter(), dae.contact_law(), mode);
      const double drift = analysis::roundoff_drift(loop, options.t_end);
      if (drift > exact_drift_limit)
        throw ExactUnavailable(formatted("the %s contact's loop would lose %.2g of the trace to round-off",
                                         mode == dae::ContactMode::open ? "open" : "closed", drift));
      modes_[index(mode)] = build(mode, std::move(loop));
    }
    dae.set_contact_mode(first);
    current_ = modes_[index(first)];
    Eigen::VectorXd y(dae.size()), yp(dae.size());
    if (first == dae::ContactMode::open) {
      switch_->open_start(dae, options.initial_gap, options.approach_velocity, y, yp);
      z_ = from_dae(*current_, y);
    } else {
      z_ = options.start_at_equilibrium ? analysis::equilibrium(current_->loop, dae.disturbance())
                                        : analysis::rest(current_->loop, dae.disturbance());
    }
    enter(*current_);
    form();
    y = y_;
    yp = yp_;
    const std::size_t before = initial_events.size();
    switch_->settle(0.0, dae, y, yp, initial_events);
    if (initial_events.size() > before) take(y);
    check();
  }
  void begin_interval(double, double) override
  {
    input_.tail(dae_.disturbance().size()) = dae_.disturbance();  // z is continuous; u, λ follow d
    enter(*current_);
  }
  bool advance_to(double t, bool whole_row_interval) override
  {
    Mode& m = *current_;
    if (m.search) {
      while (const auto crossing = m.search->first(t - t_)) {
        const analysis::Propagator partial = analysis::propagator(m.loop, crossing->s);
        const Eigen::VectorXd z = partial.phi * z_ + partial.gamma * input_;
        // The gap crossing is a switch; the compliant surface's push is one only where the
        // tip penetrates (dae::switching_value).
        const Eigen::Vector3d c = m.contact_by_z * z + m.contact_constant;
        t_ += crossing->s;
        z_ = z;
        formed_ = false;
        check();
        if (crossing->function == 0 || c[0] < 0.0) return true;
        m.search->start(z_, dae_.disturbance(), m.search_constant);
        whole_row_interval = false;
      }
    }
    // Whole intervals are told, not inferred from t − t_: at t ~ 1e5 Δt that difference
    // differs from Δt by more than round-off of Δt.
    const double h = t - t_;
    if (whole_row_interval) {
      next_.noalias() = m.full.phi * z_;
      next_.noalias() += m.full.gamma * input_;
      z_.swap(next_);
    } else if (std::abs(h - dt_) <= 1e-6 * dt_) {
      // An interval within round-off of Δt (a row moved onto a breakpoint or t_end): the full
      // step and a first-order correction, exact to ((h − Δt)·|A|)², far below round-off.
      z_ = m.full.phi * z_ + m.full.gamma * input_;
      analysis::nudge(m.loop, z_, h - dt_, dae_.disturbance());
    } else if (h > 0.0) {
      const auto partial = analysis::propagator(m.loop, h);
      z_ = partial.phi * z_ + partial.gamma * input_;
    }
    if (m.search) {  // the modal state follows, resynchronised now and then against drift
      if (++m.advances % 256 == 0) m.search->start(z_, dae_.disturbance(), m.search_constant);
      else m.search->advance(whole_row_interval ? dt_ : h);
    }
    t_ = t;
    formed_ = false;
    check();
    return false;
  }
  void switch_contact(std::vector<dae::ContactEvent>& events) override
  {
    form();
    Eigen::VectorXd y = y_, yp = yp_;
    switch_->apply(t_, dae_, y, yp, events);
    take(y);
  }
  void contact_values(double& gap, double& force) const override
  {
    if (!current_->search) {
      gap = 0.0;
      force = 0.0;
      return;
    }
    const Eigen::Vector3d c = current_->contact_by_z * z_ + current_->contact_constant;
    gap = c[0];
    force = c[2];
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
    if (current_->rows) current_->rows->evaluate(t, z_, out);
    else Stepper::row(dae, columns, t, out);
  }

 private:
  /// One contact mode's loop and what is computed from it once.
  struct Mode {
    dae::ContactMode mode = dae::ContactMode::closed;
    analysis::LtiClosedLoop loop;
    analysis::Propagator full;
    std::optional<trace::LinearRows> rows;  // with the columns it was given
    /// A unilateral contact's: gap, approach rate and force as c z + c₀ (c₀ at the current d),
    /// and the switching functions the search follows (their constants likewise).
    Eigen::Matrix<double, 3, Eigen::Dynamic> contact_by_z;
    Eigen::Vector3d contact_constant = Eigen::Vector3d::Zero();
    std::optional<analysis::CrossingSearch> search;
    Eigen::VectorXd search_constant;
    long advances = 0;
  };
  static std::size_t index(dae::ContactMode mode) { return mode == dae::ContactMode::open ? 1 : 0; }

  /// The mode's propagator, rows and, for a unilateral contact, its switching functions
  /// (closed: the force; open: the gap, and on a compliant surface its would-be push).
  Mode* build(dae::ContactMode mode, analysis::LtiClosedLoop&& loop)
  {
    auto m = std::make_unique<Mode>();
    m->mode = mode;
    m->loop = std::move(loop);
    m->full = analysis::propagator(m->loop, dt_);
    if (columns_) m->rows.emplace(m->loop, dae_, *columns_);
    if (dae_.contact_law().unilateral) {
      const Eigen::Index n = m->loop.size();
      m->contact_by_z.resize(3, n);
      const Eigen::Vector3d at_zero = contact_at(m->loop, Eigen::VectorXd::Zero(n));
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        e[i] = 1.0;
        m->contact_by_z.col(i) = contact_at(m->loop, e) - at_zero;
        e[i] = 0.0;
      }
      const dae::Surface& surface = dae_.contact_law().surface;
      Eigen::MatrixXd functions(mode == dae::ContactMode::closed || surface.rigid() ? 1 : 2, n);
      if (mode == dae::ContactMode::closed) {
        functions.row(0) = m->contact_by_z.row(2);
      } else {
        functions.row(0) = m->contact_by_z.row(0);
        if (functions.rows() > 1)
          functions.row(1) = surface.stiffness * m->contact_by_z.row(0) - surface.damping * m->contact_by_z.row(1);
      }
      try {
        m->search.emplace(m->loop, functions);
      } catch (const Error& why) {
        throw ExactUnavailable(std::string("the ") + (mode == dae::ContactMode::open ? "open" : "closed") +
                               " contact's switches cannot be found on its modes: " + why.what());
      }
    }
    Mode* raw = m.get();
    owned_.push_back(std::move(m));
    return raw;
  }
  /// Gap, approach rate and force at z of `loop` under the current disturbance.
  Eigen::Vector3d contact_at(const analysis::LtiClosedLoop& loop, const Eigen::VectorXd& z) const
  {
    Eigen::VectorXd y, yp;
    analysis::to_dae(loop, z, dae_.disturbance(), dae_.layout(), y, yp);
    return {dae_.gap(y), dae_.approach_rate(y), dae_.contact_force(y)};
  }
  /// The mode becomes current under the current disturbance: its rows' constants, its
  /// switching functions' and the search's start.
  void enter(Mode& m)
  {
    current_ = &m;
    if (m.rows) m.rows->update_disturbance();
    formed_ = false;
    if (!m.search) return;
    m.contact_constant = contact_at(m.loop, Eigen::VectorXd::Zero(m.loop.size()));
    const dae::Surface& surface = dae_.contact_law().surface;
    m.search_constant.resize(m.mode == dae::ContactMode::closed || surface.rigid() ? 1 : 2);
    if (m.mode == dae::ContactMode::closed) {
      m.search_constant[0] = m.contact_constant[2] + dae::force_tolerance;
    } else {
      m.search_constant[0] = m.contact_constant[0] + dae::gap_tolerance;
      if (m.search_constant.size() > 1)
        m.search_constant[1] = surface.stiffness * m.contact_constant[0] - surface.damping * m.contact_constant[1] +
                               dae::force_tolerance;
    }
    m.search->start(z_, dae_.disturbance(), m.search_constant);
  }
  /// The state (y) of the DAE, in its current mode, as that mode's z.
  Eigen::VectorXd from_dae(const Mode& m, const Eigen::VectorXd& y) const
  {
    const dae::StateLayout& L = dae_.layout();
    Eigen::Vector2d filter = Eigen::Vector2d::Zero();
    if (L.n_filter > 0) filter = y.segment(L.s(), 2);
    return analysis::coordinates(m.loop, y.segment(L.q(), L.n_q), y.segment(L.v(), L.n_q), filter);
  }
  /// After a switch: the DAE's mode's loop, at the DAE's state y.
  void take(const Eigen::VectorXd& y)
  {
    Mode& m = *modes_[index(dae_.contact_mode())];
    z_ = from_dae(m, y);
    enter(m);
  }
  void check() const
  {
    if (!z_.allFinite()) throw SolverError(t_, "exact propagation: the state is not finite");
  }
  void form() const
  {
    if (formed_) return;
    analysis::to_dae(current_->loop, z_, dae_.disturbance(), dae_.layout(), y_, yp_);
    formed_ = true;
  }

  dae::ClosedLoopDae& dae_;
  double dt_;
  const std::vector<trace::Column>* columns_;
  std::vector<std::unique_ptr<Mode>> owned_;
  Mode* modes_[2] = {nullptr, nullptr};  // closed, open (a unilateral contact's)
  Mode* current_ = nullptr;
  std::optional<dae::ContactSwitch> switch_;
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
                     const RowObserver& observe_row, const EventObserver& on_event)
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
        stepper = std::make_unique<ExactStepper>(dae, options, columns, std::move(loop));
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
  if (!stepper) stepper = std::make_unique<IdaStepper>(dae, options);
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
  }
  result.stats = stepper->stats();
  result.events = long(events.size());
  return result;
}

}  // namespace

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options, const Observer& observe)
{
  return run(dae, options, nullptr, observe, {}, {});
}

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe)
{
  return run(dae, options, &columns, {}, observe, {});
}

SimulationResult simulate(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                          const std::vector<trace::Column>& columns, const RowObserver& observe,
                          const EventObserver& on_event)
{
  return run(dae, options, &columns, {}, observe, on_event);
}

}  // namespace flexarm
