// flexsim: simulate and analyse force control of flexible arms from YAML configs.
// Exit codes: 0 success, 1 internal error, 2 bad input (config or command line),
// 3 solver failure (the rows computed so far are kept as <name>.partial.csv).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "flexarm/analysis/statics.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/trace/csv_writer.hpp"
#include "flexarm/version.hpp"

namespace {

using flexarm::config::Scenario;

const char* sensor_name(flexarm::assembly::RootMomentSensor s)
{
  return s == flexarm::assembly::RootMomentSensor::strain_gauge ? "strain_gauge" : "consistent_reaction";
}

void print_summary(const Scenario& sc, const std::string& trace_path, const flexarm::trace::RunSummary& s)
{
  std::printf("flexsim run %s: %s control, N = %d elements, root moment from %s\n", sc.source.c_str(),
              sc.controller == flexarm::config::ControllerType::pd ? "PD" : "PDS", sc.discretization.elements,
              sensor_name(sc.sensors.root_moment));
  std::printf("  contact force     final %.6f N, desired %.6f N (error %+.3e N); low-passed %.6f N\n",
              s.final_force, s.desired_force, s.final_force - s.desired_force, s.final_force_filtered);
  std::printf("  overshoot         %.2f %%\n", 100.0 * s.overshoot);
  if (s.min_force < 0.0)
    std::printf("  note              f < 0 from t = %.4g s (min %.4g N): the model's contact is bilateral, so the\n"
                "                    tip pulled the surface there; a real contact would have opened\n",
                s.first_pull_time, s.min_force);
  if (std::isnan(s.settling_time))
    std::printf("  settling time     not settled within 2 %% by t = %g s\n", s.t_end);
  else if (s.settling_time > 0.9 * s.t_end)  // a streak this short says nothing yet
    std::printf("  settling time     not settled by t = %g s (inside the 2 %% band only since %.3f s; run longer)\n",
                s.t_end, s.settling_time);
  else
    std::printf("  settling time     %.3f s (2 %% band)\n", s.settling_time);
  std::printf("  peak |phi_tip|    %.4e rad\n", s.peak_phi_tip);
  std::printf("  constraint        peak |G q|/L = %.2e, peak |G v|/L = %.2e 1/s\n", s.peak_constraint_residual,
              s.peak_velocity_residual);
  std::printf("  Lyapunov V        largest rise above its running minimum %.2e J\n", s.peak_lyapunov_increase);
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

int run(const std::string& config, const std::string& output, const std::vector<std::string>& sets, bool quiet)
{
  const Scenario sc = flexarm::config::load_scenario(config, sets);
  const std::string path = output.empty() ? sc.output_file : output;
  flexarm::trace::CsvWriter writer(path);
  Progress progress(sc.simulation.t_end, !quiet);
  try {
    const auto summary = flexarm::run_scenario(sc, [&](const flexarm::trace::TraceRow& r) {
      writer.write(r);
      progress.update(r.t);
    });
    progress.clear();
    writer.commit();
    if (!quiet) print_summary(sc, path, summary);
    return 0;
  } catch (const flexarm::SolverError& e) {
    progress.clear();
    const std::string partial = writer.keep_partial();
    std::fprintf(stderr, "flexsim: solver failure at t = %.9g s: %s\n", e.time(), e.what());
    std::fprintf(stderr, "flexsim: the rows computed before the failure are in %s\n", partial.c_str());
    return 3;
  }
}

int validate(const std::string& config, const std::vector<std::string>& sets)
{
  const Scenario sc = flexarm::config::load_scenario(config, sets);
  // Building the model checks what the types cannot (e.g. the static system is solvable).
  const auto disc = flexarm::assembly::assemble_morita(sc.arm, sc.discretization, sc.sensors);
  (void)flexarm::analysis::fe_static_solve(disc, sc.desired_force);
  std::printf("%s: valid (%s, N = %d elements, %ld generalised coordinates, t_end = %g s)\n", config.c_str(),
              sc.controller == flexarm::config::ControllerType::pd ? "PD" : "PDS", sc.discretization.elements,
              long(disc.system.n_dofs()), sc.simulation.t_end);
  return 0;
}

int equilibrium(const std::string& config, const std::vector<std::string>& sets, const std::string& format)
{
  const Scenario sc = flexarm::config::load_scenario(config, sets);
  const auto d = flexarm::analysis::desired_state(sc.arm, sc.desired_force);
  const auto disc = flexarm::assembly::assemble_morita(sc.arm, sc.discretization, sc.sensors);
  const auto fe = flexarm::analysis::fe_static_solve(disc, sc.desired_force);
  struct Row {
    const char* key;
    const char* unit;
    double closed, fe;
  };
  const std::vector<Row> rows{{"theta_d", "rad", d.theta_d, fe.theta},
                              {"root_moment_d", "N·m", d.root_moment_d, fe.root_moment_gauge},
                              {"torsion_moment_d", "N·m", d.torsion_moment_d, fe.torsion_moment},
                              {"w_tip_d", "m", d.w_tip_d, fe.w_tip},
                              {"phi_tip_d", "rad", d.phi_tip_d, fe.phi_tip},
                              {"contact_force_d", "N", d.contact_force_d, fe.contact_force}};
  if (format == "json") {
    std::printf("{\n");
    for (const auto& r : rows) std::printf("  \"%s\": %.17g,\n", r.key, r.closed);
    std::printf("  \"hub_torque_d\": %.17g,\n", d.root_moment_d);
    std::printf("  \"elements\": %d,\n  \"fe\": {\n", sc.discretization.elements);
    for (const auto& r : rows) std::printf("    \"%s\": %.17g,\n", r.key, r.fe);
    std::printf("    \"hub_torque_d\": %.17g\n  }\n}\n", fe.hub_torque);
    return 0;
  }
  std::printf("desired static state for f_d = %g N (%s, N = %d)\n", sc.desired_force, sc.source.c_str(), sc.discretization.elements);
  std::printf("  %-18s %-5s %22s %22s %10s\n", "quantity", "unit", "closed form (16)-(18)", "FE static solve",
              "rel. diff");
  auto line = [](const char* key, const char* unit, double a, double b) {
    const double rel = std::abs(a - b) / std::max(std::abs(a), 1e-300);
    std::printf("  %-18s %-5s %22.15g %22.15g %10.1e\n", key, unit, a, b, rel);
  };
  for (const auto& r : rows) line(r.key, r.unit, r.closed, r.fe);
  line("hub_torque_d", "N·m", d.root_moment_d, fe.hub_torque);
  return 0;
}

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
                  "3 solver failure (rows so far kept as <name>.partial.csv), 1 internal error.");

  auto* validate_cmd = app.add_subcommand("validate", "check a config (keys, types, ranges) without running it");
  validate_cmd->add_option("config", config, "scenario YAML file")->required();
  validate_cmd->add_option("--set", sets, "override a config value: key.path=value (repeatable)");

  auto* eq_cmd = app.add_subcommand("equilibrium", "desired static state: closed forms (16)-(18) vs FE solve");
  eq_cmd->add_option("config", config, "scenario YAML file")->required();
  eq_cmd->add_option("--set", sets, "override a config value: key.path=value (repeatable)");
  eq_cmd->add_option("--format", format, "text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (run_cmd->parsed()) return run(config, output, sets, quiet);
    if (validate_cmd->parsed()) return validate(config, sets);
    return equilibrium(config, sets, format);
  } catch (const flexarm::ConfigError& e) {
    std::fprintf(stderr, "flexsim: %s\n", e.what());
    return 2;
  } catch (const flexarm::SolverError& e) {
    std::fprintf(stderr, "flexsim: solver failure at t = %.9g s: %s\n", e.time(), e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexsim: internal error: %s\n", e.what());
    return 1;
  }
}
