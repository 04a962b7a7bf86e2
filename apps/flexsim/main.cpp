// flexsim: simulate and analyse force control of flexible arms from YAML configs.
// Exit codes: 0 success, 1 internal error, 2 bad input (config or command line),
// 3 solver or write failure (the rows computed so far are kept as <name>.partial.csv),
// 130/143 interrupted by SIGINT/SIGTERM (the rows so far kept likewise).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "analysis_verbs.hpp"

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

// SIGINT/SIGTERM set this flag (all a handler may safely do besides write, unlink and raise);
// the run stops at its next row. A second signal ends the process at once: it removes the
// temporary trace (named here once it exists) and dies of the signal.
volatile std::sig_atomic_t caught_signal = 0;
char temporary_trace[4096] = "";
char temporary_field[4096] = "";

extern "C" void on_signal(int signal)
{
  if (caught_signal == 0) {
    caught_signal = signal;
    static const char note[] = "\nflexsim: stopping at the next output row (send the signal again to stop at once)\n";
    (void)!::write(STDERR_FILENO, note, sizeof note - 1);
    return;
  }
  if (temporary_trace[0] != '\0') ::unlink(temporary_trace);
  if (temporary_field[0] != '\0') ::unlink(temporary_field);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

/// Thrown from the row sink when a signal has arrived; unwinds the run.
struct Interruption {
  int signal;
};

/// A signal ignored when flexsim started (a background job of a script ignores SIGINT)
/// stays ignored.
void catch_signals()
{
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int signal : {SIGINT, SIGTERM}) {
    struct sigaction before {};
    if (sigaction(signal, nullptr, &before) == 0 && before.sa_handler == SIG_IGN) continue;
    sigaction(signal, &action, nullptr);
  }
}

const char* signal_name(int signal) { return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal"; }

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

void print_summary(const Scenario& sc, const BuiltModel& model, const std::string& trace_path,
                   const flexarm::trace::RunSummary& s)
{
  const bool target = !std::isnan(s.desired_force);  // a run without control has none
  std::printf("flexsim run %s: %s%s, %s%s%s\n", sc.source.c_str(), target ? model.controller->name().c_str() : "no",
              " control", model.discretization.c_str(), model.notes.empty() ? "" : ", ", model.notes.c_str());
  if (target)
    std::printf("  contact force     final %.6f N, desired %.6f N (error %+.3e N); low-passed %.6f N\n",
                s.final_force, s.desired_force, s.final_force - s.desired_force, s.final_force_filtered);
  else
    std::printf("  contact force     final %.6f N, range %.6g to %.6g N; low-passed %.6f N\n", s.final_force,
                s.min_force, s.max_force, s.final_force_filtered);
  if (target) std::printf("  overshoot         %.2f %%\n", 100.0 * s.overshoot);
  if (s.min_force < 0.0)
    std::printf("  note              f < 0 from t = %.4g s (min %.4g N): the model's contact is bilateral, so the\n"
                "                    tip pulled the surface there; a real contact would have opened\n",
                s.first_pull_time, s.min_force);
  if (target && std::isnan(s.settling_time))
    std::printf("  settling time     not settled within 2 %% by t = %g s\n", s.t_end);
  else if (target && s.settling_time > 0.9 * s.t_end)  // a streak this short says nothing yet
    std::printf("  settling time     not settled by t = %g s (inside the 2 %% band only since %.3f s; run longer)\n",
                s.t_end, s.settling_time);
  else if (target)
    std::printf("  settling time     %.3f s (2 %% band)\n", s.settling_time);
  if (!std::isnan(s.decay_rate))
    std::printf("  error decay       rate %.3g 1/s (fit of ln|f - f_d| from 10 %% to 0.1 %% of f_d, t = %.3f-%.3f s)\n",
                s.decay_rate, s.decay_from, s.decay_to);
  for (const auto& [column, peak] : s.peaks) {
    std::string unit;
    for (const auto& c : model.columns)
      if (c.name == column) unit = c.unit;
    std::printf("  peak |%s|%*s%.4e %s\n", column.c_str(), std::max(1, 11 - int(column.size())), "", peak,
                unit.c_str());
  }
  std::printf("  constraint        peak |G q|/L = %.2e, peak |G v|/L = %.2e 1/s\n", s.peak_constraint_residual,
              s.peak_velocity_residual);
  if (s.has_lyapunov)
    std::printf("  Lyapunov V        largest rise above its running minimum %.2e J\n", s.peak_lyapunov_increase);
  std::printf("  method            %s (%s)\n", s.method.c_str(), s.method_reason.c_str());
  if (s.method == "exact")
    std::printf("  solver            exact propagation of the LTI closed loop (no time-stepping error)\n");
  else
    std::printf("  solver            %ld steps, %ld residuals, %ld Jacobians, %ld error-test failures\n",
                s.stats.steps, s.stats.residual_evaluations, s.stats.jacobian_evaluations,
                s.stats.error_test_failures);
  std::printf("  wall time         %.3f s\n", s.wall_seconds);
  std::printf("  trace             %s (%ld rows to t = %g s)\n", trace_path.c_str(), s.rows, s.t_end);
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

/// Where a run's trace goes, and where that name came from (for messages).
flexarm::trace::OutputTarget output_target(const Scenario& sc, const std::string& config,
                                           const std::optional<std::string>& output)
{
  if (output) return flexarm::trace::check_output(*output, {config}, "-o");
  return flexarm::trace::check_output(sc.output_file, {config}, sc.output_location);
}

/// Where the field output goes (output.field.file, or "<trace stem>_field.csv" beside the
/// trace), checked like the trace and refused when it would be the trace or its partial.
std::optional<flexarm::trace::OutputTarget> field_target(const Scenario& sc, const std::string& config,
                                                         const flexarm::trace::OutputTarget& trace)
{
  if (!sc.field.enabled) return std::nullopt;
  std::string path = sc.field.file;
  if (path.empty()) {
    std::filesystem::path p(trace.path);
    p.replace_filename(p.stem().string() + "_field.csv");
    path = p.string();
  }
  flexarm::trace::OutputTarget f = flexarm::trace::check_output(path, {config}, sc.field.file_location);
  for (const std::string& taken : {trace.target, trace.partial})
    for (const std::string& mine : {f.target, f.partial})
      if (std::filesystem::weakly_canonical(taken) == std::filesystem::weakly_canonical(mine))
        throw flexarm::ConfigError(sc.field.file_location + ": the field file " + printable(path) +
                                   " would be the trace's (or its partial's) own file; give it another name");
  return f;
}

/// The temporary file's name where a second signal's handler can unlink it.
void remember_temporary(char* slot, std::size_t size, const std::string& name)
{
  if (name.size() >= size) return;
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, &old);
  std::memcpy(slot, name.c_str(), name.size() + 1);
  sigprocmask(SIG_SETMASK, &old, nullptr);
}

int run(const std::string& config, const std::optional<std::string>& output, const std::vector<std::string>& sets,
        bool quiet)
{
  catch_signals();
  const Scenario sc = flexarm::config::load_scenario(config, sets);
  // Before any work: the trace must not replace the config, a directory or a device.
  const flexarm::trace::OutputTarget target = output_target(sc, config, output);
  const std::optional<flexarm::trace::OutputTarget> field_out = field_target(sc, config, target);
  const BuiltModel model = sc.spec->build();
  check_method(sc, model);
  (void)flexarm::check_resources(model, sc.simulation);
  flexarm::FieldSink field;
  if (field_out) {
    field.stations = flexarm::field_stations(model, sc.field.station_count, sc.field.stations, sc.field.stations_location);
    field.stride = sc.field.stride;
  }
  if (caught_signal) {
    std::fprintf(stderr, "flexsim: interrupted by %s before the run started; nothing was written\n",
                 signal_name(caught_signal));
    return 128 + caught_signal;
  }
  flexarm::trace::CsvWriter writer(target, flexarm::trace::header(model.columns));
  remember_temporary(temporary_trace, sizeof temporary_trace, writer.temporary());
  std::unique_ptr<flexarm::trace::CsvWriter> field_writer;
  if (field_out) {
    std::vector<std::string> columns{"t", "x"};
    for (const auto& q : model.field_quantities) columns.push_back(q.name);
    field_writer = std::make_unique<flexarm::trace::CsvWriter>(*field_out, columns);
    remember_temporary(temporary_field, sizeof temporary_field, field_writer->temporary());
    field.sink = [&](const std::vector<double>& row) { field_writer->write(row); };
  }
  const std::string shown = printable(target.path);
  Progress progress(sc.simulation.t_end, !quiet);
  double t_last = 0.0;
  auto keep = [&](const char* what, bool to_t_last) {
    progress.clear();
    const std::string partial = printable(writer.keep_partial());
    temporary_trace[0] = '\0';
    char to[64] = "";
    if (to_t_last) std::snprintf(to, sizeof to, " (to t = %.9g s)", t_last);
    std::fprintf(stderr, "flexsim: the %ld complete rows %s%s are in %s; %s was not written (a file of that "
                 "name is left as it was)\n", writer.rows_on_disk(), what, to, partial.c_str(), shown.c_str());
    if (field_writer) {
      const std::string field_partial = printable(field_writer->keep_partial());
      temporary_field[0] = '\0';
      std::fprintf(stderr, "flexsim: the field rows so far are in %s; %s was not written\n", field_partial.c_str(),
                   printable(field_out->path).c_str());
    }
  };
  flexarm::trace::RunSummary summary;
  try {
    summary = flexarm::run_model(
        model, sc.simulation,
        [&](const std::vector<double>& row) {
          writer.write(row);
          t_last = row[0];
          if (caught_signal) throw Interruption{int(caught_signal)};
          progress.update(row[0]);
        },
        field);
    progress.clear();
    if (field_writer) {
      field_writer->commit();
      temporary_field[0] = '\0';
    }
    writer.commit();
    temporary_trace[0] = '\0';
  } catch (const flexarm::SolverError& e) {
    progress.clear();
    std::fprintf(stderr, "flexsim: solver failure at t = %.9g s: %s\n", e.time(), printable(e.what(), 4000).c_str());
    keep("computed before the failure", true);
    return 3;
  } catch (const flexarm::WriteError& e) {
    progress.clear();
    std::fprintf(stderr, "flexsim: %s\n", printable(e.what(), 4000).c_str());
    keep("written before the failure", false);
    return 3;
  } catch (const Interruption& i) {
    progress.clear();
    std::fprintf(stderr, "flexsim: interrupted by %s at t = %.9g s; the run stopped\n", signal_name(i.signal), t_last);
    keep("computed so far", true);
    return 128 + i.signal;
  }
  if (!quiet) {
    print_summary(sc, model, shown, summary);
    if (field_writer)
      std::printf("  field             %s (%zu stations, every %ld trace rows)\n", printable(field_out->path).c_str(),
                  field.stations.size(), field.stride);
  }
  const int code = finish_stdout(0);
  if (code != 0) std::fprintf(stderr, "flexsim: the trace %s is complete; only the summary is lost\n", shown.c_str());
  return code;
}

int validate(const std::string& config, const std::vector<std::string>& sets)
{
  const Scenario sc = flexarm::config::load_scenario(config, sets);
  // What run would refuse: an output name that would destroy a file, a run too large.
  (void)field_target(sc, config, output_target(sc, config, std::nullopt));
  // Building the model checks what the types cannot (e.g. the static system is solvable).
  const BuiltModel model = sc.spec->build();
  if (sc.field.enabled)
    (void)flexarm::field_stations(model, sc.field.station_count, sc.field.stations, sc.field.stations_location);
  check_method(sc, model);
  const flexarm::RunEstimate e = flexarm::check_resources(model, sc.simulation);
  std::printf("%s: valid (%s, %s, %ld generalised coordinates, t_end = %g s)\n", printable(config).c_str(),
              model.controller->name().c_str(), model.discretization.c_str(), long(model.system.n_dofs()),
              sc.simulation.t_end);
  std::printf("  run: %s, %ld rows (about %.3g MB of CSV; output.max_rows = %ld), about %.3g MB of memory "
              "(this machine allows %.3g MB)\n",
              flexarm::method_name(e.method), e.rows, e.trace_bytes * 1e-6, sc.max_rows, e.memory_bytes * 1e-6,
              e.memory_limit * 1e-6);
  return finish_stdout(0);
}

int equilibrium(const std::string& config, const std::vector<std::string>& sets, const std::string& format)
{
  const Scenario sc = flexarm::config::load_scenario(config, sets);
  const BuiltModel model = sc.spec->build();
  if (model.equilibrium.empty())
    throw flexarm::ConfigError(config + ": model " + model.name + " has no closed-form statics to compare");
  const auto& rows = model.equilibrium;
  // JSON has no NaN or infinity, and a non-finite static state answers nothing: the
  // closed forms and the FE solve are functions of the input, so it is out of range.
  for (const auto& r : rows)
    for (const double v : {r.closed_form, r.fe})
      if (!std::isfinite(v))
        throw flexarm::ConfigError(printable(config) + ": the static state is not finite (" + r.key + " = " +
                                   std::to_string(v) + "): an input is out of the range where it can be computed " +
                                   "(e.g. contact.desired_force)");
  if (format == "json") {
    std::printf("{\n");
    for (const auto& r : rows) std::printf("  \"%s\": %.17g,\n", r.key.c_str(), r.closed_form);
    for (const auto& [key, value] : model.equilibrium_counts) std::printf("  \"%s\": %ld,\n", key.c_str(), value);
    std::printf("  \"fe\": {\n");
    for (std::size_t i = 0; i < rows.size(); ++i)
      std::printf("    \"%s\": %.17g%s\n", rows[i].key.c_str(), rows[i].fe, i + 1 < rows.size() ? "," : "");
    std::printf("  }\n}\n");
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
  run_cmd->add_flag("-q,--quiet", quiet, "no progress line, no summary");
  run_cmd->footer("Every config key, its unit, default and range: docs/config.md. Exit codes: 0 ok, 2 bad input,\n"
                  "3 solver or write failure (rows so far kept as <name>.partial.csv), 130/143 interrupted by\n"
                  "SIGINT/SIGTERM (rows so far kept likewise), 1 internal error.");

  auto* validate_cmd = app.add_subcommand("validate", "check a config (keys, types, ranges) without running it");
  validate_cmd->add_option("config", config, "scenario YAML file")->required();
  validate_cmd->add_option("--set", sets, "override a config value: key.path=value (repeatable)");

  auto* eq_cmd = app.add_subcommand("equilibrium", "desired static state: the model's closed forms vs the FE static solve");
  eq_cmd->add_option("config", config, "scenario YAML file")->required();
  eq_cmd->add_option("--set", sets, "override a config value: key.path=value (repeatable)");
  eq_cmd->add_option("--format", format, "text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();

  flexsim::ModesRequest modes_request;
  auto* modes_cmd = app.add_subcommand("modes", "natural frequencies and mode shapes of the arm the config describes");
  modes_cmd->add_option("config", modes_request.config, "scenario YAML file")->required();
  modes_cmd->add_option("--set", modes_request.sets, "override a config value: key.path=value (repeatable)");
  modes_cmd->add_option("--hub", modes_request.hub, "locked (hub coordinates held) or free")
      ->check(CLI::IsMember({"locked", "free"}))
      ->capture_default_str();
  modes_cmd->add_option("--count", modes_request.count, "how many of the lowest modes")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  modes_cmd->add_flag("--exact", modes_request.exact,
                      "also the continuum arm's exact frequencies (counted by Wittrick-Williams), hubs as --hub");
  modes_cmd->add_option("--format", modes_request.format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  modes_cmd->add_option("--method", modes_request.method,
                        "eigensolver: auto (dense up to 1500 free coordinates), dense, or lanczos (sparse shift-invert)")
      ->check(CLI::IsMember({"auto", "dense", "lanczos"}))
      ->capture_default_str();
  modes_cmd->add_option("--shapes", modes_request.shapes, "write the mode shapes to this CSV (mode,omega,x,<field>)");
  modes_cmd->add_option("--stations", modes_request.stations, "stations of --shapes along the arm")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  modes_cmd->footer("The model as configured: a modal arm (discretization.modes) gives its basis' modes; "
                    "--set discretization.modes=all the full FE arm's.");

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
                        "(docs/trace.md).\nExit codes: 0 ok, 2 bad input, 3 the pole search failed or the series failed its self-check "
                        "(nothing written).");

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
      return run(config, run_cmd->count("--output") ? std::optional<std::string>(output) : std::nullopt, sets, quiet);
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
