// flexsim validate: check a config (keys, types, ranges, what run would refuse) without running it.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "../run_checks.hpp"
#include "../sidecar.hpp"
#include "../verb.hpp"
#include "../verb_results.hpp"

#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/simulate.hpp"

namespace flexsim {

namespace {

using flexarm::printable;
using flexarm::config::Scenario;
using flexarm::models::BuiltModel;

/// What run would refuse but where its outputs go, checked; the model built and what its run
/// will take.
struct CheckedRun {
  BuiltModel model;
  flexarm::RunEstimate estimate;
  std::string drift_note;  ///< check_exact_drift's
};

CheckedRun check_run(const Scenario& sc)
{
  if (sc.size) (void)flexarm::check_resources(*sc.size, sc.simulation);
  // Building the model checks what the types cannot (e.g. the static system is solvable).
  CheckedRun c{sc.spec->build(), {}, {}};
  if (sc.field.enabled)
    (void)flexarm::field_stations(c.model, sc.field.station_count, sc.field.stations, sc.field.stations_location);
  check_method(sc, c.model);
  c.estimate = flexarm::check_resources(c.model, sc.simulation);
  c.drift_note = check_exact_drift(sc, c.model, c.estimate);
  return c;
}

int validate(const ConfigInput& input)
{
  const std::string& config = input.config;
  const Scenario sc = load_config(input);
  // What run would refuse: an output name that would destroy a file, a run too large.
  const flexarm::trace::OutputTarget trace = output_target(sc, config, std::nullopt);
  (void)events_target(sc, config, trace, field_target(sc, config, trace));
  const CheckedRun checked = check_run(sc);
  const BuiltModel& model = checked.model;
  const flexarm::RunEstimate& e = checked.estimate;
  const std::string& drift_note = checked.drift_note;
  std::printf("%s: valid (%s, %s, %ld generalised coordinates, t_end = %g s)\n", printable(config).c_str(),
              model.controller->name().c_str(), model.discretization.c_str(), long(model.system.n_dofs()),
              sc.simulation.t_end);
  std::printf("  run: %s%s, %ld rows (about %.3g MB of CSV; output.max_rows = %ld), about %.3g MB of memory "
              "(this machine allows %.3g MB)\n",
              flexarm::method_name(e.method), drift_note.c_str(), e.rows, e.trace_bytes * 1e-6, sc.max_rows,
              e.memory_bytes * 1e-6, e.memory_limit * 1e-6);
  if (!sc.spec->derived.empty()) std::printf("  derived from the config:\n");
  for (const flexarm::models::DerivedQuantity& d : sc.spec->derived)
    std::printf("    %s = %g%s%s (%s)%s%s\n", d.key.c_str(), d.value, d.unit.empty() ? "" : " ", d.unit.c_str(),
                d.formula.c_str(), d.unused.empty() ? "" : "; not used: ", d.unused.c_str());
  const flexarm::dae::ContactLaw& contact = sc.simulation.contact;
  if (contact.unilateral) {
    std::printf("  contact: unilateral, ");
    if (contact.surface.rigid())
      std::printf("rigid surface, restitution %g, capture below %g m/s", contact.restitution, contact.capture_velocity);
    else std::printf("compliant surface %g N/m, %g N s/m", contact.surface.stiffness, contact.surface.damping);
    std::printf("; starts %s",
                sc.simulation.initial_gap != 0.0 || sc.simulation.approach_velocity != 0.0 ? "open" : "closed");
    if (sc.simulation.initial_gap != 0.0) std::printf(", %g m from the surface", sc.simulation.initial_gap);
    if (sc.simulation.approach_velocity != 0.0) std::printf(", approaching at %g m/s", sc.simulation.approach_velocity);
    std::printf("; at most %ld switches (solver.max_events)\n", sc.simulation.max_events);
  }
  const flexarm::SimulationOptions& o = sc.simulation;
  if (o.sampling.active()) {
    std::printf("  control: %s sampled every %g s (first sample at %g s), its command applied %g s later and held",
                model.controller->name().c_str(), o.sampling.period, o.sampling.offset, o.sampling.delay);
    std::printf(", %.0f samples\n", std::ceil((o.t_end - o.sampling.offset) / o.sampling.period - 1e-9));
  }
  if (o.reference.varies()) std::printf("  desired force: %s\n", o.reference.describe().c_str());
  for (const auto& c : o.sensors.channels)
    std::printf("  sensor %s: offset %g, noise sd %g, quantization %g%s\n", c.reading.c_str(), c.offset, c.noise_sd,
                c.quantization,
                c.noise_sd > 0.0 ? flexarm::formatted(" (seed %llu)", (unsigned long long)o.sensors.seed).c_str() : "");
  for (const auto& l : o.actuator_limits) {
    std::printf("  actuator %s: range [%g, %g]", l.actuator.c_str(), l.min, l.max);
    if (l.rate_limited()) std::printf(", at most %g per s (%g per sample)", l.rate, l.rate * o.sampling.period);
    std::printf("\n");
  }
  if (sc.field.enabled)
    std::printf("  field: %ld rows (about %.3g MB of CSV), counted against output.max_rows with the trace's\n",
                sc.field_rows, double(sc.field_rows) * double(2 + model.field_quantities.size()) * 24e-6);
  if (sc.size)
    std::printf("  set-up: building the model %s%s%s\n", flexarm::format_duration(sc.build.seconds).c_str(),
                e.method == flexarm::Method::exact ? ", exact propagation's set-up " : "",
                e.method == flexarm::Method::exact ? flexarm::format_duration(e.setup_seconds).c_str() : "");
  return 0;
}

}  // namespace

Json validate_result(const Scenario& sc)
{
  const CheckedRun checked = check_run(sc);
  const BuiltModel& model = checked.model;
  const flexarm::RunEstimate& e = checked.estimate;
  const std::string& drift_note = checked.drift_note;
  Json j;
  j["controller"] = model.controller->name();
  j["discretization"] = model.discretization;
  j["coordinates"] = long(model.system.n_dofs());
  j["t_end"] = sc.simulation.t_end;
  j["method"] = flexarm::method_name(e.method);
  j["method_note"] = drift_note.size() > 2 ? drift_note.substr(2) : drift_note;  // without its "; "
  j["rows"] = e.rows;
  j["trace_bytes"] = e.trace_bytes;
  j["memory_bytes"] = e.memory_bytes;
  j["memory_limit"] = e.memory_limit;
  Json derived = Json::array();
  for (const flexarm::models::DerivedQuantity& d : sc.spec->derived)
    derived.push_back({{"key", d.key},
                       {"value", finite_or_null(d.value)},
                       {"unit", d.unit},
                       {"formula", d.formula},
                       {"unused", d.unused}});
  j["derived"] = derived;
  const flexarm::SimulationOptions& o = sc.simulation;
  j["sampling"] = o.sampling.active()
                      ? Json{{"sample_period", o.sampling.period},
                             {"delay", o.sampling.delay},
                             {"offset", o.sampling.offset},
                             {"samples", long(std::ceil((o.t_end - o.sampling.offset) / o.sampling.period - 1e-9))}}
                      : Json(nullptr);
  return j;
}

Verb add_validate(CLI::App& app)
{
  auto input = std::make_shared<ConfigInput>();
  CLI::App* cmd = app.add_subcommand("validate", "check a config (keys, types, ranges) without running it");
  add_config_options(*cmd, *input);
  return {cmd, [input] { return validate(*input); }};
}

}  // namespace flexsim
