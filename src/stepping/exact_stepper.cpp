#include <cmath>
#include <optional>
#include <string>

#include "flexarm/analysis/crossing_search.hpp"
#include "flexarm/analysis/propagator.hpp"
#include "flexarm/dae/contact_switch.hpp"
#include "flexarm/simulate.hpp"
#include "flexarm/trace/linear_rows.hpp"
#include "stepper.hpp"

namespace flexarm::stepping {

namespace {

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
               analysis::LtiClosedLoop&& closed, const Eigen::VectorXd* held)
      : dae_(dae), dt_(options.output_interval), columns_(columns)
  {
    const Eigen::Index na = dae.disturbance().size();
    held_.setZero(na);
    if (held) {
      if (dae.contact_law().unilateral)
        throw ExactUnavailable("the exact path does not search a unilateral contact's switches under a sampled law");
      held_ = *held;
    }
    input_.setZero(1 + na);
    input_[0] = 1.0;
    input_.tail(na) = dae.disturbance() + held_;
    if (!dae.contact_law().unilateral) {
      current_ = build(dae::ContactMode::closed, std::move(closed), held != nullptr);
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
      (void)build(mode, std::move(loop), false);
    }
    dae.set_contact_mode(first);
    current_ = modes_[index(first)].get();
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
    input_.tail(dae_.disturbance().size()) = dae_.disturbance() + held_;  // z is continuous; u, λ follow d
    enter(*current_);
  }
  void hold(double, const Eigen::VectorXd& u) override
  {
    Mode& m = *current_;
    held_ = u;
    input_.tail(u.size()) = dae_.disturbance() + held_;
    hold_in(m, u);
    if (m.rows) m.rows->set_affine_constant(m.rows_base + m.rows_by_held * u);
    formed_ = false;
  }
  void read(const dae::ClosedLoopDae& dae, const std::vector<Eigen::Index>& readings, Eigen::VectorXd& m) const override
  {
    Mode& mode = *current_;
    if (!mode.plant) return Stepper::read(dae, readings, m);
    if (mode.readings != readings) map_readings(mode, readings);
    m.noalias() = mode.reading_by_z * z_;
    m += mode.reading_base + mode.reading_by_held * held_;
  }
  bool advance_to(double t, bool whole_row_interval) override
  {
    Mode& m = *current_;
    if (m.search) {
      while (const auto crossing = m.search->first(t - t_)) {
        double s = crossing->s;
        const analysis::Propagator partial = analysis::propagator(m.propagated(), s);
        Eigen::VectorXd z = partial.phi * z_ + partial.gamma * input_;
        // The gap crossing is a switch; the compliant surface's push is one only where the
        // tip penetrates (dae::switching_value).
        const Eigen::Vector3d c = m.contact_by_z * z + m.contact_constant;
        const bool switches = crossing->function == 0 || c[0] < 0.0;
        if (switches) {
          // The search follows the shifted function, whose root lies a tolerance late (1e-12 m
          // over the speed at an impact): one Newton step back to the quantity's own root.
          const Eigen::Index j = crossing->function;
          const double value = m.switching_by_z.row(j).dot(z) + m.search_constant[j] - m.shift[j];
          const double slope = m.switching_by_z.row(j).dot(analysis::rate(m.loop, z, dae_.disturbance()));
          const double back = value < 0.0 && slope < 0.0 ? value / slope : 0.0;
          if (back > 0.0 && back < s) {
            s -= back;
            const analysis::Propagator root = analysis::propagator(m.propagated(), s);
            z = root.phi * z_ + root.gamma * input_;
          }
        }
        t_ += s;
        z_ = z;
        formed_ = false;
        check();
        if (switches) return true;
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
      if (m.plant) {  // a sampled law's intervals repeat: reuse their propagators
        const analysis::Propagator& partial = m.over(h);
        z_ = partial.phi * z_ + partial.gamma * input_;
        if (h != m.last_h) analysis::nudge(m.loop, z_, h - m.last_h, dae_.disturbance());
      } else {
        const auto partial = analysis::propagator(m.loop, h);
        z_ = partial.phi * z_ + partial.gamma * input_;
      }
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
    /// The loop (under a sampled law: at the value held, its u₀ and b following it).
    analysis::LtiClosedLoop loop;
    /// Under a sampled law, the loop with nothing held (u₀ = 0, b = 0), whose propagators take
    /// the held value as an input beside the disturbance: one exponential for every value.
    std::optional<analysis::LtiClosedLoop> plant;
    analysis::Propagator full;
    /// The loop whose propagators move z: the plant where a value is held.
    [[nodiscard]] const analysis::LtiClosedLoop& propagated() const { return plant ? *plant : loop; }
    /// Propagators over intervals other than Δt (breakpoints, samples and their delays), the
    /// last few kept: an interval within round-off of one of them (|δ|·‖A‖₁ ≤ 1e-10) reuses it
    /// with analysis::nudge. `last_h` is the interval of the one over() returned.
    std::vector<std::pair<double, analysis::Propagator>> cache;
    std::size_t next_slot = 0;
    double norm = 0.0, last_h = 0.0;
    const analysis::Propagator& over(double h)
    {
      for (const auto& [at, p] : cache)
        if (std::abs(h - at) * norm <= 1e-10) {
          last_h = at;
          return p;
        }
      analysis::Propagator p = analysis::propagator(propagated(), h);
      last_h = h;
      if (cache.size() < 8) {
        cache.emplace_back(h, std::move(p));
        return cache.back().second;
      }
      std::size_t slot = next_slot++ % cache.size();
      cache[slot] = {h, std::move(p)};
      return cache[slot].second;
    }
    std::optional<trace::LinearRows> rows;  // with the columns it was given
    /// A unilateral contact's: gap, approach rate and force as c z + c₀ (c₀ at the current d),
    /// and the switching functions the search follows (their constants likewise).
    Eigen::Matrix<double, 3, Eigen::Dynamic> contact_by_z;
    Eigen::Vector3d contact_constant = Eigen::Vector3d::Zero();
    std::optional<analysis::CrossingSearch> search;
    /// The search's functions as combinations of (gap, approach rate, force), one row each,
    /// plus `shift` (dae::switching_value's tolerances); over z and their constants at d.
    Eigen::Matrix<double, Eigen::Dynamic, 3> pick;
    Eigen::VectorXd shift;
    Eigen::MatrixXd switching_by_z;
    Eigen::VectorXd search_constant;
    long advances = 0;
    bool rows_checked = false;
    /// Under a sampled law: the rows' affine constants as base (the disturbance's) plus
    /// rows_by_held · held, and the law's readings (system indices `readings`) as
    /// reading_by_z z + reading_base + reading_by_held · held.
    Eigen::VectorXd rows_base;
    Eigen::MatrixXd rows_by_held;
    std::vector<Eigen::Index> readings;
    Eigen::MatrixXd reading_by_z, reading_by_held;
    Eigen::VectorXd reading_base;
    Eigen::VectorXd entered_with;  ///< the disturbance at the last enter()
  };
  static std::size_t index(dae::ContactMode mode) { return mode == dae::ContactMode::open ? 1 : 0; }
  /// The mode's loop at the held command u (one per system actuator): u₀ = u and its forcing
  /// b = E u (analysis::linearize of the hold at that value, whose E is B's modal image since
  /// the hold reads nothing), the instrument's reading moving with it.
  static void hold_in(Mode& m, const Eigen::VectorXd& u)
  {
    m.loop.u0 = u;
    m.loop.b = m.plant->E * u;
    if (m.loop.instrument.active()) m.loop.instrument.f0 = m.plant->instrument.f0 + m.plant->instrument.by_d.dot(u);
  }
  /// The readings `m.readings` at z of the mode's loop as it holds now.
  Eigen::VectorXd readings_at(const Mode& m, const Eigen::VectorXd& z) const
  {
    Eigen::VectorXd y, yp, out(Eigen::Index(m.readings.size()));
    analysis::to_dae(m.loop, z, dae_.disturbance(), dae_.layout(), y, yp);
    for (std::size_t j = 0; j < m.readings.size(); ++j) out[Eigen::Index(j)] = dae_.read(m.readings[j], y, yp);
    return out;
  }
  /// `value` (of the mode's loop as it holds) with nothing held, into `at_zero`, and how it
  /// moves per unit of each actuator's held command (it is linear in it); the loop holds
  /// held_ again after.
  template <class Value>
  void probe_held(Mode& m, const Value& value, Eigen::VectorXd& at_zero, Eigen::MatrixXd& by_held) const
  {
    const Eigen::Index na = held_.size();
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(na);
    hold_in(m, unit);
    at_zero = value();
    by_held.resize(at_zero.size(), na);
    for (Eigen::Index j = 0; j < na; ++j) {
      unit[j] = 1.0;
      hold_in(m, unit);
      by_held.col(j) = value() - at_zero;
      unit[j] = 0.0;
    }
    hold_in(m, held_);
  }
  /// The readings as affine maps of z and the held command (probed once: they are linear).
  void map_readings(Mode& m, const std::vector<Eigen::Index>& readings) const
  {
    m.readings = readings;
    const Eigen::Index n = m.loop.size();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    probe_held(
        m, [&] { return readings_at(m, zero); }, m.reading_base, m.reading_by_held);
    const Eigen::VectorXd at_held = readings_at(m, zero);
    m.reading_by_z.resize(at_held.size(), n);
    Eigen::VectorXd e = zero;
    for (Eigen::Index i = 0; i < n; ++i) {
      e[i] = 1.0;
      m.reading_by_z.col(i) = readings_at(m, e) - at_held;
      e[i] = 0.0;
    }
  }


  /// The mode's propagator, rows and, for a unilateral contact, its switching functions
  /// (closed: the force; open: the gap, and on a compliant surface its would-be push).
  Mode* build(dae::ContactMode mode, analysis::LtiClosedLoop&& loop, bool sampled)
  {
    auto m = std::make_unique<Mode>();
    m->loop = std::move(loop);
    if (sampled) {  // the loop holds held_: the same loop holding nothing
      m->plant = m->loop;
      m->plant->u0.setZero();
      m->plant->b.setZero();
      if (m->plant->instrument.active()) m->plant->instrument.f0 -= m->plant->instrument.by_d.dot(held_);
    }
    m->norm = m->loop.A.cwiseAbs().colwise().sum().maxCoeff();
    m->full = analysis::propagator(m->propagated(), dt_);
    if (columns_) m->rows.emplace(m->loop, dae_, *columns_);
    if (sampled && m->rows) {  // the rows' constants per unit of each actuator's held command
      trace::LinearRows& rows = *m->rows;
      probe_held(
          *m,
          [&rows] {
            rows.update_disturbance(false);
            return rows.affine_constant();
          },
          m->rows_base, m->rows_by_held);
      rows.update_disturbance(false);
    }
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
      // Closed: the force; open: the gap, and on a compliant surface its would-be push.
      const dae::Surface& surface = dae_.contact_law().surface;
      if (mode == dae::ContactMode::closed) {
        m->pick.setZero(1, 3);
        m->pick(0, 2) = 1.0;
        m->shift = Eigen::VectorXd::Constant(1, dae::force_tolerance);
      } else {
        m->pick.setZero(surface.rigid() ? 1 : 2, 3);
        m->pick(0, 0) = 1.0;
        m->shift = Eigen::VectorXd::Constant(m->pick.rows(), dae::force_tolerance);
        m->shift[0] = dae::gap_tolerance;
        if (!surface.rigid()) m->pick.row(1) << surface.stiffness, -surface.damping, 0.0;
      }
      m->switching_by_z = m->pick * m->contact_by_z;
      try {
        m->search.emplace(m->loop, m->switching_by_z);
      } catch (const Error& why) {
        throw ExactUnavailable(std::string("the ") + (mode == dae::ContactMode::open ? "open" : "closed") +
                               " contact's switches cannot be found on its modes: " + why.what());
      }
    }
    auto& slot = modes_[index(mode)];
    slot = std::move(m);
    return slot.get();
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
    formed_ = false;
    // A sampled law's samples begin intervals with the same disturbance: nothing to update
    // (its held command moved the constants already, hold()).
    if (m.plant && m.rows_checked && m.entered_with == dae_.disturbance()) return;
    m.entered_with = dae_.disturbance();
    if (m.rows) m.rows->update_disturbance(!m.rows_checked);  // the columns' forms, checked once
    m.rows_checked = true;
    if (m.plant) {  // what the held command adds to the constants is linear in it
      if (m.rows) m.rows_base = m.rows->affine_constant() - m.rows_by_held * held_;
      if (!m.readings.empty())
        m.reading_base = readings_at(m, Eigen::VectorXd::Zero(m.loop.size())) - m.reading_by_held * held_;
    }
    if (!m.search) return;
    m.contact_constant = contact_at(m.loop, Eigen::VectorXd::Zero(m.loop.size()));
    m.search_constant = m.pick * m.contact_constant + m.shift;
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
  std::unique_ptr<Mode> modes_[2];  // closed, open (only a unilateral contact's)
  Mode* current_ = nullptr;
  std::optional<dae::ContactSwitch> switch_;
  Eigen::VectorXd input_, z_, next_;
  Eigen::VectorXd held_;  ///< a sampled law's command held now, per actuator (zero otherwise)
  mutable Eigen::VectorXd y_, yp_;
  mutable bool formed_ = false;
  double t_ = 0.0;
};

}  // namespace

std::unique_ptr<Stepper> exact_stepper(dae::ClosedLoopDae& dae, const SimulationOptions& options,
                                       const std::vector<trace::Column>* columns, analysis::LtiClosedLoop&& closed,
                                       const Eigen::VectorXd* held)
{
  return std::make_unique<ExactStepper>(dae, options, columns, std::move(closed), held);
}

}  // namespace flexarm::stepping
