// flexsim run: simulate a scenario and write its CSV trace, a sidecar saying what produced
// it, and a summary.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "../output_file.hpp"
#include "../run_checks.hpp"
#include "../run_report.hpp"
#include "../sidecar.hpp"
#include "../signals.hpp"
#include "../verb.hpp"

#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/simulate.hpp"
#include "flexarm/trace/csv_writer.hpp"

namespace flexsim {

namespace {

using flexarm::printable;
using flexarm::config::Scenario;
using flexarm::models::BuiltModel;

struct RunRequest {
  ConfigInput input;
  std::optional<std::string> output;
  bool quiet = false;
  std::string format = "text";
};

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

/// The trace's sidecar (and the field file's, which names the trace it goes with).
void write_sidecars(const RunRequest& r, const Scenario& sc, const BuiltModel& model,
                    const flexarm::trace::RunSummary& summary, const Json& summary_object,
                    const flexarm::trace::OutputTarget& trace,
                    const std::optional<flexarm::trace::OutputTarget>& trace_sidecar,
                    const std::optional<flexarm::trace::OutputTarget>& field,
                    const std::optional<flexarm::trace::OutputTarget>& field_sidecar)
{
  Json common = provenance("run", r.input, sc);
  common["method"] = summary.method;
  if (trace_sidecar) {
    Json j = common;
    std::vector<std::string> names{"t"}, units{"s"};
    for (const auto& c : model.columns) {
      names.push_back(c.name);
      units.push_back(c.unit);
    }
    j["columns"] = column_list(names, units);
    j["summary"] = summary_object;
    write_sidecar(*trace_sidecar, trace.path, j);
  }
  if (field_sidecar) {
    Json j = common;
    std::vector<std::string> names{"t", "x"}, units{"s", "m"};
    for (const auto& q : model.field_quantities) {
      names.push_back(q.name);
      units.push_back(q.unit);
    }
    j["columns"] = column_list(names, units);
    j["trace"] = trace.path;
    write_sidecar(*field_sidecar, field->path, j);
  }
}

int run(const RunRequest& r)
{
  const std::string& config = r.input.config;
  const Scenario sc = load_config(r.input);
  // Before any work: the trace must not replace the config, a directory or a device.
  const flexarm::trace::OutputTarget target = output_target(sc, config, r.output);
  const std::optional<flexarm::trace::OutputTarget> field_out = field_target(sc, config, target);
  const std::optional<flexarm::trace::OutputTarget> trace_sidecar = sidecar_target(target, {config});
  std::optional<flexarm::trace::OutputTarget> field_sidecar;
  if (field_out) field_sidecar = sidecar_target(*field_out, {config});
  const BuiltModel model = build_for_run(sc);
  flexarm::FieldSink field;
  if (field_out) {
    field.stations =
        flexarm::field_stations(model, sc.field.station_count, sc.field.stations, sc.field.stations_location);
    field.stride = sc.field.stride;
  }
  const std::optional<flexarm::trace::OutputTarget> events_out = events_target(sc, config, target, field_out);
  OutputFile trace(target, flexarm::trace::header(model.columns));
  std::unique_ptr<OutputFile> field_file, events_file;
  std::vector<OutputFile*> outputs{&trace};
  if (events_out) {
    events_file = std::make_unique<OutputFile>(*events_out,
                                               std::vector<std::string>{"t", "event", "normal_velocity_before",
                                                                        "normal_velocity_after", "impulse", "contact"});
    outputs.push_back(events_file.get());
  }
  if (field_out) {
    std::vector<std::string> columns{"t", "x"};
    for (const auto& q : model.field_quantities) columns.push_back(q.name);
    field_file = std::make_unique<OutputFile>(*field_out, columns);
    field.sink = [&](const std::vector<double>& row) { field_file->write(row); };
    outputs.push_back(field_file.get());
  }
  // A progress line would land in a trace streamed to the terminal.
  const bool show_progress = !r.quiet && !trace.streamed() && !(field_file && field_file->streamed());
  double t_last = 0.0;
  flexarm::trace::RunSummary summary;
  const int code = write_guarded(
      outputs,
      [&] {
        Progress progress(sc.simulation.t_end, show_progress);
        summary = flexarm::run_model(
            model, sc.simulation,
            [&](const std::vector<double>& row) {
              t_last = row[0];
              trace.write(row);
              stop_if_asked();
              progress.update(row[0]);
            },
            field,
            [&](const flexarm::dae::ContactEvent& e) {
              if (!events_file) return;
              const double closed = e.mode_after == flexarm::dae::ContactMode::closed ? 1.0 : 0.0;
              events_file->write({e.t, 0.0, e.velocity_before, e.velocity_after, e.impulse, closed}, 1,
                                 flexarm::dae::event_name(e.kind));
            });
        progress.clear();
        if (events_file) events_file->commit();
        if (field_file) field_file->commit();
        trace.commit();
      },
      [&] {
        char at[64];
        std::snprintf(at, sizeof at, "t = %.9g s", t_last);
        return std::string(at);
      });
  if (code != 0) return code;
  warn_if_out_of_range(summary);
  std::optional<FieldShown> field_shown;
  if (field_file) field_shown = FieldShown{field_out->path, field.stations.size(), field.stride};
  const std::optional<std::string> events_shown = events_out ? std::optional<std::string>(events_out->path)
                                                             : std::nullopt;
  const Json summary_object = summary_json(sc, model, target.path, summary, field_shown, events_shown);
  write_sidecars(r, sc, model, summary, summary_object, target, trace_sidecar, field_out, field_sidecar);
  if (r.format == "json") {
    print_json(summary_object);
  } else if (!r.quiet) {
    if (field_shown) field_shown->file = printable(field_shown->file);
    print_summary(sc, model, printable(target.path), summary, field_shown,
                  events_shown ? std::optional<std::string>(printable(*events_shown)) : std::nullopt);
  }
  const int stdout_code = finish_stdout(0);
  if (stdout_code != 0)
    std::fprintf(stderr, "flexsim: the trace %s is complete; only the summary is lost\n",
                 printable(target.path).c_str());
  return stdout_code;
}

}  // namespace

Verb add_run(CLI::App& app)
{
  auto r = std::make_shared<RunRequest>();
  auto output = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("run", "simulate a scenario and write its CSV trace");
  add_config_options(*cmd, r->input);
  CLI::Option* output_option =
      cmd->add_option("-o,--output", *output, "trace CSV path (default: output.file, else <config stem>.csv)");
  CLI::Option* quiet = cmd->add_flag("-q,--quiet", r->quiet, "no progress line, no summary");
  add_format_option(*cmd, r->format, "the summary on stdout: text, or json (one object; keys: docs/trace.md)")
      ->excludes(quiet);
  cmd->footer("Every config key, its unit, default and range: docs/config.md. Beside the trace, <trace>.json says\n"
              "what produced it (version, config, --set, method, units, summary). Exit codes: 0 ok, 2 bad input,\n"
              "3 solver or write failure (rows so far kept as <name>.partial.csv), 128 + n ended by signal n\n"
              "(130 SIGINT, 143 SIGTERM, 129 SIGHUP, ...: rows so far kept likewise), 1 internal error.");
  return {cmd, [r, output, output_option] {
            if (output_option->count()) r->output = *output;
            return run(*r);
          }};
}

}  // namespace flexsim
