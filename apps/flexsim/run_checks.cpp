#include "run_checks.hpp"

#include <cstdio>
#include <filesystem>

#include "output_file.hpp"

#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/simulate.hpp"

namespace flexsim {

using flexarm::printable;
using flexarm::config::Scenario;
using flexarm::models::BuiltModel;

void check_method(const Scenario& sc, const BuiltModel& model)
{
  flexarm::check_control_hardware(model, sc.simulation, sc.method_location);
  const auto& c = *model.controller;
  if (sc.simulation.method == flexarm::Method::exact && !flexarm::propagates_exactly(c))
    throw flexarm::ConfigError(sc.method_location + ": exact needs a stateless controller that declares itself " +
                               "linear; " + c.name() + " does not (use ida)");
  if (sc.simulation.start_at_equilibrium && model.system.has_motions())
    throw flexarm::ConfigError(printable(sc.source) +
                               ": initial.state: equilibrium: a loop driven by a prescribed "
                               "motion has no equilibrium; start from rest (initial.state: rest)");
  const auto& contact = sc.simulation.contact;
  if (contact.unilateral && model.system.contact_row < 0)
    throw flexarm::ConfigError(printable(sc.source) + ": contact.type: unilateral: model " + model.name +
                               " declares no contact row");
  if ((sc.simulation.initial_gap != 0.0 || sc.simulation.approach_velocity != 0.0) &&
      model.system.approach_coordinate < 0)
    throw flexarm::ConfigError(printable(sc.source) +
                               ": initial.gap and initial.approach_velocity move the arm rigidly by its motor, or by "
                               "its slider where it has no motor, and this arm has neither free (locked, prescribed "
                               "or absent)");
  if (sc.simulation.method == flexarm::Method::exact && contact.unilateral && model.system.has_motions())
    throw flexarm::ConfigError(sc.method_location +
                               ": exact cannot run a unilateral contact with a prescribed motion (its switches are "
                               "found on the closed loop's modes, which a driven loop lacks); use ida or auto");
  if (sc.simulation.method == flexarm::Method::exact && !flexarm::motions_propagate_exactly(model.system))
    throw flexarm::ConfigError(sc.method_location + ": exact cannot carry a spline-table motion (it has no linear "
                                                    "generator); use ida or auto");
}

void announce_setup(const flexarm::RunEstimate& e)
{
  if (e.setup_seconds > flexarm::announced_seconds)
    std::fprintf(stderr,
                 "flexsim: note: exact propagation's set-up (%ld states) is expected to take %s before the "
                 "first row\n",
                 long(e.states), flexarm::format_duration(e.setup_seconds).c_str());
}

std::string check_exact_drift(const Scenario& sc, const BuiltModel& model, flexarm::RunEstimate& e)
{
  if (e.method != flexarm::Method::exact || e.states > 1000 || !flexarm::motions_propagate_exactly(model.system))
    return "";
  const double drift =
      flexarm::exact_roundoff_drift(model.system, *model.controller, model.instrument, sc.simulation.t_end);
  char note[200];
  std::snprintf(note, sizeof note, "; round-off over t_end about %.1e", drift);
  if (drift <= flexarm::exact_drift_limit) return note;
  if (sc.simulation.method == flexarm::Method::exact) {
    std::snprintf(note, sizeof note,
                  "exact propagation would lose about %.1e of the trace to round-off over t_end "
                  "(at most %.0e)",
                  drift, flexarm::exact_drift_limit);
    throw flexarm::ConfigError(sc.method_location + ": " + note +
                               ": shorten solver.t_end, make the closed loop's "
                               "fastest rate slower (fewer elements, less damping, smaller gains) or use ida");
  }
  e.method = flexarm::Method::ida;
  return std::string(note) + ", too much for exact propagation: IDA instead";
}

BuiltModel build_for_run(const Scenario& sc)
{
  if (sc.size) announce_setup(flexarm::check_resources(*sc.size, sc.simulation));
  BuiltModel model = sc.spec->build();
  flexarm::add_contact_columns(model, sc.simulation.contact);
  check_method(sc, model);
  flexarm::RunEstimate estimate = flexarm::check_resources(model, sc.simulation);
  if (!sc.size) announce_setup(estimate);
  (void)check_exact_drift(sc, model, estimate);
  return model;
}

flexarm::trace::OutputTarget output_target(const Scenario& sc, const std::string& config,
                                           const std::optional<std::string>& output)
{
  if (output) return flexarm::trace::check_output(*output, {config}, "-o");
  if (!sc.output_file_given) flexsim::refuse_descriptor_stem(config, sc.output_location);
  return flexarm::trace::check_output(sc.output_file, {config}, sc.output_location);
}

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

std::optional<flexarm::trace::OutputTarget> events_target(const Scenario& sc, const std::string& config,
                                                          const flexarm::trace::OutputTarget& trace,
                                                          const std::optional<flexarm::trace::OutputTarget>& field)
{
  if (!sc.simulation.contact.unilateral || trace.descriptor >= 0) return std::nullopt;
  const std::string path = flexarm::trace::derived_name(trace.path, "_events.csv");
  flexarm::trace::OutputTarget e =
      flexarm::trace::check_output(path, {config}, "the events of " + printable(trace.path), "the contact's events");
  const auto same = [](const std::string& a, const std::string& b) {
    return !a.empty() && !b.empty() && std::filesystem::weakly_canonical(a) == std::filesystem::weakly_canonical(b);
  };
  for (const auto* other : {&trace, field ? &*field : nullptr})
    if (other && (same(e.target, other->target) || same(e.target, other->partial) || same(e.partial, other->target)))
      throw flexarm::ConfigError("the contact's events file " + printable(path) + " would be " +
                                 printable(other->path) + " (or its partial); give the trace another name");
  return e;
}

}  // namespace flexsim
