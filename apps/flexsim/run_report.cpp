#include "run_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flexarm/error.hpp"

namespace flexsim {

using flexarm::printable;
using flexarm::config::Scenario;
using flexarm::models::BuiltModel;

namespace {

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

}  // namespace

void print_summary(const Scenario& sc, const BuiltModel& model, const std::string& trace_path,
                   const flexarm::trace::RunSummary& s, const std::optional<FieldShown>& field,
                   const std::optional<std::string>& events_file)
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
  const flexarm::trace::ContactSummary& c = s.contact;
  if (c.unilateral) {
    std::printf(
        "  contact           unilateral: %ld impacts (%ld captured), %ld releases, %ld closings; %s at the end\n",
        c.impacts, c.captures, c.releases, c.closes, c.open_at_end ? "open" : "closed");
    if (c.releases > 0)
      std::printf("                    first release at t = %.6g s, last at t = %.6g s\n", c.first_release,
                  c.last_release);
    if (c.impacts > 0) std::printf("                    fastest impact %.4g m/s\n", c.max_impact_velocity);
    std::printf("                    smallest force %.4g N", s.min_force);
    if (!sc.simulation.contact.surface.rigid()) std::printf(", largest penetration %.4g m", c.max_penetration);
    std::printf("\n");
  }
  if (s.min_force < 0.0 && !c.unilateral)
    std::printf("  note              f < 0 from t = %.4g s (min %.4g N): the model's contact is bilateral, so the\n"
                "                    tip pulled the surface there; a real contact would have opened\n",
                s.first_pull_time, s.min_force);
  if (target && std::isnan(s.settling_time))
    std::printf("  settling time     not settled within 2 %% by t = %g s\n", s.t_end);
  else if (target && s.settling_time > 0.9 * s.t_end)  // a streak this short says nothing yet
    std::printf("  settling time     not settled by t = %g s (inside the 2 %% band only since %.4g s; run longer)\n",
                s.t_end, s.settling_time);
  else if (target) std::printf("  settling time     %.4g s (2 %% band of the raw contact force)\n", s.settling_time);
  if (!std::isnan(s.decay_rate))
    std::printf("  error decay       rate %.3g 1/s (fit of ln|f - f_d| from 10 %% to 0.1 %% of f_d, t = %.4g-%.4g s)\n",
                s.decay_rate, s.decay_from, s.decay_to);
  for (const auto& [column, peak] : s.peaks) {
    std::string unit;
    for (const auto& col : model.columns)
      if (col.name == column) unit = col.unit;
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
      std::printf(
          "                    %s:\n                    the trace is the linear model's answer, not the arm's\n",
          neglected(s).c_str());
    }
  }
  std::printf("  constraint        peak |G q|/L = %.2e, peak |G v|/L = %.2e 1/s\n", s.peak_constraint_residual,
              s.peak_velocity_residual);
  if (s.has_lyapunov && !s.gains_proven)
    std::printf("  Lyapunov V        largest rise above its running minimum %.2e J (not watched: the gains are\n"
                "                    outside the Lyapunov proof's conditions)\n",
                s.peak_lyapunov_increase);
  else if (s.has_lyapunov && c.unilateral)
    std::printf("  Lyapunov V        largest rise above its running minimum %.2e J (not watched: its identity\n"
                "                    dV/dt = -K_d theta_dot^2 is the closed contact's)\n",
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
  if (s.sampling.period > 0.0)
    std::printf("  sampled           every %g s, its commands %g s later: %ld samples\n", s.sampling.period,
                s.sampling.delay, s.sampling.samples);
  std::printf("  method            %s (%s)\n", s.method.c_str(), s.method_reason.c_str());
  if (s.method == "exact")
    std::printf("  solver            exact propagation of the LTI closed loop (no time-stepping error)\n");
  else
    std::printf("  solver            %ld steps, %ld residuals, %ld Jacobians, %ld error-test failures\n", s.stats.steps,
                s.stats.residual_evaluations, s.stats.jacobian_evaluations, s.stats.error_test_failures);
  std::printf("  wall time         %.3f s\n", s.wall_seconds);
  std::printf("  trace             %s (%ld rows to t = %g s)\n", trace_path.c_str(), s.rows, s.t_end);
  if (field)
    std::printf("  field             %s (%zu stations, every %ld trace rows)\n", field->file.c_str(), field->stations,
                field->stride);
  if (events_file) std::printf("  events            %s\n", events_file->c_str());
}

Json summary_json(const Scenario& sc, const BuiltModel& model, const std::string& trace_path,
                  const flexarm::trace::RunSummary& s, const std::optional<FieldShown>& field,
                  const std::optional<std::string>& events_file)
{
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
  j["controller"] = s.controller.empty() ? model.controller->name() : s.controller;
  j["discretization"] = model.discretization;
  j["notes"] = model.notes;
  j["method"] = s.method;
  j["method_reason"] = s.method_reason;
  j["sampling"] =
      s.sampling.period > 0.0
          ? Json{{"sample_period", s.sampling.period}, {"delay", s.sampling.delay}, {"samples", s.sampling.samples}}
          : Json(nullptr);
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
  j["peak_lyapunov_increase"] = s.has_lyapunov ? number("peak_lyapunov_increase", s.peak_lyapunov_increase)
                                               : Json(nullptr);
  j["lyapunov_watched"] = s.lyapunov_watched;
  j["gains_proven"] = s.own_law ? Json(nullptr) : Json(s.gains_proven);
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
  if (s.method == "exact") j["solver"] = nullptr;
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
  const flexarm::trace::ContactSummary& c = s.contact;
  if (c.unilateral)
    j["contact"] = {{"type", "unilateral"},
                    {"impacts", c.impacts},
                    {"captures", c.captures},
                    {"releases", c.releases},
                    {"closes", c.closes},
                    {"first_release", number("contact.first_release", c.first_release)},
                    {"last_release", number("contact.last_release", c.last_release)},
                    {"max_impact_velocity", number("contact.max_impact_velocity", c.max_impact_velocity)},
                    {"min_force", number("contact.min_force", s.min_force)},
                    {"max_penetration", sc.simulation.contact.surface.rigid()
                                            ? Json(nullptr)
                                            : number("contact.max_penetration", c.max_penetration)},
                    {"open_at_end", c.open_at_end},
                    {"events_file", events_file ? Json(*events_file) : Json(nullptr)}};
  else j["contact"] = {{"type", "bilateral"}};
  j["overflowed"] = overflowed;
  return j;
}


void warn_if_out_of_range(const flexarm::trace::RunSummary& s)
{
  const std::vector<std::string> exceeded = range_exceeded(s);
  if (exceeded.empty()) return;
  std::string list;
  for (const auto& e : exceeded) list += (list.empty() ? "" : "; ") + e;
  std::fprintf(stderr,
               "flexsim: warning: the run left the linear model's range (limit %g rad): %s; %s: the trace "
               "is the linear model's answer, not the arm's (docs/theory.md §13)\n",
               flexarm::trace::linear_range_limit, list.c_str(), neglected(s).c_str());
}

}  // namespace flexsim
