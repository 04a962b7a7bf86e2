#include "flexarm/reference.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "flexarm/analysis/linear_closed_loop.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/models/arm/discretization.hpp"

namespace flexarm {

namespace {

using analysis::Complex;
using models::arm::ContinuumClosedLoop;

const models::arm::ContinuumArm& continuum_of(const models::BuiltModel& model)
{
  if (!model.continuum)
    throw ConfigError("model " + model.name + " has no exact continuum solution here: " + model.continuum_unavailable);
  return *model.continuum;
}

analysis::LaplaceModel laplace(const ContinuumClosedLoop& loop)
{
  return {[&loop](Complex s) { return loop.transfer(s); },
          [&loop](Complex s, int members) { return loop.determinant(s, members); },
          [&loop](double s_abs) { return loop.members_for(s_abs); }};
}

/// The FE closed loop's eigenvalues (upper half plane, by increasing im) on N elements with the
/// beam's own element and the same damping.
std::vector<Complex> fe_spectrum(const models::BuiltModel& model, int N)
{
  const models::arm::ContinuumArm& c = continuum_of(model);
  models::arm::ArmDiscretizationOptions o;
  o.elements = N;
  o.damping.beta = c.stiffness_damping;
  o.gauge_position = c.gauge_position;
  const models::arm::ArmDiscretization disc = models::arm::assemble_arm(c.arm, o);
  return analysis::closed_loop_spectrum(disc.system, *model.controller).eigenvalues;
}

/// The series' frequency: as asked, or that of the 48th pole (ReferenceOptions).
double frequency_of(const std::vector<Complex>& coarse, const ReferenceOptions& options)
{
  if (options.frequency < 0.0 || !std::isfinite(options.frequency))
    throw ConfigError("the reference frequency must be > 0 (0: the default)");
  if (options.frequency > 0.0) return options.frequency;
  std::vector<double> im;
  for (const Complex& e : coarse)
    if (e.imag() > 0.0) im.push_back(e.imag());
  if (im.empty()) throw Error("the FE closed loop has no oscillating eigenvalue to set the series' frequency by");
  std::sort(im.begin(), im.end());
  return im[std::min(im.size(), ReferenceOptions::default_poles) - 1] * 1.001;
}

/// Guesses for the poles below 1.2 × the frequency: the FE spectrum on N elements, N doubled
/// while fewer than three quarters of its eigenvalues lie above (an element resolves about its
/// first N/2 bending modes well enough for Newton), up to 128; find_poles finds what they miss.
std::vector<Complex> guesses(const models::BuiltModel& model, const ReferenceOptions& options,
                             std::vector<Complex> spectrum, int N, double frequency)
{
  for (;;) {
    int below = 0;
    for (const Complex& e : spectrum) below += e.imag() <= 1.2 * frequency;
    // Beyond 128 elements the dense eigensolver costs more than the search for what it misses.
    if (options.guess_elements > 0 || 4 * below <= int(spectrum.size()) || N >= 128) return spectrum;
    N *= 2;
    spectrum = fe_spectrum(model, N);
  }
}

analysis::PoleSet poles_of(const models::BuiltModel& model, const ContinuumClosedLoop& loop,
                           const ReferenceOptions& options, double output_interval)
{
  const int N0 = options.guess_elements > 0 ? options.guess_elements : 64;
  const std::vector<Complex> coarse = fe_spectrum(model, N0);
  const double frequency = frequency_of(coarse, options);
  const std::vector<Complex> g = guesses(model, options, coarse, N0, frequency);
  // The rectangle: right of every pole (the axis included: undamped arms), left to the slowest
  // guess's decay and half again. A damped arm's poles that decay faster than 1/(2β) (Kelvin–Voigt
  // poles gather at −1/β) or by e^{-50} within one output interval are left out (they matter at
  // t = 0 alone); that edge is put in the widest gap between the guesses' real parts.
  const double beta = loop.arm().stiffness_damping;
  double re_min = -1.0;
  const double cut = beta > 0.0 ? -std::min(0.5 / beta, 50.0 / output_interval) : -1e300;
  std::vector<double> re;
  for (const Complex& e : g)
    if (e.imag() <= 1.2 * frequency && e.real() > cut) re_min = std::min(re_min, 1.5 * e.real() - 1.0), re.push_back(e.real());
  if (beta > 0.0 && re_min < cut) {
    std::sort(re.begin(), re.end());
    double best = cut, width = 0.0;
    for (std::size_t k = 0; k + 1 < re.size(); ++k)
      if (re[k] < 0.5 * cut && re[k + 1] - re[k] > width) width = re[k + 1] - re[k], best = 0.5 * (re[k] + re[k + 1]);
    re_min = re.empty() || re.front() > 0.5 * cut ? cut : best;
  }
  return analysis::find_poles(laplace(loop), g, re_min, 1.0, frequency);
}

}  // namespace

analysis::PoleSet continuum_poles(const models::BuiltModel& model, const ReferenceOptions& options)
{
  (void)continuum_of(model);
  const ContinuumClosedLoop loop(model.continuum, model.controller.get(), {});
  return poles_of(model, loop, options, 1e-3);
}

ReferenceTrace reference(const models::BuiltModel& model, const SimulationOptions& simulation,
                         const ReferenceOptions& options, const ReferenceRow& observe)
{
  (void)continuum_of(model);
  const models::arm::ArmDescription& arm = model.continuum->arm;
  // The columns with a continuum value: readings, commands, disturbances, the filtered reading.
  using Kind = trace::Column::Source::Kind;
  std::vector<ContinuumClosedLoop::Output> outputs;
  std::vector<double> bandwidth;
  struct Entry {
    std::string name, unit;
    int output = -1;      ///< index into outputs, or
    int disturbed = -1;   ///< the actuator (0 slider, 1 motor) whose disturbance it is
  };
  std::vector<Entry> entries;
  ReferenceTrace trace;
  {
    const ContinuumClosedLoop probe(model.continuum, nullptr, {});
    for (const trace::Column& c : model.columns) {
      const auto& src = c.source;
      Entry e{c.name, c.unit};
      if (src.kind == Kind::reading && probe.has_reading(src.name)) {
        outputs.push_back({ContinuumClosedLoop::Output::Kind::reading, src.name});
        bandwidth.push_back(0.0);
      } else if (src.kind == Kind::filtered && model.instrument.bandwidth > 0.0 && probe.has_reading(model.instrument.reading)) {
        outputs.push_back({ContinuumClosedLoop::Output::Kind::reading, model.instrument.reading});
        bandwidth.push_back(model.instrument.bandwidth);
      } else if (src.kind == Kind::command) {
        outputs.push_back({ContinuumClosedLoop::Output::Kind::command, src.name});
        bandwidth.push_back(0.0);
      } else if (src.kind == Kind::disturbance) {
        e.disturbed = src.name == "slider_force" ? 0 : 1;
      } else {
        trace.skipped.push_back(c.name);
        continue;
      }
      if (e.disturbed < 0) e.output = int(outputs.size()) - 1;
      entries.push_back(e);
    }
  }
  const ContinuumClosedLoop loop(model.continuum, model.controller.get(), outputs);
  const analysis::LaplaceModel lm = laplace(loop);

  // Inputs: the set points from rest (or the equilibrium as the start), the pulses, the motions.
  std::vector<analysis::LaplaceInput> inputs;
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(Eigen::Index(outputs.size()));
  if (simulation.start_at_equilibrium) {
    if (arm.slider.drive.drive == models::arm::Drive::prescribed || arm.motor.drive.drive == models::arm::Drive::prescribed)
      throw ConfigError("the reference starts a prescribed motion from rest, not from an equilibrium");
    initial = loop.transfer(0.0).col(ContinuumClosedLoop::setpoints).real();
  } else {
    inputs.push_back({ContinuumClosedLoop::setpoints, 0.0, {0.0}, {1.0}});
  }
  for (const auto& p : simulation.disturbance.pulses) {
    const int channel = p.actuator == "slider_force" ? ContinuumClosedLoop::slider_disturbance
                        : p.actuator == "hub_torque" ? ContinuumClosedLoop::motor_disturbance
                                                     : -1;
    if (channel < 0) throw ConfigError("the reference has no actuator " + p.actuator + " to disturb");
    inputs.push_back({channel, p.start, {0.0}, {p.value}});
    inputs.push_back({channel, p.end, {0.0}, {-p.value}});
  }
  for (int hub = 0; hub < 2; ++hub) {
    const models::arm::Hub& h = hub == 0 ? arm.slider : arm.motor;
    if (!h.present || h.drive.drive != models::arm::Drive::prescribed) continue;
    const dae::Motion& motion = *h.drive.motion;
    dae::Exosystem x;
    if (!motion.exosystem(x))
      throw ConfigError("the reference needs a prescribed motion with a linear generator (cosine_ramp, sine); " +
                        motion.describe() + " has none");
    if (motion.value(0.0) != 0.0 || motion.rate(0.0) != 0.0)
      throw ConfigError("the reference starts from rest: the motion " + motion.describe() + " must start with g = dg/dt = 0");
    // g(s) = c (sI − S)⁻¹ w₀ = Σ (cV)_i (V⁻¹w₀)_i / (s − ν_i).
    const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> eig(x.S.cast<Complex>());
    const Eigen::MatrixXcd V = eig.eigenvectors();
    const Eigen::VectorXcd left = x.c.cast<Complex>() * V, right = V.partialPivLu().solve(x.w0.cast<Complex>());
    analysis::LaplaceInput in{hub == 0 ? ContinuumClosedLoop::slider_motion : ContinuumClosedLoop::motor_motion, 0.0, {}, {}};
    for (Eigen::Index i = 0; i < V.cols(); ++i)
      if (std::abs(left[i] * right[i]) > 0.0) {
        in.nu.push_back(std::abs(eig.eigenvalues()[i]) < 1e-12 ? Complex(0.0) : eig.eigenvalues()[i]);
        in.beta.push_back(left[i] * right[i]);
      }
    inputs.push_back(in);
  }

  trace.poles = poles_of(model, loop, options, simulation.output_interval);
  const analysis::ResidueSeries series(lm, trace.poles, inputs, initial, bandwidth, simulation.t_end);
  trace.terms = series.terms();

  trace.header.push_back("t");
  for (const Entry& e : entries) {
    trace.header.push_back(e.name);
    trace.units.push_back(e.unit);
  }
  for (const Entry& e : entries) trace.header.push_back(e.name + "_error");
  const long rows = output_rows(simulation.t_end, simulation.output_interval);
  std::vector<double> row(trace.header.size());
  for (long k = 0; k < rows; ++k) {
    const double t = double(k) * simulation.output_interval;
    const analysis::ResidueSeries::Value v = series.at(t);
    row[0] = t;
    for (std::size_t j = 0; j < entries.size(); ++j) {
      const Entry& e = entries[j];
      double value = 0.0, error = 0.0;
      if (e.output >= 0) {
        value = v.y[e.output];
        error = v.error[e.output];
      } else {
        const std::string actuator = e.disturbed == 0 ? "slider_force" : "hub_torque";
        for (const auto& p : simulation.disturbance.pulses)
          if (p.actuator == actuator && t > p.start && t <= p.end) value += p.value;
      }
      row[1 + j] = value;
      row[1 + entries.size() + j] = error;
    }
    observe(trace, row);
  }
  return trace;
}

}  // namespace flexarm
