#include "flexarm/scenario_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "flexarm/analysis/closed_loop_spectrum.hpp"
#include "flexarm/control/instrumented_law.hpp"
#include "flexarm/control/reference_law.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/error.hpp"
#include "flexarm/simulate.hpp"
#include "flexarm/trace/columns.hpp"

namespace flexarm {

namespace {

/// Watches the rows for values that cannot be right: non-finite ones, and a rise of a column
/// the model declares non-increasing while no disturbance acts.
class RowGuard {
 public:
  RowGuard(const models::BuiltModel& model, const SimulationOptions& options, Method method, bool sampled)
      : names_(trace::header(model.columns)), breakpoints_(options.disturbance.breakpoints())
  {
    // The Lyapunov function is the continuous closed loop's: a contact that opens, or a law
    // that acts only at its samples, is not that loop.
    if (model.non_increasing.empty() || options.contact.unilateral || sampled) return;
    const auto it = std::find(names_.begin(), names_.end(), model.non_increasing);
    if (it == names_.end()) throw Error("run_model: no column " + model.non_increasing + " to watch");
    column_ = std::size_t(it - names_.begin());
    // What the tolerances explain: IDA's local errors, or round-off for the exact propagator.
    relative_ = method == Method::exact ? 1e-8 : std::max(100.0 * options.ida.rtol, 1e-8);
    // What to try: the exact propagator has no step to shorten, only its accuracy to lose.
    if (method == Method::exact) {
      explained_by_ = "round-off explains";
      remedy_ = "the exact propagation lost accuracy (a loop too stiff or too badly scaled for its matrix "
                "exponential); try solver.method=ida";
    } else {
      explained_by_ = "the tolerances explain";
      remedy_ = std::string("the integration is unstable. Try solver.max_order=2, a tighter solver.rtol") +
                (propagates_exactly(*model.controller) && motions_propagate_exactly(model.system)
                     ? ", or solver.method=exact"
                     : "");
    }
    if (model.q_static.size() == model.system.n_dofs())
      energy_ = 0.5 * model.q_static.dot(model.system.K * model.q_static);
  }

  void check(const std::vector<double>& row, const Eigen::VectorXd& disturbance)
  {
    const double t = row[0];
    for (std::size_t i = 0; i < row.size(); ++i)
      if (!std::isfinite(row[i]))
        throw SolverError(t, "the solution is not finite (" + names_[i] + " = " + formatted("%g", row[i]) +
                                 " at t = " + formatted("%.9g", t) + " s)");
    if (column_ == none) return;
    const double v = row[column_];
    bool driven = disturbance.size() > 0 && disturbance.cwiseAbs().maxCoeff() > 0.0;
    for (double b : breakpoints_) driven = driven || (b > t_prev_ && b <= t);
    largest_ = std::max(largest_, std::abs(v));
    if (first_ || driven) {
      minimum_ = v;  // a disturbance does work: start watching again when it is off
    } else {
      const double allowed = relative_ * std::max(largest_, energy_) + 1e-300;
      if (v - minimum_ > allowed)
        throw SolverError(t, names_[column_] + " rose by " + formatted("%.3g", v - minimum_) + " (from " +
                                 formatted("%.6g", minimum_) + " to " + formatted("%.6g", v) +
                                 ") by t = " + formatted("%.9g", t) + " s with no disturbance acting, more than " +
                                 explained_by_ + " (" + formatted("%.1e", allowed) + "): " + remedy_);
      minimum_ = std::min(minimum_, v);
    }
    first_ = false;
    t_prev_ = t;
  }

 private:
  static constexpr std::size_t none = std::size_t(-1);
  std::vector<std::string> names_;
  std::vector<double> breakpoints_;
  std::string explained_by_, remedy_;
  std::size_t column_ = none;
  double relative_ = 0.0, energy_ = 0.0, largest_ = 0.0, minimum_ = 0.0, t_prev_ = 0.0;
  bool first_ = true;
};

/// The closed loop's spectral abscissa where it is cheap to know: a linear, stateless law and
/// at most 600 states (a dense eigen-decomposition: 2 s at 512 states, 24 s at 1024,
/// measured); else NaN.
double spectral_abscissa(const models::BuiltModel& model)
{
  const double states = 2.0 * double(model.system.n_dofs() - model.system.n_constraints());
  if (!propagates_exactly(*model.controller) || states > 600.0) return std::numeric_limits<double>::quiet_NaN();
  try {
    return analysis::closed_loop_spectrum(model.system, *model.controller, model.instrument).abscissa;
  } catch (const Error&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

/// The law a run puts in the loop: the model's controller, continuous, or sampled at
/// options.sampling.period (control::SampledLaw) on a hold of its commands.
class LawInLoop {
 public:
  LawInLoop(const models::BuiltModel& model, const SimulationOptions& options,
            const control::SampledController* own = nullptr)
  {
    if (own) {
      if (options.reference.varies())
        throw ConfigError("contact.desired_force: " + options.reference.describe() +
                          " is what the config's controller tracks; a law of the caller's own (" + own->name() +
                          ") reads its own reference: give contact.desired_force as a number");
      hold_.emplace(own->actuators(), initial_hold(model, options, own->actuators()));
      sampled_.emplace(SampledControl{*own, *hold_});
      return;
    }
    const control::Controller* law = model.controller.get();
    if (options.reference.varies()) {
      if (model.command_by_desired_force.size() != Eigen::Index(law->actuators().size()))
        throw ConfigError("contact.desired_force: a trajectory needs a controller with a force target (" + law->name() +
                          " has none)");
      reference_.emplace(*law, options.reference, model.desired_force, model.command_by_desired_force);
      law = &*reference_;
    }
    if (!options.sampling.active()) {
      if (!options.sensors.channels.empty() || !options.actuator_limits.empty()) {
        instrumented_.emplace(*law, options.sensors.channels, options.actuator_limits);
        law = &*instrumented_;
      }
      continuous_ = law;
      return;
    }
    law_.emplace(*law, options.sampling.period);
    hold_.emplace(law_->actuators(), initial_hold(model, options, law_->actuators()));
    sampled_.emplace(SampledControl{*law_, *hold_});
  }
  [[nodiscard]] const control::Controller& dae_controller() const
  {
    if (hold_) return *hold_;
    return *continuous_;
  }
  [[nodiscard]] const SampledControl* sampled() const { return sampled_ ? &*sampled_ : nullptr; }

 private:
  /// From the equilibrium the hold starts at the static command, so that the equilibrium is
  /// one of the sampled loop too; from rest, at zero.
  static Eigen::VectorXd initial_hold(const models::BuiltModel& model, const SimulationOptions& options,
                                      const std::vector<std::string>& actuators)
  {
    Eigen::VectorXd initial = Eigen::VectorXd::Zero(Eigen::Index(actuators.size()));
    if (options.start_at_equilibrium && model.u_static.size() == model.system.n_actuators())
      for (std::size_t j = 0; j < actuators.size(); ++j)
        initial[Eigen::Index(j)] = model.u_static[model.system.actuator(actuators[j])];
    return initial;
  }

  std::optional<control::ReferenceLaw> reference_;
  std::optional<control::InstrumentedLaw> instrumented_;
  const control::Controller* continuous_ = nullptr;
  std::optional<control::SampledLaw> law_;
  std::optional<control::HeldCommand> hold_;
  std::optional<SampledControl> sampled_;
};

/// The columns the summary reads that the trace lacks: the linear range's readings
/// (SummaryAccumulator) the model has but does not write (Morita's tip slope).
std::vector<trace::Column> summary_only_columns(const models::BuiltModel& model)
{
  const std::vector<std::string> written = trace::header(model.columns);
  std::vector<trace::Column> extra;
  for (const char* reading : {"theta", "w_tip", "rotation_tip", "phi_tip"})
    if (model.system.find_reading(reading) >= 0 && std::find(written.begin(), written.end(), reading) == written.end())
      extra.push_back(trace::reading_column(model.system, reading));
  return extra;
}

}  // namespace

std::vector<double> field_stations(const models::BuiltModel& model, int count, const std::vector<double>& given,
                                   const std::string& where)
{
  if (model.field_quantities.empty() || !model.field_at)
    throw ConfigError(where + ": model " + model.name + " has no field output");
  const double l = model.field_length;
  if (given.empty()) {
    if (count < 2) throw ConfigError(where + ": need at least 2 stations");
    std::vector<double> x(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) x[std::size_t(i)] = i == count - 1 ? l : l * double(i) / double(count - 1);
    return x;
  }
  for (double x : given)
    if (!(x >= 0.0 && x <= l))
      throw ConfigError(where + ": station x = " + formatted("%g", x) +
                        " m is off the arm (0 <= x <= " + formatted("%g", l) + " m)");
  return given;
}

namespace {
trace::RunSummary run_law(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                          const FieldSink& field, const EventObserver& on_event, const control::SampledController* own);
}  // namespace

trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink)
{
  return run_model(model, options, sink, FieldSink{}, {});
}

trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                            const control::SampledController& law)
{
  return run_law(model, options, sink, FieldSink{}, {}, &law);
}

trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                            const FieldSink& field, const EventObserver& on_event)
{
  return run_law(model, options, sink, field, on_event, nullptr);
}

trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                            const FieldSink& field, const EventObserver& on_event,
                            const control::SampledController& law)
{
  return run_law(model, options, sink, field, on_event, &law);
}

namespace {

trace::RunSummary run_law(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink,
                          const FieldSink& field, const EventObserver& on_event, const control::SampledController* own)
{
  const auto start = std::chrono::steady_clock::now();
  if (!own) check_control_hardware(model, options);
  // A sampled law runs on a hold of its commands (the DAE's controller), the continuous law
  // otherwise, behind its sensors' offsets and its actuators' limits where it has them.
  const LawInLoop law(model, options, own);
  dae::ClosedLoopDae dae(model.system, law.dae_controller(), model.instrument, options.contact);
  std::string reason;
  RowGuard guard(model, options,
                 resolve_method(options.method, law.dae_controller(), model.system, options.contact, reason),
                 law.sampled() != nullptr);
  // The summary's own columns and the field's ride behind the trace's (the exact propagator
  // evaluates them all as one product C z + c₀); each row is split into the trace row, the
  // summary's row (the trace row and its own columns) and the field rows.
  std::vector<trace::Column> columns = model.columns;
  const std::size_t n_trace = columns.size() + 1, n_quantities = model.field_quantities.size();
  for (auto& c : summary_only_columns(model)) columns.push_back(std::move(c));
  const std::size_t n_summary = columns.size() + 1;
  trace::SummaryAccumulator summary(trace::header(columns), model.desired_force, model.summary_peaks,
                                    model.field_length);
  if (!field.stations.empty()) {
    if (field.stride < 1) throw Error("run_model: field stride must be >= 1");
    for (double x : field.stations)
      for (std::size_t k = 0; k < n_quantities; ++k)
        columns.push_back(trace::functional_column(model.field_quantities[k].name, model.field_quantities[k].unit,
                                                   model.field_at(k, x)));
  }
  std::vector<double> trace_row(n_trace), summary_row(n_summary), field_row(2 + n_quantities);
  long row_index = 0;
  const auto observe = [&](const std::vector<double>& row) {
    std::copy(row.begin(), row.begin() + long(n_trace), trace_row.begin());
    guard.check(trace_row, dae.disturbance());
    std::copy(row.begin(), row.begin() + long(n_summary), summary_row.begin());
    summary.add(summary_row);
    sink(trace_row);
    if (!field.stations.empty() && row_index % field.stride == 0) {
      field_row[0] = row[0];
      for (std::size_t i = 0; i < field.stations.size(); ++i) {
        field_row[1] = field.stations[i];
        for (std::size_t k = 0; k < n_quantities; ++k) {
          const double v = row[n_summary + i * n_quantities + k];
          if (!std::isfinite(v))
            throw SolverError(row[0], "the solution is not finite (field " + model.field_quantities[k].name +
                                          " at x = " + formatted("%g", field.stations[i]) + " m)");
          field_row[2 + k] = v;
        }
        field.sink(field_row);
      }
    }
    ++row_index;
  };
  SimulationResult result;
  try {
    const EventObserver events = [&](const dae::ContactEvent& e) {
      summary.add(e);
      if (on_event) on_event(e);
    };
    result = law.sampled() ? simulate(dae, options, columns, observe, events, *law.sampled())
                           : simulate(dae, options, columns, observe, events);
  } catch (const SolverError& e) {
    // With gains no proof covers, a solution that grows past double precision is the loop's
    // own instability, not a failure of the numerics: say so.
    const double abscissa = model.gains_proven ? 0.0 : spectral_abscissa(model);
    if (abscissa > 0.0) {
      const std::string rate = formatted("%.4g", abscissa);
      throw SolverError(e.time(), std::string(e.what()) +
                                      "; with these unproven gains (controller.allow_unproven_gains) the closed loop "
                                      "is unstable: its spectral abscissa is +" +
                                      rate + " 1/s, so the solution grows like e^(" + rate + " t)");
    }
    throw;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  trace::RunSummary s = summary.finish(result.stats, wall);
  s.method = method_name(result.method);
  s.method_reason = result.method_reason;
  s.lyapunov_watched = model.non_increasing == "lyapunov" && !options.contact.unilateral && !law.sampled();
  s.contact.unilateral = s.contact.unilateral || options.contact.unilateral;  // also without the contact columns
  s.controller = own ? own->name() : model.controller->name();
  s.own_law = own != nullptr;
  s.gains_proven = model.gains_proven;
  if (const SampledControl* c = law.sampled())
    s.sampling = {c->law.sample_period(), options.sampling.delay, result.samples};
  if (!model.gains_proven && !own) s.spectral_abscissa = spectral_abscissa(model);
  return s;
}

}  // namespace

void check_control_hardware(const models::BuiltModel& model, const SimulationOptions& options,
                            const std::string& method_location)
{
  const control::Controller& law = *model.controller;
  (void)control::channels_for(options.sensors.channels, law.readings(), law.name());
  (void)control::limits_for(options.actuator_limits, law.actuators(), law.name());
  bool saturates = false;
  for (const auto& l : options.actuator_limits) saturates = saturates || l.saturates();
  if (options.reference.varies() && !options.sampling.active() && options.method == Method::exact)
    throw ConfigError(method_location + ": exact: a continuous law tracking " + options.reference.describe() +
                      " is time-varying, not LTI; use solver.method: ida or auto, or sample the law "
                      "(controller.sample_period), which the exact path carries");
  if (saturates && !options.sampling.active() && options.method == Method::exact)
    throw ConfigError(method_location +
                      ": exact: a saturating continuous law is not linear; use solver.method: ida or "
                      "auto, or sample the law (controller.sample_period), which the exact path carries");
}

void add_contact_columns(models::BuiltModel& model, const dae::ContactLaw& contact)
{
  if (!contact.unilateral) return;
  const dae::MechanicalSystem& S = model.system;
  if (S.contact_row < 0)
    throw ConfigError("contact.type: unilateral needs a contact row, and this model declares none");
  dae::Functional gap;
  for (Eigen::Index j = 0; j < S.G.outerSize(); ++j)
    for (dae::MechanicalSystem::Sparse::InnerIterator it(S.G, j); it; ++it)
      if (it.row() == S.contact_row) gap.add(dae::Part::q, j, -it.value());
  model.columns.push_back(trace::functional_column("gap", "m", std::move(gap)));
  trace::Column mode;
  mode.name = "contact";
  mode.unit = "-";
  mode.value = [](const dae::ClosedLoopDae& dae, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    return dae.contact_mode() == dae::ContactMode::closed ? 1.0 : 0.0;
  };
  mode.form = trace::Column::Form::affine;  // constant within a mode (trace::LinearRows re-reads it at a switch)
  model.columns.push_back(std::move(mode));
}

std::vector<double> static_row(const models::BuiltModel& model, const SimulationOptions& simulation, double t)
{
  dae::ClosedLoopDae dae(model.system, *model.controller, model.instrument);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(model.system.n_actuators());
  for (const auto& p : simulation.disturbance.pulses)
    if (p.start <= t && t < p.end) d[model.system.actuator(p.actuator)] += p.value;
  dae.set_disturbance(d);
  // F(t, y, 0) = 0 holds every equation, the algebraic ones included: (y, 0) is consistent.
  const Eigen::VectorXd y = dae.steady_state(t), yp = Eigen::VectorXd::Zero(dae.size());
  std::vector<double> row;
  trace::evaluate(model.columns, dae, t, y, yp, row);
  return row;
}

}  // namespace flexarm
