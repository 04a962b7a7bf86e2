// flexsim spectrum: eigenvalues of the controlled FE closed loop (its spectral abscissa,
// damping and each eigenvalue's round-off bound), and with --exact the continuum loop's poles.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../verb.hpp"
#include "../verb_results.hpp"

#include "flexarm/analysis/closed_loop_spectrum.hpp"
#include "flexarm/analysis/sampled_spectrum.hpp"
#include "flexarm/control/sampled_controller.hpp"
#include "flexarm/analysis/modes.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/analysis/reference.hpp"
#include "flexarm/resource_estimate.hpp"

namespace flexsim {

namespace {

using flexarm::ConfigError;
using flexarm::printable;

/// --sample-periods: a list "T1,T2,…" or a range "A:B[:n]" (n periods spaced evenly in log, 20
/// by default), ascending.
std::vector<double> parse_sample_periods(const std::string& text)
{
  const auto fail = [&](const std::string& why) -> std::vector<double> {
    throw ConfigError("--sample-periods " + printable(text) + ": " + why);
  };
  const auto number = [&](const std::string& part) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || !(v > 0.0) || !std::isfinite(v))
      fail("'" + printable(part) + "' is not a positive period [s]");
    return v;
  };
  std::vector<std::string> parts;
  const char separator = text.find(':') != std::string::npos ? ':' : ',';
  std::size_t at = 0;
  for (;;) {
    const std::size_t next = text.find(separator, at);
    parts.push_back(text.substr(at, next == std::string::npos ? std::string::npos : next - at));
    if (next == std::string::npos) break;
    at = next + 1;
  }
  std::vector<double> periods;
  if (separator == ':') {
    if (parts.size() < 2 || parts.size() > 3) return fail("a range is A:B or A:B:n");
    const double a = number(parts[0]), b = number(parts[1]);
    long n = 20;
    if (parts.size() == 3) {
      const double count = number(parts[2]);
      if (count != std::floor(count) || count < 2 || count > 10000) return fail("n must be an integer in [2, 10000]");
      n = long(count);
    }
    if (!(b > a)) return fail("the range's end must be greater than its start");
    for (long i = 0; i < n; ++i) periods.push_back(i == n - 1 ? b : a * std::pow(b / a, double(i) / double(n - 1)));
  } else {
    for (const auto& part : parts) periods.push_back(number(part));
    if (periods.size() > 10000) return fail("at most 10000 periods");
  }
  std::sort(periods.begin(), periods.end());
  periods.erase(std::unique(periods.begin(), periods.end()), periods.end());
  return periods;
}

/// "stable", "unstable" or "marginal" (within round-off of the unit circle).
const char* stability(const flexarm::analysis::SampledSpectrum& s)
{
  return s.stable() ? "stable" : s.unstable() ? "unstable" : "marginal";
}

/// What the sampled loop's linear map leaves out, for the heading (empty: nothing).
std::string sampled_omissions(const flexarm::SimulationOptions& o)
{
  if (o.sensors.channels.empty() && o.actuator_limits.empty()) return "";
  return "the sensors' offsets, noise and quantisation and the actuators' limits are not part of the linear map";
}

/// The sampled loop's multipliers (the config's controller.sample_period) or, with
/// --sample-periods, the largest |z| per period and where the loop first becomes unstable.
int sampled_spectrum(const flexarm::config::Scenario& sc, const flexarm::models::BuiltModel& model,
                     const SpectrumRequest& r, Json* result)
{
  const flexarm::control::Controller& law = *model.controller;
  if (!law.is_linear())
    throw ConfigError(printable(sc.source) + ": the sampled loop's spectrum needs a linear law; " + law.name() +
                      " is not");
  const double delay = sc.simulation.sampling.delay;
  const flexarm::analysis::SampledPlant plant =
      flexarm::analysis::sampled_plant(model.system, law.readings(), law.actuators());
  const std::string left_out = sampled_omissions(sc.simulation);
  if (!r.sample_periods.empty()) {
    const std::vector<double> periods = parse_sample_periods(r.sample_periods);
    const flexarm::analysis::PeriodScan scan = flexarm::analysis::scan_sample_periods(plant, law, periods, delay);
    if (r.format == "json") {
      Json j;
      j["model"] = model.name;
      j["controller"] = law.name();
      j["delay"] = delay;
      Json rows = Json::array();
      for (const auto& s : scan.at)
        rows.push_back({{"sample_period", s.period},
                        {"largest_multiplier", finite_or_null(s.largest)},
                        {"roundoff", finite_or_null(s.roundoff)},
                        {"stability", stability(s)}});
      j["periods"] = rows;
      j["largest_stable_sample_period"] = finite_or_null(scan.largest_stable);
      j["stable_below"] = std::isnan(scan.largest_stable) ? Json(nullptr) : Json(scan.stable_below);
      j["reason"] = std::isnan(scan.largest_stable) ? Json(scan.reason) : Json(nullptr);
      return emit(j, result);
    }
    std::printf("sampled closed loop of %s (%s; %s control sampled, delay %g s)\n", printable(sc.source).c_str(),
                model.discretization.c_str(), law.name().c_str(), delay);
    if (!left_out.empty()) std::printf("  note              %s\n", left_out.c_str());
    std::printf("  %16s %22s %10s  %s\n", "T [s]", "largest |z|", "+-", "");
    for (const auto& s : scan.at)
      std::printf("  %16.9g %22.15g %10.2g  %s\n", s.period, s.largest, s.roundoff,
                  s.stable()     ? "stable"
                  : s.unstable() ? "unstable"
                                 : "marginal (within round-off of 1)");
    if (std::isnan(scan.largest_stable))
      std::printf("  largest stable sample period: none found (%s)\n", scan.reason.c_str());
    else
      std::printf("  largest stable sample period %.9g s (largest |z| reaches 1 there, bisected to 1e-6 relative)%s\n",
                  scan.largest_stable,
                  scan.stable_below ? "" : "; below it the loop is marginal (|z| within round-off of 1), not stable");
    return 0;
  }
  const flexarm::control::SampledLaw sampled(law, sc.simulation.sampling.period);
  const flexarm::analysis::SampledSpectrum s = flexarm::analysis::sampled_spectrum(plant, sampled, delay);
  std::vector<std::complex<double>> z = s.multipliers, eq = s.equivalent;
  if (r.count && std::size_t(*r.count) < z.size()) {
    z.resize(std::size_t(*r.count));
    eq.resize(std::size_t(*r.count));
  }
  if (r.format == "json") {
    Json j;
    j["model"] = model.name;
    j["controller"] = sampled.name();
    j["sample_period"] = s.period;
    j["delay"] = delay;
    j["states"] = long(s.states);
    j["largest_multiplier"] = finite_or_null(s.largest);
    j["roundoff"] = finite_or_null(s.roundoff);
    j["stability"] = stability(s);
    Json pairs = Json::array(), magnitudes = Json::array(), equivalent = Json::array();
    for (std::size_t i = 0; i < z.size(); ++i) {
      pairs.push_back({finite_or_null(z[i].real()), finite_or_null(z[i].imag())});
      magnitudes.push_back(finite_or_null(std::abs(z[i])));
      equivalent.push_back({finite_or_null(eq[i].real()), finite_or_null(eq[i].imag())});
    }
    j["multipliers"] = pairs;
    j["magnitudes"] = magnitudes;
    j["equivalent_eigenvalues"] = equivalent;
    return emit(j, result);
  }
  std::printf("sampled closed-loop spectrum of %s (%s; %s, T = %g s, delay %g s; %ld states of the one-period map)\n",
              printable(sc.source).c_str(), model.discretization.c_str(), sampled.name().c_str(), s.period, delay,
              long(s.states));
  if (!left_out.empty()) std::printf("  note              %s\n", left_out.c_str());
  std::printf("  largest |z|       %.15g +- %.2g: %s\n", s.largest, s.roundoff,
              s.stable()     ? "stable (every multiplier inside the unit circle)"
              : s.unstable() ? "UNSTABLE (a multiplier outside the unit circle)"
                             : "marginal (a multiplier within round-off of the unit circle)");
  std::printf("  %4s %22s %22s %22s %22s\n", "", "|z|", "arg z [rad]", "re s = ln|z|/T [1/s]", "im s [rad/s]");
  for (std::size_t i = 0; i < z.size(); ++i)
    std::printf("  %4zu %22.15g %22.15g %22.15g %22.15g\n", i + 1, std::abs(z[i]), std::arg(z[i]), eq[i].real(),
                eq[i].imag());
  return 0;
}

/// spectrum's dense eigen-decomposition with both eigenvector sets (for each eigenvalue's error
/// bound): CPU seconds per n³ states, measured on Morita's full arm on a 2-core machine
/// (20 s at n = 1026, 160 s at n = 2050).
constexpr double dense_spectrum_seconds_per_n3 = 1.9e-8;
/// −re/|λ|: a mode's damping ratio (0 at λ = 0).
double damping_ratio(std::complex<double> l) { return std::abs(l) > 0.0 ? -l.real() / std::abs(l) : 0.0; }
/// The JSON object's last two keys: `eigenvalues` as [re, im] pairs and their `damping_ratio`.
void add_eigenvalues(Json& j, const std::vector<std::complex<double>>& eig)
{
  Json pairs = Json::array(), zeta = Json::array();
  for (const auto& e : eig) {
    pairs.push_back({finite_or_null(e.real()), finite_or_null(e.imag())});
    zeta.push_back(finite_or_null(damping_ratio(e)));
  }
  j["eigenvalues"] = pairs;
  j["damping_ratio"] = zeta;
}

/// The band of the settling estimate, as the run summary's settling time: ±2 % of the final value.
constexpr double settling_band = 0.02;

/// Where a modal arm's spectrum stops being the arm's: the lowest hub-locked frequency of the
/// full FE arm that the modal arm lacks (its own hub-locked frequencies agree with the full
/// arm's below it); 0 for a full FE arm or where the full arm cannot be built.
double truncation_frequency(const ConfigInput& input, const flexarm::models::BuiltModel& model)
{
  if (!model.fe_mesh || model.fe_mesh->basis.cols() == 0) return 0.0;
  std::vector<std::string> sets = input.sets;
  sets.emplace_back("discretization.modes=all");
  try {
    const flexarm::models::BuiltModel full = flexarm::config::load_scenario(input.config, sets).spec->build();
    const int count = int(model.fe_mesh->basis.cols()) + 1;
    const Eigen::VectorXd modal = flexarm::analysis::natural_modes(model.system, model.hub_coordinates, count).omega;
    const Eigen::VectorXd all = flexarm::analysis::natural_modes(full.system, full.hub_coordinates, count).omega;
    for (Eigen::Index k = 0; k < all.size(); ++k)
      if (k >= modal.size() || std::abs(modal[k] - all[k]) > 1e-6 * all[k]) return all[k];
  } catch (const flexarm::Error&) {
  }
  return 0.0;
}

/// Each eigenvalue's source, "arm" made "truncation" from a modal arm's truncation_frequency
/// on: there the basis, not the arm, sets the poles (the arm has more of them there).
std::vector<std::string> labelled_sources(const flexarm::analysis::ClosedLoopSpectrum& spectrum, double truncation)
{
  std::vector<std::string> sources = spectrum.sources;
  for (std::size_t i = 0; i < sources.size(); ++i)
    if (truncation > 0.0 && sources[i] == "arm" && spectrum.eigenvalues[i].imag() >= truncation)
      sources[i] = "truncation";
  return sources;
}

/// The settling estimate and the dominant poles, after the heading.
void print_settling(const flexarm::analysis::ClosedLoopSpectrum& spectrum,
                    const flexarm::analysis::SettlingEstimate& settling, const std::vector<std::string>& sources,
                    const std::string& unit)
{
  const char* name = spectrum.response.c_str();
  if (std::isnan(settling.time)) {
    std::printf("  settling estimate %s from rest (%.4g to %.4g %s): none (%s)\n", name, spectrum.response_start,
                spectrum.response_final, unit.c_str(),
                spectrum.response_final == 0.0 ? "its final value is 0"
                                               : "a term grows, or terms that do not decay fill the band");
    return;
  }
  std::printf("  settling estimate %s from rest (%.4g to %.4g %s) within %g %% of its final value by t = %.4g s at\n"
              "                    the latest (the modal envelope; flexsim run measures the trace's own)\n",
              name, spectrum.response_start, spectrum.response_final, unit.c_str(), 100.0 * settling_band,
              settling.time);
  std::printf("  dominant poles    the terms that make up the envelope then:\n");
  for (std::size_t k = 0; k < settling.dominant.size(); ++k) {
    const std::size_t i = settling.dominant[k];
    std::printf("                    #%-3zu %11.4g %+11.4gi  %-10s %3.0f %%\n", i + 1, spectrum.eigenvalues[i].real(),
                spectrum.eigenvalues[i].imag(), sources[i].c_str(), 100.0 * settling.shares[k]);
  }
  // The slowest pole the abscissa names may be one the reading barely sees.
  std::size_t slowest = 0;
  for (std::size_t i = 1; i < spectrum.eigenvalues.size(); ++i)
    if (spectrum.eigenvalues[i].real() > spectrum.eigenvalues[slowest].real()) slowest = i;
  std::printf("  slowest pole      #%zu (%s) carries %.3g %s of %s's step response\n", slowest + 1,
              sources[slowest].c_str(), spectrum.amplitudes[slowest], unit.c_str(), name);
}

/// The continuum closed loop's poles (spectrum --exact), with the instrument's two as in the FE
/// spectrum; a failed search is a solver failure (exit 3).
int exact_spectrum(const flexarm::config::Scenario& sc, const flexarm::models::BuiltModel& model,
                   const SpectrumRequest& r, Json* result)
{
  flexarm::analysis::ReferenceOptions options;
  options.frequency = r.frequency;
  options.frequency_source = "--frequency";
  flexarm::analysis::ContinuumSearch search;
  try {
    search = flexarm::analysis::continuum_search(model, options);
  } catch (const ConfigError&) {
    throw;
  } catch (const flexarm::Error& e) {
    throw flexarm::SolverError(0.0, std::string("the exact closed-loop poles: ") + e.what());
  }
  const flexarm::analysis::PoleSet& set = search.poles;
  std::vector<std::complex<double>> eig = set.poles;
  if (model.instrument.bandwidth > 0.0) eig.push_back(model.instrument.pole());
  std::sort(eig.begin(), eig.end(),
            [](auto a, auto b) { return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() > b.real(); });
  double abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& e : eig) abscissa = std::max(abscissa, e.real());
  if (r.count && std::size_t(*r.count) < eig.size()) eig.resize(std::size_t(*r.count));
  if (r.format == "json") {
    Json j;
    j["model"] = model.name;
    j["controller"] = model.controller->name();
    j["exact"] = true;
    j["rectangle"] = finite_list({set.re_min, set.re_max, set.im_max});
    j["counted"] = set.counted;
    j["fe_left_out"] = search.left_out;
    j["spectral_abscissa"] = finite_or_null(abscissa);
    add_eigenvalues(j, eig);
    return emit(j, result);
  }
  std::printf("exact closed-loop poles of %s (the continuum arm; %s control)\n", printable(sc.source).c_str(),
              model.controller->name().c_str());
  std::printf("  %d poles in re [%.6g, %.6g] 1/s, im [0, %.6g] rad/s, each counted by the argument principle%s\n",
              set.counted, set.re_min, set.re_max, set.im_max,
              model.instrument.bandwidth > 0.0 ? "; plus the force instrument's pole" : "");
  std::printf("  every FE closed-loop eigenvalue with |im| up to 1.2 x %.6g rad/s lies in it", set.im_max);
  if (search.left_out > 0) std::printf(", but %d left of it (%s)", search.left_out, search.reason.c_str());
  std::printf("\n");
  std::printf("  spectral abscissa %.9g 1/s of the poles listed (the slowest decay rate there is its negative)\n",
              abscissa);
  std::printf("  %4s %22s %22s %12s\n", "", "re [1/s]", "im [rad/s]", "zeta");
  for (std::size_t i = 0; i < eig.size(); ++i)
    std::printf("  %4zu %22.15g %22.15g %12.4e\n", i + 1, eig[i].real(), eig[i].imag(), damping_ratio(eig[i]));
  return 0;
}

/// The verb; with `result`, the JSON object goes there instead of stdout.
int spectrum(const SpectrumRequest& r, Json* result)
{
  const flexarm::config::Scenario sc = load_config(r.input);
  // The dense closed loop's size and time, from the config before the build where it says
  // it: refused beyond max_solve_seconds, as modes refuses, and announced beyond a few seconds.
  const auto check_states = [&](Eigen::Index coordinates, Eigen::Index constraints, bool announce) {
    const Eigen::Index states = 2 * (coordinates - constraints) + 2;
    const double n = double(states), seconds = dense_spectrum_seconds_per_n3 * n * n * n;
    if (states > 6000 || seconds > max_solve_seconds)
      throw ConfigError(printable(sc.source) + ": the closed loop has about " + std::to_string(states) +
                        " states; spectrum solves it densely, which would take " + flexarm::format_duration(seconds) +
                        " (at most " + flexarm::formatted("%.0f", max_solve_seconds) +
                        " s, and 6000 states): use fewer elements or a modal arm (discretization.modes)");
    if (announce && seconds > flexarm::announced_seconds)
      std::fprintf(stderr, "flexsim: note: the dense eigen-decomposition of the closed loop's %ld states takes %s\n",
                   long(states), flexarm::format_duration(seconds).c_str());
  };
  if (!r.exact && sc.size) check_states(sc.size->coordinates, sc.size->constraints, true);
  const flexarm::models::BuiltModel model = sc.spec->build();
  if (r.exact) return exact_spectrum(sc, model, r, result);
  if (sc.simulation.sampling.active() || !r.sample_periods.empty()) return sampled_spectrum(sc, model, r, result);
  const flexarm::dae::MechanicalSystem& system = model.system;
  check_states(system.n_dofs(), system.n_constraints(), !sc.size);
  const flexarm::analysis::ClosedLoopSpectrum spectrum =
      flexarm::analysis::closed_loop_spectrum(system, *model.controller, model.instrument);
  std::vector<std::complex<double>> eig = spectrum.eigenvalues;
  std::vector<double> errors = spectrum.errors;
  const double abscissa = spectrum.abscissa;
  // What a real part can be trusted to: the eigensolver's backward error, ε·max|λ| (a
  // barely damped high mode's real part below it is not resolved); each eigenvalue's own
  // bound multiplies that by its condition.
  const double roundoff = 2.220446049250313e-16 * spectrum.largest;
  if (!spectrum.resolved()) {
    char what[400];
    std::snprintf(what, sizeof what,
                  "spectrum: round-off leaves the spectral abscissa (%.3g 1/s) anywhere in [%.3g, %.3g] 1/s: an "
                  "eigenvalue there is too ill-conditioned for double precision (the inputs' scales lie too far "
                  "apart: a mode damped far beyond critical, a stiffness or gain orders of magnitude from the others)",
                  abscissa, spectrum.abscissa_low, spectrum.abscissa_high);
    throw flexarm::SolverError(0.0, what);
  }
  const double truncation = truncation_frequency(r.input, model);
  const std::vector<std::string> sources = labelled_sources(spectrum, truncation);
  const flexarm::analysis::SettlingEstimate settling = flexarm::analysis::settling_estimate(spectrum, settling_band);
  if (r.count && std::size_t(*r.count) < eig.size()) {
    eig.resize(std::size_t(*r.count));
    errors.resize(std::size_t(*r.count));
  }
  const double margin = std::max(abscissa - spectrum.abscissa_low, spectrum.abscissa_high - abscissa);
  const bool amplitudes = !spectrum.amplitudes.empty();
  const std::string unit = amplitudes ? system.reading(spectrum.response).unit : "";

  if (r.format == "json") {
    Json j;
    j["model"] = model.name;
    j["controller"] = model.controller->name();
    j["states"] = long(spectrum.states);
    j["spectral_abscissa"] = finite_or_null(abscissa);
    j["roundoff"] = finite_or_null(roundoff);
    j["abscissa_error"] = finite_or_null(margin);
    j["errors"] = finite_list(errors);
    j["sources"] = std::vector<std::string>(sources.begin(), sources.begin() + long(eig.size()));
    j["truncation_frequency"] = truncation > 0.0 ? Json(truncation) : Json(nullptr);
    if (amplitudes) {
      j["response"] = {
          {"reading", spectrum.response},
          {"unit", unit},
          {"start", finite_or_null(spectrum.response_start)},
          {"final", finite_or_null(spectrum.response_final)},
          {"amplitudes", finite_list({spectrum.amplitudes.begin(), spectrum.amplitudes.begin() + long(eig.size())})}};
      Json dominant = Json::array();
      for (std::size_t k = 0; k < settling.dominant.size(); ++k)
        dominant.push_back({{"index", settling.dominant[k] + 1}, {"share", settling.shares[k]}});
      j["settling_estimate"] = {
          {"band", settling_band}, {"time", finite_or_null(settling.time)}, {"dominant", dominant}};
    } else {
      j["response"] = nullptr;
      j["settling_estimate"] = nullptr;
    }
    add_eigenvalues(j, eig);
    return emit(j, result);
  }
  std::printf("closed-loop spectrum of %s (%s; %s control, %ld states)\n", printable(sc.source).c_str(),
              model.discretization.c_str(), model.controller->name().c_str(), long(spectrum.states));
  if (amplitudes) print_settling(spectrum, settling, sources, unit);
  if (truncation > 0.0)
    std::printf(
        "  truncation        from %.6g rad/s on, the modal arm lacks modes the full FE arm has: poles there\n"
        "                    are the basis' (source truncation; --set discretization.modes=all for the arm's)\n",
        truncation);
  std::printf("  spectral abscissa %.9g 1/s +- %.2g (the slowest decay rate is its negative)\n", abscissa, margin);
  if (spectrum.abscissa_low <= 0.0 && spectrum.abscissa_high >= 0.0)
    std::printf("                    0 is within round-off of it (eps max|lambda| = %.2g 1/s): no decay margin is "
                "resolved\n",
                roundoff);
  const std::string amplitude_heading = amplitudes ? "in " + spectrum.response + " [" + unit + "]" : "";
  std::printf("  %4s %22s %22s %12s %10s  %-10s %s\n", "", "re [1/s]", "im [rad/s]", "zeta", "+- [1/s]", "source",
              amplitude_heading.c_str());
  for (std::size_t i = 0; i < eig.size(); ++i) {
    const std::string amplitude = amplitudes ? flexarm::formatted("%.3g", spectrum.amplitudes[i]) : "";
    std::printf("  %4zu %22.15g %22.15g %12.4e %10.2g  %-10s %s\n", i + 1, eig[i].real(), eig[i].imag(),
                damping_ratio(eig[i]), errors[i], sources[i].c_str(), amplitude.c_str());
  }
  return 0;
}


}  // namespace

Json spectrum_result(const SpectrumRequest& request)
{
  SpectrumRequest r = request;
  r.format = "json";
  Json j;
  (void)spectrum(r, &j);
  return j;
}

Verb add_spectrum(CLI::App& app)
{
  auto r = std::make_shared<SpectrumRequest>();
  auto count = std::make_shared<int>(0);
  CLI::App* cmd =
      app.add_subcommand("spectrum", "eigenvalues of the controlled FE closed loop, its spectral abscissa and damping");
  add_config_options(*cmd, r->input);
  CLI::Option* count_option =
      cmd->add_option("--count", *count, "keep the n eigenvalues of smallest |im|")->check(CLI::Range(1, 1000000));
  add_format_option(*cmd, r->format);
  CLI::Option* exact = cmd->add_flag(
      "--exact", r->exact, "the continuum closed loop's poles (roots of its exact characteristic function, counted)");
  cmd->add_option("--frequency", r->frequency,
                  "with --exact: poles up to this |im| [rad/s] (default: just above the FE closed loop's "
                  "48th oscillating pole)")
      ->check(frequency_value)
      ->needs(exact);
  cmd->add_option("--sample-periods", r->sample_periods,
                  "the controller sampled at each period T1,T2,... or over a range A:B[:n] (n log-spaced, 20 by "
                  "default): the largest |z| per period, and the largest stable sample period")
      ->excludes(exact);
  return {cmd, [r, count, count_option] {
            if (count_option->count()) r->count = *count;
            return spectrum(*r, nullptr);
          }};
}

}  // namespace flexsim
