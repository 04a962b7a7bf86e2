// flexsim equilibrium: the desired static state, the model's closed forms against the FE
// static solve (a model without closed forms: the FE static state alone).
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../verb.hpp"
#include "../verb_results.hpp"

#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/simulation_options.hpp"

namespace flexsim {

namespace {

using flexarm::printable;
using flexarm::config::Scenario;
using flexarm::models::BuiltModel;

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

/// The verb; with `result`, the JSON object goes there instead of stdout.
int equilibrium(const ConfigInput& input, const std::string& format, Json* result)
{
  const std::string& config = input.config;
  const Scenario sc = load_config(input);
  const BuiltModel model = sc.spec->build();
  const bool closed_forms = !model.equilibrium.empty();
  const std::vector<flexarm::models::EquilibriumRow> rows = closed_forms ? model.equilibrium
                                                                         : fe_static_state(sc, model);
  // JSON has no NaN or infinity, and a non-finite static state answers nothing: the
  // closed forms and the FE solve are functions of the input, so it is out of range.
  for (const auto& r : rows)
    for (const double v : {closed_forms ? r.closed_form : 0.0, r.fe})
      if (!std::isfinite(v))
        throw flexarm::ConfigError(printable(config) + ": the static state is not finite (" + r.key + " = " +
                                   std::to_string(v) + "): an input is out of the range where it can be computed " +
                                   "(e.g. contact.desired_force)");
  if (format == "json") {
    Json j;
    if (closed_forms)
      for (const auto& r : rows) j[r.key] = r.closed_form;
    for (const auto& [key, value] : model.equilibrium_counts) j[key] = value;
    Json fe = Json::object();
    for (const auto& r : rows) fe[r.key] = r.fe;
    j["fe"] = fe;
    return emit(j, result);
  }
  if (!closed_forms) {
    std::printf("static state of the closed loop (%s, %s; model %s has no closed-form statics to compare)\n",
                printable(sc.source).c_str(), model.discretization_brief.c_str(), model.name.c_str());
    std::printf("  %-22s %-5s %22s\n", "quantity", "unit", "FE static solve");
    for (const auto& r : rows) std::printf("  %-22s %-5s %22.15g\n", r.key.c_str(), r.unit.c_str(), r.fe);
    return 0;
  }
  std::printf("%s (%s, %s)\n", model.equilibrium_heading.c_str(), printable(sc.source).c_str(),
              model.discretization_brief.c_str());
  std::printf("  %-18s %-5s %22s %22s %10s\n", "quantity", "unit", model.closed_form_label.c_str(), "FE static solve",
              "rel. diff");
  for (const auto& r : rows) {
    const double rel = std::abs(r.closed_form - r.fe) / std::max(std::abs(r.closed_form), 1e-300);
    std::printf("  %-18s %-5s %22.15g %22.15g %10.1e\n", r.key.c_str(), r.unit.c_str(), r.closed_form, r.fe, rel);
  }
  return 0;
}

}  // namespace

Json equilibrium_result(const ConfigInput& input)
{
  Json j;
  (void)equilibrium(input, "json", &j);
  return j;
}

Verb add_equilibrium(CLI::App& app)
{
  auto input = std::make_shared<ConfigInput>();
  auto format = std::make_shared<std::string>("text");
  CLI::App* cmd = app.add_subcommand("equilibrium", "desired static state: the model's closed forms vs the FE static "
                                                    "solve (without closed forms: the FE static state)");
  add_config_options(*cmd, *input);
  add_format_option(*cmd, *format);
  return {cmd, [input, format] { return equilibrium(*input, *format, nullptr); }};
}

}  // namespace flexsim
