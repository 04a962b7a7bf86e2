#include "analysis_verbs.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>

#include <Eigen/Core>

#include "flexarm/analysis/linear_closed_loop.hpp"
#include "flexarm/analysis/modes.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/reference.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/trace/csv_writer.hpp"

namespace flexsim {

namespace {

using flexarm::ConfigError;
using flexarm::printable;

constexpr double two_pi = 6.283185307179586476925286766559;

void print_list(const char* key, const std::vector<double>& values, bool last = false)
{
  std::printf("  \"%s\": [", key);
  for (std::size_t i = 0; i < values.size(); ++i) std::printf("%s%.17g", i ? ", " : "", values[i]);
  std::printf("]%s\n", last ? "" : ",");
}

/// The mode shapes as a long CSV: mode, omega, x, then the model's field quantities.
void write_shapes(const std::string& path, const std::string& config, const flexarm::models::BuiltModel& model,
                  const flexarm::analysis::NaturalModes& modes, int stations)
{
  if (model.field_quantities.empty()) throw ConfigError("--shapes: model " + model.name + " has no field output");
  const flexarm::trace::OutputTarget target = flexarm::trace::check_output(path, {config}, "--shapes");
  const std::vector<double> xs = flexarm::field_stations(model, stations, {}, "--stations");
  std::vector<std::string> columns{"mode", "omega", "x"};
  for (const auto& q : model.field_quantities) columns.push_back(q.name);
  std::vector<std::vector<flexarm::dae::Functional>> at(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (std::size_t k = 0; k < model.field_quantities.size(); ++k) at[i].push_back(model.field_at(k, xs[i]));
  flexarm::trace::CsvWriter writer(target, columns);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(model.system.n_dofs());
  const Eigen::VectorXd no_input = Eigen::VectorXd::Zero(model.system.n_actuators());
  const Eigen::VectorXd no_multiplier = Eigen::VectorXd::Zero(model.system.n_constraints());
  for (Eigen::Index j = 0; j < modes.omega.size(); ++j)
    for (std::size_t i = 0; i < xs.size(); ++i) {
      std::vector<double> row{double(j + 1), modes.omega[j], xs[i]};
      for (const auto& f : at[i])
        row.push_back(flexarm::dae::evaluate(f, modes.shapes.col(j), none, none, no_input, no_multiplier));
      writer.write(row);
    }
  writer.commit();
}

}  // namespace

int modes(const ModesRequest& r)
{
  const flexarm::config::Scenario sc = flexarm::config::load_scenario(r.config, r.sets);
  if (r.shapes) (void)flexarm::trace::check_output(*r.shapes, {r.config}, "--shapes");  // before any work
  const flexarm::models::BuiltModel model = sc.spec->build();
  const bool locked = r.hub == "locked";
  if (r.exact && !model.exact_frequencies)
    throw ConfigError("--exact: model " + model.name + " (" + model.discretization +
                      ") has no exact characteristic equation; models morita2002 (Euler-Bernoulli) and endo have");
  const std::vector<Eigen::Index> held = locked ? model.hub_coordinates : std::vector<Eigen::Index>{};
  const flexarm::analysis::EigenMethod method = r.method == "dense"     ? flexarm::analysis::EigenMethod::dense
                                                : r.method == "lanczos" ? flexarm::analysis::EigenMethod::lanczos
                                                                        : flexarm::analysis::EigenMethod::automatic;
  const flexarm::analysis::NaturalModes fe = flexarm::analysis::natural_modes(model.system, held, r.count, method);
  std::vector<double> omega(fe.omega.data(), fe.omega.data() + fe.omega.size()), exact;
  if (r.exact) exact = model.exact_frequencies(locked, int(omega.size()));
  if (r.shapes) write_shapes(*r.shapes, r.config, model, fe, r.stations);

  const char* hubs = locked ? "hubs locked" : "hubs free";
  if (r.format == "json") {
    std::printf("{\n  \"model\": \"%s\",\n  \"hub\": \"%s\",\n  \"method\": \"%s\",\n  \"coordinates\": %ld,\n",
                model.name.c_str(), r.hub.c_str(), fe.method.c_str(), long(model.system.n_dofs()));
    const std::vector<double>& shown = r.exact ? exact : omega;
    std::vector<double> hz;
    for (double w : shown) hz.push_back(w / two_pi);
    print_list("omega", shown);
    if (r.exact) print_list("fe_omega", omega);
    print_list("hz", hz, true);
    std::printf("}\n");
    return 0;
  }
  std::printf("natural modes of %s (%s; %s): %s, %s\n", printable(sc.source).c_str(), model.discretization.c_str(),
              model.name.c_str(), hubs, fe.method.c_str());
  if (r.exact)
    std::printf("  %4s %22s %14s %22s %10s\n", "mode", "exact omega [rad/s]", "f [Hz]", "FE omega [rad/s]", "rel. err");
  else
    std::printf("  %4s %22s %14s\n", "mode", "omega [rad/s]", "f [Hz]");
  for (std::size_t j = 0; j < omega.size(); ++j) {
    if (r.exact)
      std::printf("  %4zu %22.15g %14.8g %22.15g %10.2e\n", j + 1, exact[j], exact[j] / two_pi, omega[j],
                  exact[j] > 0.0 ? (omega[j] - exact[j]) / exact[j] : omega[j] - exact[j]);
    else
      std::printf("  %4zu %22.15g %14.8g\n", j + 1, omega[j], omega[j] / two_pi);
  }
  if (r.shapes) std::printf("  shapes            %s (%d stations)\n", printable(*r.shapes).c_str(), r.stations);
  return 0;
}

namespace {

/// −re/|λ|: a mode's damping ratio (0 at λ = 0).
double damping_ratio(std::complex<double> l) { return std::abs(l) > 0.0 ? -l.real() / std::abs(l) : 0.0; }

/// The JSON object's last two keys: `eigenvalues` as [re, im] pairs and their `damping_ratio`.
void print_eigenvalues(const std::vector<std::complex<double>>& eig)
{
  std::printf("  \"eigenvalues\": [");
  for (std::size_t i = 0; i < eig.size(); ++i) std::printf("%s[%.17g, %.17g]", i ? ", " : "", eig[i].real(), eig[i].imag());
  std::printf("],\n  \"damping_ratio\": [");
  for (std::size_t i = 0; i < eig.size(); ++i) std::printf("%s%.17g", i ? ", " : "", damping_ratio(eig[i]));
  std::printf("]\n}\n");
}

/// The continuum closed loop's poles (spectrum --exact), with the instrument's two as in the FE
/// spectrum; a failed search is a solver failure (exit 3).
int exact_spectrum(const flexarm::config::Scenario& sc, const flexarm::models::BuiltModel& model,
                   const SpectrumRequest& r)
{
  flexarm::ReferenceOptions options;
  options.frequency = r.frequency;
  options.frequency_source = "--frequency";
  flexarm::ContinuumSearch search;
  try {
    search = flexarm::continuum_search(model, options);
  } catch (const ConfigError&) {
    throw;
  } catch (const flexarm::Error& e) {
    throw flexarm::SolverError(0.0, std::string("the exact closed-loop poles: ") + e.what());
  }
  const flexarm::analysis::PoleSet& set = search.poles;
  std::vector<std::complex<double>> eig = set.poles;
  if (model.instrument.bandwidth > 0.0)
    eig.push_back(model.instrument.bandwidth * std::complex<double>(-1.0, 1.0) / std::sqrt(2.0));
  std::sort(eig.begin(), eig.end(), [](auto a, auto b) {
    return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() > b.real();
  });
  double abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& e : eig) abscissa = std::max(abscissa, e.real());
  if (r.count && std::size_t(*r.count) < eig.size()) eig.resize(std::size_t(*r.count));
  if (r.format == "json") {
    std::printf("{\n  \"model\": \"%s\",\n  \"controller\": \"%s\",\n  \"exact\": true,\n", model.name.c_str(),
                model.controller->name().c_str());
    std::printf("  \"rectangle\": [%.17g, %.17g, %.17g],\n  \"counted\": %d,\n", set.re_min, set.re_max, set.im_max,
                set.counted);
    std::printf("  \"fe_left_out\": %d,\n", search.left_out);
    std::printf("  \"spectral_abscissa\": %.17g,\n", abscissa);
    print_eigenvalues(eig);
    return 0;
  }
  std::printf("exact closed-loop poles of %s (the continuum arm; %s control)\n", printable(sc.source).c_str(),
              model.controller->name().c_str());
  std::printf("  %d poles in re [%.6g, %.6g] 1/s, im [0, %.6g] rad/s, each counted by the argument principle%s\n",
              set.counted, set.re_min, set.re_max, set.im_max,
              model.instrument.bandwidth > 0.0 ? "; plus the force instrument's pole" : "");
  std::printf("  every FE closed-loop eigenvalue with |im| up to 1.2 x %.6g rad/s lies in it", set.im_max);
  if (search.left_out > 0) std::printf(", but %d left of it (%s)", search.left_out, search.reason.c_str());
  std::printf("\n");
  std::printf("  spectral abscissa %.9g 1/s of the poles listed (the slowest decay rate there is its negative)\n", abscissa);
  std::printf("  %4s %22s %22s %12s\n", "", "re [1/s]", "im [rad/s]", "zeta");
  for (std::size_t i = 0; i < eig.size(); ++i)
    std::printf("  %4zu %22.15g %22.15g %12.4e\n", i + 1, eig[i].real(), eig[i].imag(), damping_ratio(eig[i]));
  return 0;
}

}  // namespace

int spectrum(const SpectrumRequest& r)
{
  const flexarm::config::Scenario sc = flexarm::config::load_scenario(r.config, r.sets);
  const flexarm::models::BuiltModel model = sc.spec->build();
  if (r.exact) return exact_spectrum(sc, model, r);
  const flexarm::dae::MechanicalSystem& system = model.system;
  const Eigen::Index states = 2 * (system.n_dofs() - system.n_constraints()) + 2;
  if (states > 6000)
    throw ConfigError(printable(sc.source) + ": the closed loop has about " + std::to_string(states) +
                      " states; spectrum solves it densely (at most 6000): use fewer elements or a modal arm "
                      "(discretization.modes)");
  const flexarm::analysis::ClosedLoopSpectrum spectrum =
      flexarm::analysis::closed_loop_spectrum(system, *model.controller, model.instrument);
  std::vector<std::complex<double>> eig = spectrum.eigenvalues;
  const double abscissa = spectrum.abscissa;
  // What a real part can be trusted to: the eigensolver's backward error, ε·max|λ| (a
  // barely damped high mode's real part below it is not resolved).
  const double roundoff = 2.220446049250313e-16 * spectrum.largest;
  if (r.count && std::size_t(*r.count) < eig.size()) eig.resize(std::size_t(*r.count));

  if (r.format == "json") {
    std::printf("{\n  \"model\": \"%s\",\n  \"controller\": \"%s\",\n  \"states\": %ld,\n", model.name.c_str(),
                model.controller->name().c_str(), long(spectrum.states));
    std::printf("  \"spectral_abscissa\": %.17g,\n  \"roundoff\": %.17g,\n", abscissa, roundoff);
    print_eigenvalues(eig);
    return 0;
  }
  std::printf("closed-loop spectrum of %s (%s; %s control, %ld states)\n", printable(sc.source).c_str(),
              model.discretization.c_str(), model.controller->name().c_str(), long(spectrum.states));
  std::printf("  spectral abscissa %.9g 1/s (the slowest decay rate is its negative)\n", abscissa);
  if (std::abs(abscissa) <= 100.0 * roundoff)
    std::printf("                    within 100 x round-off (eps max|lambda| = %.2g 1/s) of 0: no decay margin is "
                "resolved\n", roundoff);
  std::printf("  %4s %22s %22s %12s\n", "", "re [1/s]", "im [rad/s]", "zeta");
  for (std::size_t i = 0; i < eig.size(); ++i)
    std::printf("  %4zu %22.15g %22.15g %12.4e\n", i + 1, eig[i].real(), eig[i].imag(), damping_ratio(eig[i]));
  return 0;
}


int reference(const ReferenceRequest& r)
{
  const flexarm::config::Scenario sc = flexarm::config::load_scenario(r.config, r.sets);
  std::string fallback = sc.output_file;
  {
    const std::size_t dot = fallback.rfind('.'), slash = fallback.find_last_of('/');
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) fallback.resize(dot);
    fallback += "_reference.csv";
  }
  const flexarm::trace::OutputTarget target =
      r.output ? flexarm::trace::check_output(*r.output, {r.config}, "-o")
               : flexarm::trace::check_output(fallback, {r.config}, "the default reference name (" + fallback + ")");
  const flexarm::models::BuiltModel model = sc.spec->build();
  flexarm::ReferenceOptions options;
  options.frequency = r.frequency;
  options.frequency_source = "--frequency";
  std::vector<std::vector<double>> rows;
  flexarm::ReferenceTrace trace;
  try {
    trace = flexarm::reference(model, sc.simulation, options, [&](const std::vector<double>& row) { rows.push_back(row); });
  } catch (const ConfigError&) {
    throw;
  } catch (const flexarm::SolverError&) {  // the self-check: it says what failed
    throw;
  } catch (const flexarm::Error& e) {
    throw flexarm::SolverError(0.0, std::string("the continuum reference: ") + e.what());
  }
  // A series that is not finite is no answer: nothing is written.
  for (const auto& row : rows)
    for (const double v : row)
      if (!std::isfinite(v))
        throw flexarm::SolverError(row[0], "the continuum reference is not finite; nothing was written");
  flexarm::trace::CsvWriter writer(target, trace.header);
  for (const auto& row : rows) writer.write(row);
  writer.commit();
  if (r.quiet) return 0;
  const std::size_t n = trace.units.size();
  std::printf("continuum reference of %s (%s control)\n", printable(sc.source).c_str(), model.controller->name().c_str());
  std::printf("  poles             %d in re [%.6g, %.6g] 1/s, im [0, %.6g] rad/s (argument principle), %zu terms\n",
              trace.poles.counted, trace.poles.re_min, trace.poles.re_max, trace.poles.im_max, trace.terms);
  if (trace.left_out > 0)
    std::printf("                    %d FE eigenvalues left of re_min (%s): counted in the error estimate\n",
                trace.left_out, trace.left_out_reason.c_str());
  if (trace.abscissa > 0.0)
    std::printf("  unstable          the closed loop grows like e^(%.6g t): the series has its growing poles\n",
                trace.abscissa);
  std::printf("  %-24s %16s %16s %12s\n", "column", "at t_end", "max |error est.|", "after 0.1 s");
  for (std::size_t j = 0; j < n; ++j) {
    double worst = 0.0, late = 0.0;
    for (const auto& row : rows) {
      worst = std::max(worst, row[1 + n + j]);
      if (row[0] >= 0.1) late = std::max(late, row[1 + n + j]);
    }
    std::printf("  %-24s %16.9g %16.3g %12.3g\n", trace.header[1 + j].c_str(), rows.empty() ? 0.0 : rows.back()[1 + j],
                worst, late);
  }
  if (!trace.skipped.empty()) {
    std::printf("  not in the reference (no continuum value):");
    for (const auto& s : trace.skipped) std::printf(" %s", s.c_str());
    std::printf("\n");
  }
  std::printf("  trace             %s (%zu rows)\n", printable(target.path).c_str(), rows.size());
  return 0;
}

}  // namespace flexsim
