#include "task_result.hpp"

#include <chrono>
#include <cmath>
#include <new>

#include "../run_checks.hpp"
#include "../run_report.hpp"
#include "../verb_results.hpp"

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"

namespace flexsim::sweep {

namespace {

/// The metrics a time run gives.
const std::vector<std::string> time_metrics{"final_contact_force", "force_error", "overshoot", "settling_time",
                                            "peak_torque"};

std::optional<double> number(const Json& j, const char* key)
{
  if (!j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

/// The hub torque's column in a row (t first): Morita's `tau`, the arm's `tau_m`; 0: none.
std::size_t torque_column(const flexarm::models::BuiltModel& model)
{
  for (std::size_t j = 0; j < model.columns.size(); ++j)
    if (model.columns[j].name == "tau" || model.columns[j].name == "tau_m") return j + 1;
  return 0;
}

}  // namespace

std::string csv_field(const std::string& text)
{
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

TaskResult run_task(const Sweep& sweep, const Task& task)
{
  const auto start = std::chrono::steady_clock::now();
  TaskResult r;
  std::vector<std::string> measured;  // the metrics but exit, in the table's order
  for (const auto& m : sweep.metrics)
    if (m != "exit") measured.push_back(m);
  r.values.assign(measured.size(), std::nullopt);
  const auto put = [&](const std::string& metric, std::optional<double> v) {
    for (std::size_t i = 0; i < measured.size(); ++i)
      if (measured[i] == metric) r.values[i] = v;
  };
  const ConfigInput input{sweep.base, task.sets};
  try {
    bool time_run = false;
    for (const auto& m : time_metrics) time_run = time_run || sweep.wants(m);
    if (time_run) {
      const flexarm::config::Scenario sc = flexarm::config::load_scenario(sweep.base, task.sets);
      const flexarm::models::BuiltModel model = build_for_run(sc);
      const std::size_t torque = torque_column(model);
      double peak = torque ? 0.0 : std::nan("");
      const flexarm::trace::RunSummary s = flexarm::run_model(model, sc.simulation,
                                                              [&](const std::vector<double>& row) {
                                                                if (torque)
                                                                  peak = std::max(peak, std::abs(row[torque]));
                                                              },
                                                              flexarm::FieldSink{}, {});
      const Json j = summary_json(sc, model, "", s, std::nullopt);
      put("final_contact_force", number(j, "final_force"));
      put("force_error", number(j, "force_error"));
      put("overshoot", number(j, "overshoot"));
      put("settling_time", number(j, "settling_time"));
      put("peak_torque", std::isfinite(peak) ? std::optional<double>(peak) : std::nullopt);
    }
    if (sweep.wants("spectral_abscissa")) {
      const Json j = spectrum_result(SpectrumRequest{input, std::nullopt, "json", false, 0.0, ""});
      // A sampled loop's: the equivalent s = ln|z|/T of its largest multiplier.
      const std::optional<double> largest = number(j, "largest_multiplier"), period = number(j, "sample_period");
      put("spectral_abscissa", j.contains("spectral_abscissa") ? number(j, "spectral_abscissa")
                               : largest && period             ? std::optional<double>(std::log(*largest) / *period)
                                                               : std::nullopt);
    }
    if (sweep.wants("largest_stable_sample_period")) {
      const Json j = spectrum_result(SpectrumRequest{input, std::nullopt, "json", false, 0.0, sweep.sample_periods});
      put("largest_stable_sample_period", number(j, "largest_stable_sample_period"));
    }
  } catch (const flexarm::ConfigError& e) {
    r.exit = 2;
    r.message = e.what();
  } catch (const flexarm::SolverError& e) {
    r.exit = 3;
    r.message = "solver failure at t = " + flexarm::formatted("%.9g", e.time()) + " s: " + e.what();
  } catch (const flexarm::WriteError& e) {
    r.exit = 3;
    r.message = e.what();
  } catch (const std::bad_alloc&) {
    r.exit = 1;
    r.message = "out of memory";
  } catch (const std::exception& e) {
    r.exit = 1;
    r.message = std::string("internal error: ") + e.what();
  }
  r.message = flexarm::printable(r.message, 4000);  // one line
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string table_header(const Sweep& sweep)
{
  std::string h = "id";
  for (const auto& k : sweep.keys) h += "," + csv_field(k);
  for (const auto& m : sweep.metrics) h += "," + m;
  return h + ",message";
}

std::string table_row(const Sweep& sweep, const Task& task, const TaskResult& result)
{
  std::string row = std::to_string(task.id);
  for (const auto& v : task.values) row += "," + csv_field(v);
  std::size_t i = 0;
  for (const auto& m : sweep.metrics) {
    if (m == "exit") {
      row += "," + std::to_string(result.exit);
      continue;
    }
    const std::optional<double>& v = result.values[i++];
    row += "," + (v ? shortest(*v) : std::string());
  }
  return row + "," + csv_field(result.message);
}

}  // namespace flexsim::sweep
