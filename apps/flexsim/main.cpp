// flexsim: simulate and analyse force control of flexible arms from YAML configs.
// Exit codes: 0 success, 1 internal error, 2 bad input (config or command line),
// 3 solver or write failure (the rows computed so far are kept as <name>.partial.csv),
// 128 + n ended by signal n (SIGINT 130, SIGTERM 143, SIGHUP 129, …: the rows so far kept
// likewise once there are any; signals.hpp).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "analysis_verbs.hpp"
#include "output_file.hpp"
#include "signals.hpp"

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/simulate.hpp"
#include "flexarm/trace/csv_writer.hpp"
#include "flexarm/version.hpp"

namespace {

using flexarm::printable;
using flexarm::config::Scenario;
using flexarm::models::BuiltModel;

/// Flushes stdout: output that could not be written (a full disk, a closed pipe) is a
/// failure, never exit 0.
int finish_stdout(int code)
{
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;  // first: std::cout's flush is this one, and
  const int error = errno;                        // glibc drops the buffer of a failed write
  std::cout.flush();
  if (flushed && !std::ferror(stdout) && std::cout.good()) return code;
  std::fprintf(stderr, "flexsim: cannot write to standard output: %s\n",
               error != 0 ? std::strerror(error) : "a write failed");
  return code == 0 ? 3 : code;
}

/// Where a run's field output went, for the summary.
struct FieldShown {
  std::string file;
  std::size_t stations = 0;
  long stride = 1;
};

/// A linear-range measure's peak as the summary shows it, "|theta| 1 rad" or "|w_tip|/L 1.01",
/// with `between` between the name and the value.
std::string shown_peak(const flexarm::trace::RangeMeasure& m, const char* between = " ")
{
  using flexarm::readable;
  if (m.name == "tip_deflection") return "|w_tip|/L" + (between + readable(m.peak, 3));
  return "|" + m.column + "|" + between + readable(m.peak, 3) + " rad";
}

/// The measures past the limit, each "|theta| up to 1 rad, past the limit from t = 0 s".
std::vector<std::string> range_exceeded(const flexarm::trace::RunSummary& s)
{
  std::vector<std::string> out;
  for (const auto& m : s.range)
    if (m.exceeded())
      out.push_back(shown_peak(m, " up to ") + ", past the limit from t = " + flexarm::readable(m.exceeded_from, 6) +
                    " s");
  return out;
}

/// What the linear model neglects at the run's largest angle a: terms of relative size a²/2,
/// an expansion that says nothing more once a reaches a radian.
std::string neglected(const flexarm::trace::RunSummary& s)
{
  double a = 0.0;
  for (const auto& m : s.range) a = std::max(a, m.peak);
  if (a < 1.0)
    return "the terms it neglects reach about " + flexarm::readable(50.0 * a * a, 2) + " % of those it keeps";
  return "the terms it neglects are as large as those it keeps";
}

void print_summary(const Scenario& sc, const BuiltModel& model, const std::string& trace_path,
                   const flexarm::trace::RunSummary& s, const std::optional<FieldShown>& field)
{
  const bool target = !std::isnan(s.desired_force);  // a run without control has none
  std::printf("flexsim run %s: %s%s, %s%s%s\n", printable(sc.source).c_str(),
              target ? model.controller->name().c_str() : "no", " control", model.discretization.c_str(),
              model.notes.empty() ? "" : ", ", model.notes.c_str());
  // %g forms throughout: a force of 8e295 N is 8.03e+295, not 296 digits.
  if (target)
    std::printf("  contact force     final %.7g N, desired %.7g N (error %+.3e N); low-passed %.7g N\n", s.final_force,
                s.desired_force, s.final_force - s.desired_force, s.final_force_filtered);
  else
    std::printf("  contact force     final %.7g N, range %.6g to %.6g N; low-passed %.7g N\n", s.final_force,
                s.min_force, s.max_force, s.final_force_filtered);
  if (target) std::printf("  overshoot         %.4g %% (of the raw contact force, beyond f_d)\n", 100.0 * s.overshoot);
  if (s.min_force < 0.0)
    std::printf("  note              f < 0 from t = %.4g s (min %.4g N): the model's contact is bilateral, so the\n"
                "                    tip pulled the surface there; a real contact would have opened\n",
                s.first_pull_time, s.min_force);
  if (target && std::isnan(s.settling_time))
    std::printf("  settling time     not settled within 2 %% by t = %g s\n", s.t_end);
  else if (target && s.settling_time > 0.9 * s.t_end)  // a streak this short says nothing yet
    std::printf("  settling time     not settled by t = %g s (inside the 2 %% band only since %.4g s; run longer)\n",
                s.t_end, s.settling_time);
  else if (target)
    std::printf("  settling time     %.4g s (2 %% band of the raw contact force)\n", s.settling_time);
  if (!std::isnan(s.decay_rate))
    std::printf("  error decay       rate %.3g 1/s (fit of ln|f - f_d| from 10 %% to 0.1 %% of f_d, t = %.4g-%.4g s)\n",
                s.decay_rate, s.decay_from, s.decay_to);
  for (const auto& [column, peak] : s.peaks) {
    std::string unit;
    for (const auto& c : model.columns)
      if (c.name == column) unit = c.unit;
    std::printf("  peak |%s|%*s%.4e %s\n", column.c_str(), std::max(1, 11 - int(column.size())), "", peak,
                unit.c_str());
  }
  if (!s.range.empty()) {
    const std::vector<std::string> exceeded = range_exceeded(s);
    std::string peaks;
    for (const auto& m : s.range) peaks += (peaks.empty() ? "" : ", ") + shown_peak(m);
    if (exceeded.empty()) {
      std::printf("  linear range      within: peak %s (limit %g rad)\n", peaks.c_str(),
                  flexarm::trace::linear_range_limit);
    } else {
      std::printf("  linear range      LEFT: past the limit of %g rad (docs/theory.md §13)\n",
                  flexarm::trace::linear_range_limit);
      for (const auto& e : exceeded) std::printf("                    %s\n", e.c_str());
      std::printf("                    %s:\n                    the trace is the linear model's answer, not the arm's\n",
                  neglected(s).c_str());
    }
  }
  std::printf("  constraint        peak |G q|/L = %.2e, peak |G v|/L = %.2e 1/s\n", s.peak_constraint_residual,
              s.peak_velocity_residual);
  if (s.has_lyapunov && !s.gains_proven)
    std::printf("  Lyapunov V        largest rise above its running minimum %.2e J (not watched: the gains are\n"
                "                    outside the Lyapunov proof's conditions)\n",
                s.peak_lyapunov_increase);
  else if (s.has_lyapunov)
    std::printf("  Lyapunov V        largest rise above its running minimum %.2e J\n", s.peak_lyapunov_increase);
  if (!s.gains_proven) {
    if (std::isnan(s.spectral_abscissa))
      std::printf("  closed loop       gains outside the stability proof (controller.allow_unproven_gains); "
                  "flexsim spectrum tells whether it is stable\n");
    else
      std::printf("  closed loop       %s: spectral abscissa %+.4g 1/s, gains outside the stability proof\n"
                  "                    (controller.allow_unproven_gains)\n",
                  s.spectral_abscissa > 0.0 ? "UNSTABLE" : "stable", s.spectral_abscissa);
  }
  std::printf("  method            %s (%s)\n", s.method.c_str(), s.method_reason.c_str());
  if (s.method == "exact")
    std::printf("  solver            exact propagation of the LTI closed loop (no time-stepping error)\n");
  else
    std::printf("  solver            %ld steps, %ld residuals, %ld Jacobians, %ld error-test failures\n",
                s.stats.steps, s.stats.residual_evaluations, s.stats.jacobian_evaluations,
                s.stats.error_test_failures);
  std::printf("  wall time         %.3f s\n", s.wall_seconds);
  std::printf("  trace             %s (%ld rows to t = %g s)\n", trace_path.c_str(), s.rows, s.t_end);
  if (field)
    std::printf("  field             %s (%zu stations, every %ld trace rows)\n", field->file.c_str(), field->stations,
                field->stride);
}

/// The same summary as one JSON object (keys: docs/trace.md). JSON has no NaN or infinity: a
/// figure the run does not define is null (each key's doc says when), and one that overflowed
/// is null with its key listed under "overflowed".
void print_summary_json(const Scenario& sc, const BuiltModel& model, const std::string& trace_path,
                        const flexarm::trace::RunSummary& s, const std::optional<FieldShown>& field)
{
  using Json = nlohmann::ordered_json;
  Json overflowed = Json::array();
  auto number = [&](const std::string& key, double v) {
    if (std::isinf(v)) overflowed.push_back(key);
    return std::isfinite(v) ? Json(v) : Json(nullptr);
  };
  const bool target = !std::isnan(s.desired_force), force = !std::isnan(s.final_force);
  auto if_target = [&](const char* key, double v) { return target ? number(key, v) : Json(nullptr); };
  Json j;
  j["config"] = sc.source;
  j["model"] = model.name;
  j["controller"] = model.controller->name();
  j["discretization"] = model.discretization;
  j["notes"] = model.notes;
  j["method"] = s.method;
  j["method_reason"] = s.method_reason;
  j["desired_force"] = if_target("desired_force", s.desired_force);
  j["final_force"] = number("final_force", s.final_force);
  j["final_force_filtered"] = number("final_force_filtered", s.final_force_filtered);
  j["force_error"] = if_target("force_error", s.final_force - s.desired_force);
  j["min_force"] = force ? number("min_force", s.min_force) : Json(nullptr);
  j["max_force"] = force ? number("max_force", s.max_force) : Json(nullptr);
  j["overshoot"] = if_target("overshoot", s.overshoot);
  j["first_pull_time"] = number("first_pull_time", s.first_pull_time);
  j["settling_time"] = if_target("settling_time", s.settling_time);
  j["settled"] = target ? Json(s.settling_time <= 0.9 * s.t_end) : Json(nullptr);
  j["decay_rate"] = number("decay_rate", s.decay_rate);
  j["decay_fit_from"] = number("decay_fit_from", s.decay_from);
  j["decay_fit_to"] = number("decay_fit_to", s.decay_to);
  Json peaks = Json::object();
  for (const auto& [column, peak] : s.peaks) peaks[column] = number("peaks." + column, peak);
  j["peaks"] = peaks;
  j["peak_constraint_residual"] = number("peak_constraint_residual", s.peak_constraint_residual);
  j["peak_velocity_residual"] = number("peak_velocity_residual", s.peak_velocity_residual);
  j["peak_lyapunov_increase"] =
      s.has_lyapunov ? number("peak_lyapunov_increase", s.peak_lyapunov_increase) : Json(nullptr);
  j["lyapunov_watched"] = s.lyapunov_watched;
  j["gains_proven"] = s.gains_proven;
  j["spectral_abscissa"] = number("spectral_abscissa", s.spectral_abscissa);
  Json measures = Json::object();
  bool within = true;
  for (const auto& m : s.range) {
    within = within && !m.exceeded();
    const std::string key = "linear_range.measures." + m.name;
    measures[m.name] = {{"column", m.column},
                        {"peak", number(key + ".peak", m.peak)},
                        {"exceeded", m.exceeded()},
                        {"exceeded_from", number(key + ".exceeded_from", m.exceeded_from)}};
  }
  j["linear_range"] = {{"limit", flexarm::trace::linear_range_limit}, {"within", within}, {"measures", measures}};
  if (s.method == "exact")
    j["solver"] = nullptr;
  else
    j["solver"] = {{"steps", s.stats.steps},
                   {"residual_evaluations", s.stats.residual_evaluations},
                   {"jacobian_evaluations", s.stats.jacobian_evaluations},
                   {"nonlinear_iterations", s.stats.nonlinear_iterations},
                   {"error_test_failures", s.stats.error_test_failures},
                   {"convergence_failures", s.stats.convergence_failures}};
  j["wall_seconds"] = number("wall_seconds", s.wall_seconds);
  j["rows"] = s.rows;
  j["t_end"] = number("t_end", s.t_end);
  j["trace"] = trace_path;
  j["field"] = field ? Json{{"file", field->file}, {"stations", field->stations}, {"stride", field->stride}}
                     : Json(nullptr);
  j["overflowed"] = overflowed;
  // Paths and notes are bytes: what is not UTF-8 is replaced (U+FFFD), never a failure.
  std::printf("%s\n", j.dump(2, ' ', false, Json::error_handler_t::replace).c_str());
}

/// One progress line on a terminal (stderr), rewritten at most five times a second.
class Progress {
 public:
  Progress(double t_end, bool enabled) : t_end_(t_end), enabled_(enabled && isatty(STDERR_FILENO)) {}
  ~Progress() { clear(); }

  void update(double t)
  {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr, "\r  t = %.4g s of %g s (%5.1f %%), %.3g s simulated per s of wall time ", t, t_end_,
                 100.0 * t / t_end_, wall > 0 ? t / wall : 0.0);
    std::fflush(stderr);
    shown_ = true;
  }
  void clear()
  {
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  double t_end_;
  bool enabled_;
  bool shown_ = false;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

/// `solver.method: exact` propagates an LTI closed loop: the controller must say it is linear.
void check_method(const Scenario& sc, const BuiltModel& model)
{
  const auto& c = *model.controller;
  if (sc.simulation.method == flexarm::Method::exact && !flexarm::propagates_exactly(c))
    throw flexarm::ConfigError(sc.method_location + ": exact needs a stateless controller that declares itself " +
                               "linear; " + c.name() + " does not (use ida)");
  if (sc.simulation.start_at_equilibrium && model.system.has_motions())
    throw flexarm::ConfigError(printable(sc.source) + ": initial.state: equilibrium: a loop driven by a prescribed "
                               "motion has no equilibrium; start from rest (initial.state: rest)");
  if (sc.simulation.method == flexarm::Method::exact && !flexarm::motions_propagate_exactly(model.system))
    throw flexarm::ConfigError(sc.method_location + ": exact cannot carry a spline-table motion (it has no linear "
                               "generator); use ida or auto");
}

/// A long set-up before the first row (exact propagation's, O(states³)) is said up front.
void announce_setup(const flexarm::RunEstimate& e)
{
  if (e.setup_seconds > flexarm::announced_seconds)
    std::fprintf(stderr, "flexsim: note: exact propagation's set-up (%ld states) is expected to take %s before the "
                 "first row\n", long(e.states), flexarm::format_duration(e.setup_seconds).c_str());
}

/// Exact propagation's round-off over t_end (flexarm::exact_roundoff_drift), where the
/// propagator is quick to build (at most 1000 states; a larger one is checked as its run
/// starts): beyond flexarm::exact_drift_limit, solver.method: exact is refused and auto runs
/// IDA (e.method). Returns what validate says of it ("" where it was not estimated).
std::string check_exact_drift(const Scenario& sc, const BuiltModel& model, flexarm::RunEstimate& e)
{
  if (e.method != flexarm::Method::exact || e.states > 1000 || !flexarm::motions_propagate_exactly(model.system))
    return "";
  const double drift = flexarm::exact_roundoff_drift(model.system, *model.controller, model.instrument, sc.simulation.t_end);
  char note[200];
  std::snprintf(note, sizeof note, "; round-off over t_end about %.1e", drift);
  if (drift <= flexarm::exact_drift_limit) return note;
  if (sc.simulation.method == flexarm::Method::exact) {
    std::snprintf(note, sizeof note, "exact propagation would lose about %.1e of the trace to round-off over t_end "
                  "(at most %.0e)", drift, flexarm::exact_drift_limit);
    throw flexarm::ConfigError(sc.method_location + ": " + note + ": shorten solver.t_end, make the closed loop's "
                               "fastest rate slower (fewer elements, less damping, smaller gains) or use ida");
  }
  e.method = flexarm::Method::ida;
  return std::string(note) + ", too much for exact propagation: IDA instead";
}

/// Where a run's trace goes, and where that name came from (for messages).
flexarm::trace::OutputTarget output_target(const Scenario& sc, const std::string& config,
                                           const std::optional<std::string>& output)
{
  if (output) return flexarm::trace::check_output(*output, {config}, "-o");
  if (!sc.output_file_given) flexsim::refuse_descriptor_stem(config, sc.output_location);
  return flexarm::trace::check_output(sc.output_file, {config}, sc.output_location);
}

/// Where the field output goes: output.field.file — a relative name from the trace's directory,
/// as the default "<trace stem>_field.csv" beside the trace — checked like the trace and
/// refused when it would be the trace or its partial. A trace streamed to a descriptor has no
/// directory: a relative field file is then from the current one, and the default is refused.
std::optional<flexarm::trace::OutputTarget> field_target(const Scenario& sc, const std::string& config,
                                                         const flexarm::trace::OutputTarget& trace)
{
  if (!sc.field.enabled) return std::nullopt;
  std::string path = sc.field.file;
  if (path.empty() && trace.descriptor >= 0)
    throw flexarm::ConfigError(sc.field.file_location + ": the trace goes to a descriptor (" + printable(trace.path) +
                               "), which has no directory to put the field file in; name it with output.field.file");
  if (path.empty()) path = flexarm::trace::derived_name(trace.path, "_field.csv");
  else if (path.front() != '/' && trace.descriptor < 0)
    path = (std::filesystem::path(trace.path).parent_path() / path).string();
  flexarm::trace::OutputTarget f =
      flexarm::trace::check_output(path, {config}, sc.field.file_location, "the field output");
  // Two partials may share a name (shortened ones can): the second kept takes the next free one.
  const auto same = [](const std::string& a, const std::string& b) {
    return !a.empty() && !b.empty() &&  // a stream has no partial
           std::filesystem::weakly_canonical(a) == std::filesystem::weakly_canonical(b);
  };
  if (same(f.target, trace.target) || same(f.target, trace.partial) || same(f.partial, trace.target))
    throw flexarm::ConfigError(sc.field.file_location + ": the field file " + printable(path) +
                               " would be the trace's (or its partial's) own file; give it another name");
  return f;
}

int run(const std::string& config, const std::optional<std::string>& output, const std::vector<std::string>& sets,
        bool quiet, const std::string& format)
{
  const Scenario sc = flexsim::load_config(config, sets);
  // Before any work: the trace must not replace the config, a directory or a device.
  const flexarm::trace::OutputTarget target = output_target(sc, config, output);
  const std::optional<flexarm::trace::OutputTarget> field_out = field_target(sc, config, target);
  if (sc.size) announce_setup(flexarm::check_resources(*sc.size, sc.simulation));
  const BuiltModel model = sc.spec->build();
  check_method(sc, model);
  flexarm::RunEstimate estimate = flexarm::check_resources(model, sc.simulation);
  if (!sc.size) announce_setup(estimate);
  (void)check_exact_drift(sc, model, estimate);
  flexarm::FieldSink field;
  if (field_out) {
    field.stations = flexarm::field_stations(model, sc.field.station_count, sc.field.stations, sc.field.stations_location);
    field.stride = sc.field.stride;
  }
  flexsim::OutputFile trace(target, flexarm::trace::header(model.columns));
  std::unique_ptr<flexsim::OutputFile> field_file;
  std::vector<flexsim::OutputFile*> outputs{&trace};
  if (field_out) {
    std::vector<std::string> columns{"t", "x"};
    for (const auto& q : model.field_quantities) columns.push_back(q.name);
    field_file = std::make_unique<flexsim::OutputFile>(*field_out, columns);
    field.sink = [&](const std::vector<double>& row) { field_file->write(row); };
    outputs.push_back(field_file.get());
  }
  // A progress line would land in a trace streamed to the terminal.
  const bool show_progress = !quiet && !trace.streamed() && !(field_file && field_file->streamed());
  double t_last = 0.0;
  flexarm::trace::RunSummary summary;
  const int code = flexsim::write_guarded(
      outputs,
      [&] {
        Progress progress(sc.simulation.t_end, show_progress);
        summary = flexarm::run_model(
            model, sc.simulation,
            [&](const std::vector<double>& row) {
              t_last = row[0];
              trace.write(row);
              flexsim::stop_if_asked();
              progress.update(row[0]);
            },
            field);
        progress.clear();
        if (field_file) field_file->commit();
        trace.commit();
      },
      [&] {
        char at[64];
        std::snprintf(at, sizeof at, "t = %.9g s", t_last);
        return std::string(at);
      });
  if (code != 0) return code;
  const std::string shown = printable(target.path);
  // Out of the linear range is a warning, not a failure: the trace is still the linear model's
  // exact answer. It goes to stderr as well, where -q and JSON readers see it.
  const std::vector<std::string> exceeded = range_exceeded(summary);
  if (!exceeded.empty()) {
    std::string list;
    for (const auto& e : exceeded) list += (list.empty() ? "" : "; ") + e;
    std::fprintf(stderr, "flexsim: warning: the run left the linear model's range (limit %g rad): %s; %s: the trace "
                 "is the linear model's answer, not the arm's (docs/theory.md §13)\n",
                 flexarm::trace::linear_range_limit, list.c_str(), neglected(summary).c_str());
  }
  std::optional<FieldShown> field_shown;
  if (field_file) field_shown = FieldShown{field_out->path, field.stations.size(), field.stride};
  if (format == "json") {
    print_summary_json(sc, model, target.path, summary, field_shown);
  } else if (!quiet) {
    if (field_shown) field_shown->file = printable(field_shown->file);
    print_summary(sc, model, shown, summary, field_shown);
  }
  const int stdout_code = finish_stdout(0);
  if (stdout_code != 0)
    std::fprintf(stderr, "flexsim: the trace %s is complete; only the summary is lost\n", shown.c_str());
  return stdout_code;
}

int validate(const std::string& config, const std::vector<std::string>& sets)
{
  const Scenario sc = flexsim::load_config(config, sets);
  // What run would refuse: an output name that would destroy a file, a run too large.
  (void)field_target(sc, config, output_target(sc, config, std::nullopt));
  if (sc.size) (void)flexarm::check_resources(*sc.size, sc.simulation);
  // Building the model checks what the types cannot (e.g. the static system is solvable).
  const BuiltModel model = sc.spec->build();
  if (sc.field.enabled)
    (void)flexarm::field_stations(model, sc.field.station_count, sc.field.stations, sc.field.stations_location);
  check_method(sc, model);
  flexarm::RunEstimate e = flexarm::check_resources(model, sc.simulation);
  const std::string drift_note = check_exact_drift(sc, model, e);
  std::printf("%s: valid (%s, %s, %ld generalised coordinates, t_end = %g s)\n", printable(config).c_str(),
              model.controller->name().c_str(), model.discretization.c_str(), long(model.system.n_dofs()),
              sc.simulation.t_end);
  std::printf("  run: %s%s, %ld rows (about %.3g MB of CSV; output.max_rows = %ld), about %.3g MB of memory "
              "(this machine allows %.3g MB)\n",
              flexarm::method_name(e.method), drift_note.c_str(), e.rows, e.trace_bytes * 1e-6, sc.max_rows,
              e.memory_bytes * 1e-6, e.memory_limit * 1e-6);
  if (sc.field.enabled)
    std::printf("  field: %ld rows (about %.3g MB of CSV), counted against output.max_rows with the trace's\n",
                sc.field_rows, double(sc.field_rows) * double(2 + model.field_quantities.size()) * 24e-6);
  if (sc.size)
    std::printf("  set-up: building the model %s%s%s\n", flexarm::format_duration(sc.build.seconds).c_str(),
                e.method == flexarm::Method::exact ? ", exact propagation's set-up " : "",
                e.method == flexarm::Method::exact ? flexarm::format_duration(e.setup_seconds).c_str() : "");
  return finish_stdout(0);
}

/// A model without closed-form statics: the FE closed loop's static state with no disturbance
/// acting, as `<column>_d` for each trace column that a static state does not make 0 or a copy
/// (rates, residuals, disturbances, the low-passed force).
std::vector<flexarm::models::EquilibriumRow> fe_static_state(const Scenario& sc, const BuiltModel& model)
{
  if (model.system.has_motions())
    throw flexarm::ConfigError(printable(sc.source) + ": a loop driven by a prescribed motion has no static state "
                               "(the motion moves it); flexsim run shows where it goes");
  flexarm::SimulationOptions undisturbed = sc.simulation;
  undisturbed.disturbance.pulses.clear();
  const std::vector<double> row = flexarm::static_row(model, undisturbed, 0.0);
  const auto ends = [](const std::string& name, const char* tail) {
    const std::string t = tail;
    return name.size() >= t.size() && name.compare(name.size() - t.size(), t.size(), t) == 0;
  };
  std::vector<flexarm::models::EquilibriumRow> rows;
  for (std::size_t j = 0; j < model.columns.size(); ++j) {
    const auto& c = model.columns[j];
    if (ends(c.name, "_dot") || ends(c.name, "_rate") || ends(c.name, "_residual") || ends(c.name, "_disturbance") ||
        ends(c.name, "_filtered"))
      continue;
    rows.push_back({c.name + "_d", c.unit, std::numeric_limits<double>::quiet_NaN(), row[j + 1]});
  }
  return rows;
}

int equilibrium(const std::string& config, const std::vector<std::string>& sets, const std::string& format)
{
  const Scenario sc = flexsim::load_config(config, sets);
  const BuiltModel model = sc.spec->build();
  const bool closed_forms = !model.equilibrium.empty();
  const std::vector<flexarm::models::EquilibriumRow> rows = closed_forms ? model.equilibrium : fe_static_state(sc, model);
  // JSON has no NaN or infinity, and a non-finite static state answers nothing: the
  // closed forms and the FE solve are functions of the input, so it is out of range.
  for (const auto& r : rows)
    for (const double v : {closed_forms ? r.closed_form : 0.0, r.fe})
      if (!std::isfinite(v))
        throw flexarm::ConfigError(printable(config) + ": the static state is not finite (" + r.key + " = " +
                                   std::to_string(v) + "): an input is out of the range where it can be computed " +
                                   "(e.g. contact.desired_force)");
  if (format == "json") {
    std::printf("{\n");
    if (closed_forms)
      for (const auto& r : rows) std::printf("  \"%s\": %.17g,\n", r.key.c_str(), r.closed_form);
    for (const auto& [key, value] : model.equilibrium_counts) std::printf("  \"%s\": %ld,\n", key.c_str(), value);
    std::printf("  \"fe\": {\n");
    for (std::size_t i = 0; i < rows.size(); ++i)
      std::printf("    \"%s\": %.17g%s\n", rows[i].key.c_str(), rows[i].fe, i + 1 < rows.size() ? "," : "");
    std::printf("  }\n}\n");
    return finish_stdout(0);
  }
  if (!closed_forms) {
    std::printf("static state of the closed loop (%s, %s; model %s has no closed-form statics to compare)\n",
                printable(sc.source).c_str(), model.discretization_brief.c_str(), model.name.c_str());
    std::printf("  %-22s %-5s %22s\n", "quantity", "unit", "FE static solve");
    for (const auto& r : rows) std::printf("  %-22s %-5s %22.15g\n", r.key.c_str(), r.unit.c_str(), r.fe);
    return finish_stdout(0);
  }
  std::printf("%s (%s, %s)\n", model.equilibrium_heading.c_str(), printable(sc.source).c_str(),
              model.discretization_brief.c_str());
  std::printf("  %-18s %-5s %22s %22s %10s\n", "quantity", "unit", model.closed_form_label.c_str(), "FE static solve",
              "rel. diff");
  for (const auto& r : rows) {
    const double rel = std::abs(r.closed_form - r.fe) / std::max(std::abs(r.closed_form), 1e-300);
    std::printf("  %-18s %-5s %22.15g %22.15g %10.1e\n", r.key.c_str(), r.unit.c_str(), r.closed_form, r.fe, rel);
  }
  return finish_stdout(0);
}

/// --frequency [rad/s]: one message for every value that is not a finite number > 0 (CLI11's
/// PositiveNumber prints its range as a 309-digit number and lets nan through).
const CLI::Validator frequency_value(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double w = std::strtod(text.c_str(), &end);
      if (end != text.c_str() && *end == '\0' && std::isfinite(w) && w > 0.0) return {};
      return "must be a finite frequency > 0 in rad/s (e.g. 3e4), got '" + printable(text, 40) + "'";
    },
    "W > 0");

}  // namespace

int main(int argc, char** argv)
{
  flexsim::catch_signals();
  CLI::App app{"flexsim " FLEXARM_VERSION_STRING
               ": force control of flexible arms (beam FE + constrained DAE + SUNDIALS IDA)"};
  app.set_version_flag("--version", "flexsim " FLEXARM_VERSION_STRING);
  app.require_subcommand(1);

  std::string config, output, format = "text";
  std::vector<std::string> sets;
  bool quiet = false;

  auto* run_cmd = app.add_subcommand("run", "simulate a scenario and write its CSV trace");
  run_cmd->add_option("config", config, "scenario YAML file")->required();
  run_cmd->add_option("-o,--output", output, "trace CSV path (default: output.file, else <config stem>.csv)");
  run_cmd->add_option("--set", sets, "override a config value: key.path=value (repeatable)");
  auto* quiet_flag = run_cmd->add_flag("-q,--quiet", quiet, "no progress line, no summary");
  run_cmd->add_option("--format", format, "the summary on stdout: text, or json (one object; keys: docs/trace.md)")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str()
      ->excludes(quiet_flag);
  run_cmd->footer("Every config key, its unit, default and range: docs/config.md. Exit codes: 0 ok, 2 bad input,\n"
                  "3 solver or write failure (rows so far kept as <name>.partial.csv), 128 + n ended by signal n\n"
                  "(130 SIGINT, 143 SIGTERM, 129 SIGHUP, ...: rows so far kept likewise), 1 internal error.");

  auto* validate_cmd = app.add_subcommand("validate", "check a config (keys, types, ranges) without running it");
  validate_cmd->add_option("config", config, "scenario YAML file")->required();
  validate_cmd->add_option("--set", sets, "override a config value: key.path=value (repeatable)");

  auto* eq_cmd = app.add_subcommand("equilibrium", "desired static state: the model's closed forms vs the FE static solve (without closed forms: the FE static state)");
  eq_cmd->add_option("config", config, "scenario YAML file")->required();
  eq_cmd->add_option("--set", sets, "override a config value: key.path=value (repeatable)");
  eq_cmd->add_option("--format", format, "text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();

  flexsim::ModesRequest modes_request;
  auto* modes_cmd = app.add_subcommand("modes", "natural frequencies and mode shapes of the arm the config describes");
  modes_cmd->add_option("config", modes_request.config, "scenario YAML file")->required();
  modes_cmd->add_option("--set", modes_request.sets, "override a config value: key.path=value (repeatable)");
  modes_cmd->add_option("--hub", modes_request.hub,
                        "locked (hub coordinates held) or free (held only where the config's drive is locked or prescribed)")
      ->check(CLI::IsMember({"locked", "free"}))
      ->capture_default_str();
  modes_cmd->add_option("--count", modes_request.count, "how many of the lowest modes")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  modes_cmd->add_flag("--exact", modes_request.exact,
                      "also the continuum arm's exact frequencies (counted by Wittrick-Williams), hubs held as the FE's");
  modes_cmd->add_option("--format", modes_request.format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  modes_cmd->add_option("--method", modes_request.method,
                        "eigensolver: auto (dense up to 1500 free coordinates), dense, or lanczos (sparse shift-invert)")
      ->check(CLI::IsMember({"auto", "dense", "lanczos"}))
      ->capture_default_str();
  auto* shapes_option =
      modes_cmd->add_option("--shapes", modes_request.shapes, "write the mode shapes to this CSV (mode,omega,x,<field>)");
  modes_cmd->add_option("--stations", modes_request.stations, "stations of --shapes along the arm (with --shapes only)")
      ->check(CLI::Range(2, 100000))
      ->needs(shapes_option)
      ->capture_default_str();
  modes_cmd->footer("The model as configured: a modal arm (discretization.modes) gives its basis' modes; "
                    "--set discretization.modes=all the full FE arm's.\nEach FE frequency carries a round-off bound "
                    "(K's condition grows like N^4): above 1e-6 a warning, above 1e-2 a refusal naming the largest "
                    "N (docs/validation.md section 11).");

  flexsim::SpectrumRequest spectrum_request;
  int spectrum_count = 0;
  auto* spectrum_cmd =
      app.add_subcommand("spectrum", "eigenvalues of the controlled FE closed loop, its spectral abscissa and damping");
  spectrum_cmd->add_option("config", spectrum_request.config, "scenario YAML file")->required();
  spectrum_cmd->add_option("--set", spectrum_request.sets, "override a config value: key.path=value (repeatable)");
  spectrum_cmd->add_option("--count", spectrum_count, "keep the n eigenvalues of smallest |im|")->check(CLI::Range(1, 1000000));
  spectrum_cmd->add_option("--format", spectrum_request.format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  auto* spectrum_exact =
      spectrum_cmd->add_flag("--exact", spectrum_request.exact,
                             "the continuum closed loop's poles (roots of its exact characteristic function, counted)");
  spectrum_cmd->add_option("--frequency", spectrum_request.frequency,
                           "with --exact: poles up to this |im| [rad/s] (default: just above the FE closed loop's "
                           "48th oscillating pole)")
      ->check(frequency_value)
      ->needs(spectrum_exact);

  flexsim::ReferenceRequest reference_request;
  std::string reference_output;
  auto* reference_cmd = app.add_subcommand(
      "reference", "exact response of the continuum closed loop (residue series over its poles), with error estimates");
  reference_cmd->add_option("config", reference_request.config, "scenario YAML file")->required();
  reference_cmd->add_option("-o,--output", reference_output, "CSV path (default: <trace stem>_reference.csv)");
  reference_cmd->add_option("--set", reference_request.sets, "override a config value: key.path=value (repeatable)");
  reference_cmd->add_option("--frequency", reference_request.frequency,
                            "poles up to this |im| [rad/s] enter the series; those above half of it estimate its error")
      ->check(frequency_value);
  reference_cmd->add_flag("-q,--quiet", reference_request.quiet, "no summary");
  reference_cmd->footer("Columns: those of flexsim run that the continuum defines, then <column>_error for each "
                        "(docs/trace.md).\nExit codes: 0 ok, 2 bad input, 3 the pole search or the series' self-check\n"
                        "failed (nothing written) or a row is not finite (rows so far kept as <name>.partial.csv),\n"
                        "128 + n ended by signal n (likewise).");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return finish_stdout(code == 0 ? 0 : 2);
  }
  // Messages echo what they were given (paths, values): escaped and cut to one line.
  auto message = [](const std::exception& e) { return printable(e.what(), 4000); };
  try {
    if (run_cmd->parsed()) {
      return run(config, run_cmd->count("--output") ? std::optional<std::string>(output) : std::nullopt, sets, quiet,
                 format);
    }
    if (validate_cmd->parsed()) return validate(config, sets);
    if (modes_cmd->parsed()) return finish_stdout(flexsim::modes(modes_request));
    if (reference_cmd->parsed()) {
      if (reference_cmd->count("--output")) reference_request.output = reference_output;
      return finish_stdout(flexsim::reference(reference_request));
    }
    if (spectrum_cmd->parsed()) {
      if (spectrum_cmd->count("--count")) spectrum_request.count = spectrum_count;
      return finish_stdout(flexsim::spectrum(spectrum_request));
    }
    return equilibrium(config, sets, format);
  } catch (const flexarm::ConfigError& e) {
    std::fprintf(stderr, "flexsim: %s\n", message(e).c_str());
    return 2;
  } catch (const flexarm::SolverError& e) {
    std::fprintf(stderr, "flexsim: solver failure at t = %.9g s: %s\n", e.time(), message(e).c_str());
    return 3;
  } catch (const flexarm::WriteError& e) {
    std::fprintf(stderr, "flexsim: %s\n", message(e).c_str());
    return 3;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "flexsim: out of memory (the run's size check did not foresee it: please report)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexsim: internal error: %s\n", message(e).c_str());
    return 1;
  }
}
