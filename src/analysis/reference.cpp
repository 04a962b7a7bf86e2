#include "flexarm/analysis/reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>

#include "flexarm/analysis/closed_loop_spectrum.hpp"
#include "flexarm/analysis/continuum.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"

namespace flexarm::analysis {

namespace {

/// Beyond this many elements the dense FE eigensolver that seeds the search costs more than
/// the search itself; the series' frequency is bounded by what its spectrum resolves.
constexpr int max_guess_elements = 128;

std::string num(double v) { return readable(v, 4); }

/// The model's continuum, where its closed loop has one.
const Continuum& continuum_of(const models::BuiltModel& model)
{
  const std::string unavailable = model.continuum ? model.continuum->closed_loop_unavailable()
                                                  : model.continuum_unavailable;
  if (!unavailable.empty())
    throw ConfigError("model " + model.name + " has no exact continuum solution here: " + unavailable);
  return *model.continuum;
}

/// The FE closed loop's eigenvalues (upper half plane, by increasing im) on N elements of the
/// same structure and damping.
ClosedLoopSpectrum fe_spectrum(const models::BuiltModel& model, int N)
{
  return closed_loop_spectrum(continuum_of(model).guess_system(N), *model.controller);
}

/// The imaginary parts > 0 of a spectrum, ascending.
std::vector<double> oscillating(const std::vector<Complex>& spectrum)
{
  std::vector<double> im;
  for (const Complex& e : spectrum)
    if (e.imag() > 0.0) im.push_back(e.imag());
  std::sort(im.begin(), im.end());
  return im;
}

/// Just above the 48th oscillating pole of the FE closed loop (ReferenceOptions), or its highest;
/// where nothing oscillates (every mode overdamped), the rectangle holds the real poles alone.
double default_frequency(const std::vector<double>& im)
{
  if (im.empty()) return 1.0;
  return im[std::min(im.size(), ReferenceOptions::default_poles) - 1] * 1.001;
}

/// The series' frequency Ω: as asked, or the default. Asked, the octave (Ω/2, Ω] whose poles
/// make the error estimate must hold some.
double frequency_of(const std::vector<Complex>& coarse, const ReferenceOptions& options)
{
  const std::vector<double> im = oscillating(coarse);
  const double w = options.frequency;
  if (w == 0.0) return default_frequency(im);
  if (!(w > 0.0) || !std::isfinite(w))
    throw ConfigError(options.frequency_source + ": must be a finite frequency > 0 [rad/s]");
  // (Above the spectrum's highest pole, guesses() decides.)
  if (!im.empty() && w <= im.back() &&
      std::none_of(im.begin(), im.end(), [w](double x) { return x > 0.5 * w && x <= w; })) {
    const auto next = std::upper_bound(im.begin(), im.end(), 0.5 * w);
    std::string what = options.frequency_source + " " + num(w) +
                       ": no pole of the closed loop lies between W/2 and W, where the series takes its error "
                       "estimate from";
    if (next != im.end())
      what += " (the next pole is at " + num(*next) + " rad/s: give at least " + num(*next * 1.001) + ")";
    throw ConfigError(what);
  }
  return w;
}

/// Guesses for the poles below 1.2 Ω: the FE spectrum on N elements, N doubled while more than
/// a quarter of its eigenvalues lie below (an element resolves about its first N/2 bending modes
/// well enough for Newton), up to 128; find_poles finds what they miss, at a cost that grows fast
/// beyond: a frequency above both the default and 1.3 times the lowest quarter of 128 elements'
/// oscillating eigenvalues is refused (measured: Endo's arm, 70 poles to 4e5 rad/s, 1.27 times,
/// in 10 s; Morita's, 155 poles to 1.6e5 rad/s, 1.5 times, in 45 s). Where N elements' lowest
/// half already puts the bound below it (N's estimate of what 2N resolve, a little high: an FE
/// spectrum lies above the continuum's), it is refused before the finer spectrum is computed.
std::vector<Complex> guesses(const models::BuiltModel& model, const ReferenceOptions& options,
                             std::vector<Complex> spectrum, int N, double frequency, double standard)
{
  const auto refuse = [&](int elements, double largest) {
    throw ConfigError(options.frequency_source + " " + num(frequency) +
                      ": the pole search starts from the FE closed loop's eigenvalues on " + std::to_string(elements) +
                      " elements, which resolve the continuum's poles to about " + num(largest / 1.3) +
                      " rad/s (an element resolves about half of its modes); beyond 1.3 times that the search would "
                      "go on without guesses, at a cost without bound: give at most " +
                      num(largest));
  };
  const auto resolved_to = [&](double fraction) {
    const std::vector<double> im = oscillating(spectrum);
    return std::max(standard, im.empty() ? 0.0 : 1.3 * im[std::size_t(double(im.size()) * fraction)] / 1.2);
  };
  for (;;) {
    int below = 0;
    for (const Complex& e : spectrum) below += e.imag() <= 1.2 * frequency;
    if (4 * below <= int(spectrum.size())) return spectrum;
    const bool last = options.guess_elements > 0 || N >= max_guess_elements;
    const double largest = resolved_to(last ? 0.25 : 0.5);
    if (frequency > largest) refuse(last ? N : max_guess_elements, largest);
    if (last) return spectrum;
    N *= 2;
    spectrum = fe_spectrum(model, N).eigenvalues;
  }
}

/// The search rectangle [re_min, re_max] × [0, Ω] and what it leaves out.
struct Rectangle {
  double re_min = -1.0, re_max = 1.0;
  int left_out = 0;    ///< FE eigenvalues below 1.2 Ω left of re_min
  std::string reason;  ///< why they are
};

/// Right of every FE eigenvalue below 1.2 Ω (the right half plane included) and left of all of
/// them, with half again as margin, but for three limits on the left: the Kelvin–Voigt
/// damping's poles accumulate at −1/β (every stiffness k(1 + βs) vanishes there), which no
/// rectangle may enclose: the edge stays at −0.8/β or right of it; poles that decay by
/// e^{−50} within one output interval matter at t = 0 alone (`fastest`, −∞ for spectrum); and
/// the continuum's discretisation grows with |s| (LaplaceModel::level_for): a search
/// sized for Ω reaches 4 Ω to the left (a motor inertia of 1e-300 puts a real pole of the FE
/// loop at −8.5e5 1/s and of the full mesh further: unbounded memory before this limit).
Rectangle rectangle(const std::vector<Complex>& g, double frequency, double beta, double fastest)
{
  Rectangle r;
  const double damping_limit = beta > 0.0 ? -0.8 / beta : -std::numeric_limits<double>::infinity();
  const double reach = -4.0 * frequency;
  const double limit = std::max({damping_limit, fastest, reach});
  double lo = 0.0, hi = 0.0;
  for (const Complex& e : g) {
    if (e.imag() > 1.2 * frequency) continue;
    hi = std::max(hi, e.real());
    if (e.real() > limit) lo = std::min(lo, e.real());
  }
  r.re_max = 1.5 * hi + 1.0;
  r.re_min = 1.5 * lo - 1.0;
  // Past the limit: halfway between it and the leftmost eigenvalue inside.
  if (r.re_min <= limit) r.re_min = 0.5 * (limit + lo);
  for (const Complex& e : g) r.left_out += e.imag() <= 1.2 * frequency && e.real() <= r.re_min;
  if (r.left_out > 0)
    r.reason = limit == damping_limit ? "the Kelvin-Voigt damping's poles accumulate at -1/beta = " + num(-1.0 / beta) +
                                            " 1/s, which the rectangle may not enclose"
               : limit == fastest ? "they decay by e^-50 within one output interval"
                                  : "they lie further left than 4 times the frequency, " + num(frequency) +
                                        " rad/s, where the search's cost has no bound; a higher frequency reaches them";
  return r;
}

struct Search {
  PoleSet poles;
  Rectangle rectangle;
};

/// `fastest`: the rectangle's limit on the left (rectangle()); `horizon`: the series' t_end, 0 for
/// the poles alone.
Search search(const models::BuiltModel& model, const LaplaceModel& loop, const ReferenceOptions& options,
              double fastest, double horizon)
{
  const int N0 = options.guess_elements > 0 ? options.guess_elements : 64;
  const ClosedLoopSpectrum fe = fe_spectrum(model, N0);
  const std::vector<Complex>& coarse = fe.eigenvalues;
  double frequency = frequency_of(coarse, options);
  Search out;
  // A pole that grows by more than 1 % by t_end belongs in the series (those above the frequency
  // that grow less are barely damped modes like the rest of its truncation): the default
  // frequency reaches the highest one of the FE closed loop; an asked frequency below it is
  // refused. A real part within 100 x the eigensolver's round-off ε·max|λ| of 0 is not resolved.
  const double resolved = 100.0 * std::numeric_limits<double>::epsilon() * fe.largest;
  ReferenceOptions shown = options;  // for guesses()' message, where the default was raised
  for (const Complex& e : coarse) {
    if (e.real() <= resolved || e.real() * horizon <= 0.01 || e.imag() <= frequency) continue;
    if (options.frequency == 0.0) {
      frequency = 1.001 * e.imag();
      shown.frequency_source = "the default frequency, raised to the FE closed loop's growing pole at " +
                               num(e.real()) + " + " + num(e.imag()) + "i 1/s,";
      continue;
    }
    throw ConfigError(options.frequency_source + " " + num(frequency) + ": the FE closed loop grows at " +
                      num(e.real()) + " + " + num(e.imag()) + "i 1/s, above it, by a factor " +
                      num(std::exp(e.real() * horizon)) + " by t_end; give at least " + num(1.001 * e.imag()) +
                      " so that the series has that growth");
  }
  // A pole at s = 0 (in the FE spectrum: within its round-off of 0) is a rigid-body motion that
  // no drive or control holds: a step's response grows like t there, which a series of
  // exponentials does not represent.
  if (horizon > 0.0)
    for (const Complex& e : coarse)
      if (std::abs(e) <= resolved)
        throw ConfigError("the reference needs every hub held by a drive or a control law: with " +
                          continuum_of(model).describe_drives(model.controller->name() != "none") +
                          " the arm has a rigid-body motion (a closed-loop pole at s = 0, where the response to "
                          "a constant input grows without bound); lock a hub (drive: locked) or control it");
  const std::vector<Complex> g = guesses(model, shown, coarse, N0, frequency, default_frequency(oscillating(coarse)));
  out.rectangle = rectangle(g, frequency, continuum_of(model).stiffness_damping(), fastest);
  out.poles = find_poles(loop, g, out.rectangle.re_min, out.rectangle.re_max, frequency);
  return out;
}

/// Whether the column is a state of the continuum that no finite input makes jump: positions,
/// velocities, elastic loads, the filtered force. A drive's multiplier (the force that makes a
/// locked or prescribed hub follow), a load's rate and a command follow the input at once. (A
/// locked hub's coordinate is 0 by its constraint: its terms are round-off alone.)
bool continuous(const trace::Column& c, const Continuum& continuum)
{
  using Kind = trace::Column::Source::Kind;
  if (c.source.kind == Kind::filtered) return true;
  return c.source.kind == Kind::reading && continuum.continuous(c.source.name);
}

/// The motion of a prescribed hub as a Laplace input, or a refusal naming its config line.
LaplaceInput motion_input(const ContinuumChannel& ch, int channel, bool from_equilibrium)
{
  const dae::Motion& motion = *ch.motion;
  const std::string& where = ch.location.empty() ? std::string("the prescribed motion") : ch.location;
  if (from_equilibrium)
    throw ConfigError(where + ": a loop driven by a prescribed motion has no equilibrium to start from; the "
                              "reference starts it from rest (initial.state: rest)");
  dae::Exosystem x;
  if (!motion.exosystem(x))
    throw ConfigError(where +
                      ": the reference needs a motion with a linear generator that starts from rest, "
                      "a cosine_ramp; " +
                      motion.describe() + " has no generator");
  if (motion.value(0.0) != 0.0 || motion.rate(0.0) != 0.0)
    throw ConfigError(where + ": the reference starts from rest, and " + motion.describe() +
                      " starts with g = " + num(motion.value(0.0)) + ", dg/dt = " + num(motion.rate(0.0)) +
                      "; a cosine_ramp starts with both 0");
  // g(s) = c (sI − S)⁻¹ w₀ = Σ (cV)_i (V⁻¹w₀)_i / (s − ν_i).
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(x.S.cast<Complex>());
  const Eigen::MatrixXcd V = eig.eigenvectors();
  const Eigen::VectorXcd left = x.c.cast<Complex>() * V, right = V.partialPivLu().solve(x.w0.cast<Complex>());
  LaplaceInput in{channel, 0.0, {}, {}};
  for (Eigen::Index i = 0; i < V.cols(); ++i)
    if (std::abs(left[i] * right[i]) > 0.0) {
      in.nu.push_back(std::abs(eig.eigenvalues()[i]) < 1e-12 ? Complex(0.0) : eig.eigenvalues()[i]);
      in.beta.push_back(left[i] * right[i]);
    }
  return in;
}

/// A column of the reference: a continuum output, or a disturbance written as configured.
struct Entry {
  std::string name, unit;
  int output = -1;         ///< index into the continuum's outputs, or
  std::string disturbed;   ///< the actuator whose disturbance it is
  std::size_t column = 0;  ///< index into model.columns
  bool continuous = false;
};

/// The largest of value(e) over the outputs of each unit: a scale for round-off, which the
/// boundary system shares among the quantities it solves for.
template <class Value>
std::map<std::string, double> unit_peaks(const std::vector<Entry>& entries, const Value& value)
{
  std::map<std::string, double> peak;
  for (const Entry& e : entries)
    if (e.output >= 0) peak[e.unit] = std::max(peak[e.unit], value(e));
  return peak;
}

/// The self-check at each input's start (docs/theory.md §12): its response starts at 0 in the
/// columns no input makes jump. A misfit there beyond the error estimate (and round-off) is made
/// by poles the series lacks. Up to 10 times the estimate, poles it knows it lacks explain it:
/// where the rectangle leaves poles out on the left, those (they decay faster than
/// e^{re_min t}), and each column's share is counted in its estimate from then on (the misfit
/// itself, or for a column that may jump its share in the Laplace transform); otherwise the
/// truncation at Ω, whose estimate is scaled to cover it. Beyond, the series lacks poles that
/// matter, and the reference fails (SolverError).
void check_starts(ResidueSeries& series, const std::vector<Entry>& entries, const std::vector<LaplaceInput>& inputs,
                  const ReferenceTrace& trace, const SimulationOptions& simulation, const ReferenceOptions& options)
{
  constexpr double unexplained = 10.0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const ResidueSeries::Onset o = series.onset(i);
    const auto peak = unit_peaks(entries, [&](const Entry& e) { return o.magnitude[e.output]; });
    double ratio = 1.0;
    const Entry* worst = nullptr;
    for (const Entry& e : entries) {
      if (!e.continuous || e.output < 0) continue;
      const double misfit = std::abs(o.value[e.output]);
      const double allowed = o.error[e.output] + ResidueSeries::roundoff * peak.at(e.unit);
      if (misfit > ratio * allowed) {
        ratio = misfit / allowed;
        worst = &e;
      }
    }
    if (!worst) continue;
    if (ratio > unexplained) {
      const std::string lacking =
          trace.left_out > 0
              ? "left of re_min = " + num(trace.poles.re_min) + " 1/s (" + trace.left_out_reason + ")"
              : "in the rectangle re [" + num(trace.poles.re_min) + ", " + num(trace.poles.re_max) + "] 1/s, im [0, " +
                    num(trace.poles.im_max) + "] rad/s or above it (raise " + options.frequency_source + ")";
      char what[300];
      std::snprintf(
          what, sizeof what, "%s is %.3g %s at t = %.9g s, where it must be %s, %.3g times its error estimate",
          worst->name.c_str(), o.value[worst->output], worst->unit.c_str(), inputs[i].start,
          simulation.start_at_equilibrium || inputs[i].start > 0.0 ? "continuous" : "0 (the rest state)", ratio);
      throw SolverError(inputs[i].start, "the continuum reference fails its own check: " + std::string(what) +
                                             " there: the series lacks poles that matter, " + lacking +
                                             "; nothing was written");
    }
    if (trace.left_out > 0) {
      Eigen::VectorXd amount = series.transform_gap(i, 4.0 * std::abs(trace.poles.re_min) + trace.poles.re_max);
      for (const Entry& e : entries)
        if (e.continuous && e.output >= 0) amount[e.output] = std::max(amount[e.output], std::abs(o.value[e.output]));
      series.count_left_out(i, amount, trace.poles.re_min);
    } else {
      series.scale_estimate(i, ratio);
    }
  }
}

/// The continuum's statics against the FE model's: both exact at the nodes for Hermite and
/// exact Timoshenko elements (measured 1e-13 on the shipped configs), the FE's up to its
/// round-off, which grows like N⁴ with its elements.
constexpr double statics_tolerance = 1e-7;

/// How far the FE model's own statics are from exact: the largest relative gap between its
/// static solve and its closed forms (BuiltModel::equilibrium), 0 where it has none. An element
/// that is not exact at the nodes (the linear Timoshenko element: root moment 8e-3 off on
/// Endo's arm at 64 elements) carries that error into every static value the loop feeds back.
double fe_statics_error(const models::BuiltModel& model)
{
  double worst = 0.0;
  for (const models::EquilibriumRow& r : model.equilibrium) {
    const double size = std::max(std::abs(r.closed_form), std::abs(r.fe));
    if (size > 0.0 && std::isfinite(size)) worst = std::max(worst, std::abs(r.fe - r.closed_form) / size);
  }
  return worst;
}

/// Unless a motion drives the loop, its static state (where the loop is stable, the one its
/// rows settle to) must be the FE model's under the disturbance acting at t_end.
void check_statics(const ResidueSeries& series, const std::vector<Entry>& entries,
                   const std::vector<LaplaceInput>& inputs, const models::BuiltModel& model,
                   const SimulationOptions& simulation)
{
  const std::vector<ContinuumChannel> channels = continuum_of(model).channels();
  for (const LaplaceInput& in : inputs)
    if (channels[std::size_t(in.channel)].kind == ContinuumChannel::Kind::motion) return;
  const std::vector<double> fe = static_row(model, simulation, simulation.t_end);
  const Eigen::VectorXd settled = series.final_value();
  Eigen::VectorXd magnitude = Eigen::VectorXd::Zero(settled.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) magnitude += series.onset(i).magnitude;
  const auto peak = unit_peaks(
      entries, [&](const Entry& e) { return std::max(std::abs(settled[e.output]), std::abs(fe[e.column + 1])); });
  const double tolerance = statics_tolerance + fe_statics_error(model);
  for (const Entry& e : entries) {
    if (e.output < 0) continue;
    const double a = settled[e.output], b = fe[e.column + 1];
    if (std::abs(a - b) <= tolerance * peak.at(e.unit) + ResidueSeries::roundoff * magnitude[e.output]) continue;
    char what[400];
    std::snprintf(what, sizeof what,
                  "the continuum reference fails its own check: its static state has %s = %.9g %s, the FE "
                  "model's %.9g; nothing was written",
                  e.name.c_str(), a, e.unit.c_str(), b);
    throw SolverError(simulation.t_end, what);
  }
}

/// The channel of this kind and name, or −1.
int channel_of(const std::vector<ContinuumChannel>& channels, ContinuumChannel::Kind kind, const std::string& name)
{
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i].kind == kind && channels[i].name == name) return int(i);
  return -1;
}

}  // namespace

ContinuumSearch continuum_search(const models::BuiltModel& model, const ReferenceOptions& options)
{
  const LaplaceModel loop = continuum_of(model).close(model.controller.get(), {});
  const Search s = search(model, loop, options, -std::numeric_limits<double>::infinity(), 0.0);
  return {s.poles, s.rectangle.left_out, s.rectangle.reason};
}

ReferenceTrace reference(const models::BuiltModel& model, const SimulationOptions& simulation,
                         const ReferenceOptions& options, const ReferenceRow& observe)
{
  const Continuum& continuum = continuum_of(model);
  // The columns with a continuum value: readings, commands, disturbances, the filtered reading.
  using Kind = trace::Column::Source::Kind;
  std::vector<ContinuumOutput> outputs;
  std::vector<double> bandwidth;
  std::vector<Entry> entries;
  ReferenceTrace trace;
  for (std::size_t k = 0; k < model.columns.size(); ++k) {
    const trace::Column& c = model.columns[k];
    const auto& src = c.source;
    Entry e{c.name, c.unit, -1, {}, k, continuous(c, continuum)};
    if (src.kind == Kind::reading && continuum.defines(src.name)) {
      outputs.push_back({ContinuumOutput::Kind::reading, src.name});
      bandwidth.push_back(0.0);
    } else if (src.kind == Kind::filtered && model.instrument.bandwidth > 0.0 &&
               continuum.defines(model.instrument.reading)) {
      outputs.push_back({ContinuumOutput::Kind::reading, model.instrument.reading});
      bandwidth.push_back(model.instrument.bandwidth);
    } else if (src.kind == Kind::command) {
      outputs.push_back({ContinuumOutput::Kind::command, src.name});
      bandwidth.push_back(0.0);
    } else if (src.kind == Kind::disturbance) {
      e.disturbed = src.name;
    } else {
      trace.skipped.push_back(c.name);
      continue;
    }
    if (e.disturbed.empty()) e.output = int(outputs.size()) - 1;
    entries.push_back(e);
  }
  const LaplaceModel loop = continuum.close(model.controller.get(), outputs);
  const std::vector<ContinuumChannel> channels = continuum.channels();

  // Inputs: the prescribed motions, the set points from rest (or the equilibrium as the start),
  // the pulses.
  std::vector<LaplaceInput> inputs;
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(Eigen::Index(outputs.size()));
  for (std::size_t ch = 0; ch < channels.size(); ++ch)
    if (channels[ch].kind == ContinuumChannel::Kind::motion && channels[ch].motion)
      inputs.push_back(motion_input(channels[ch], int(ch), simulation.start_at_equilibrium));
  const int setpoints = channel_of(channels, ContinuumChannel::Kind::setpoints, "setpoints");
  if (simulation.start_at_equilibrium) initial = loop.transfer(0.0).col(setpoints).real();
  else inputs.push_back({setpoints, 0.0, {0.0}, {1.0}});
  for (const auto& p : simulation.disturbance.pulses) {
    // As in run: the actuator the FE model declares (a locked or prescribed hub's drive takes
    // the pulse into its reaction).
    const int channel = channel_of(channels, ContinuumChannel::Kind::disturbance, p.actuator);
    if (channel < 0 || model.system.find_actuator(p.actuator) < 0)
      throw ConfigError((p.location.empty() ? "disturbance" : p.location) + ": the model has no actuator " +
                        p.actuator + " to disturb");
    // A pulse from t_end on does not act in the rows (run notes it), nor does its end.
    if (p.start < simulation.t_end) inputs.push_back({channel, p.start, {0.0}, {p.value}});
    if (p.end < simulation.t_end) inputs.push_back({channel, p.end, {0.0}, {-p.value}});
  }

  const Search found = search(model, loop, options, -50.0 / simulation.output_interval, simulation.t_end);
  trace.poles = found.poles;
  trace.left_out = found.rectangle.left_out;
  trace.left_out_reason = found.rectangle.reason;
  ResidueSeries series(loop, trace.poles, inputs, initial, bandwidth, simulation.t_end);
  trace.terms = series.terms();
  // The largest real part resolved: within 100 ε|p| of 0 it is round-off (a barely damped mode).
  for (const Complex& p : trace.poles.poles) {
    const bool resolved = std::abs(p.real()) > 100.0 * std::numeric_limits<double>::epsilon() * std::abs(p);
    trace.abscissa = std::max(trace.abscissa, resolved ? p.real() : 0.0);
  }

  trace.header.push_back("t");
  for (const Entry& e : entries) {
    trace.header.push_back(e.name);
    trace.units.push_back(e.unit);
  }
  for (const Entry& e : entries) trace.header.push_back(e.name + "_error");

  // The self-check, before any row.
  check_starts(series, entries, inputs, trace, simulation, options);
  check_statics(series, entries, inputs, model, simulation);

  const long rows = output_rows(simulation.t_end, simulation.output_interval);
  std::vector<double> row(trace.header.size());
  for (long k = 0; k < rows; ++k) {
    const double t = double(k) * simulation.output_interval;
    const ResidueSeries::Value v = series.at(t);
    row[0] = t;
    for (std::size_t j = 0; j < entries.size(); ++j) {
      const Entry& e = entries[j];
      double value = 0.0, error = 0.0;
      if (e.output >= 0) {
        value = v.y[e.output];
        error = v.error[e.output];
      } else {
        for (const auto& p : simulation.disturbance.pulses)
          if (p.actuator == e.disturbed && t > p.start && t <= p.end) value += p.value;
      }
      row[1 + j] = value;
      row[1 + entries.size() + j] = error;
    }
    observe(trace, row);
  }
  return trace;
}

}  // namespace flexarm::analysis
