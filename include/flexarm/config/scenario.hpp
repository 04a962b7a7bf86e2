#pragma once
/// @file A simulation scenario as plain data: what a YAML config describes (docs/config.md).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flexarm/error.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/models/model_size.hpp"
#include "flexarm/resource_estimate.hpp"
#include "flexarm/simulation_options.hpp"

namespace flexarm::config {

/// output.field: the arm's field (its model's field_quantities at stations along x) as a
/// second CSV in long format, one row per (t, x) (docs/trace.md).
struct FieldOutput {
  bool enabled = false;
  int station_count = 0;          ///< `stations: n`: n ≥ 2 stations x = 0, l/(n − 1), …, l
  std::vector<double> stations;   ///< `stations: [x, …]`: given positions [m] (checked against l after the build)
  long stride = 1;                ///< a field row every stride-th trace row (output.field.interval / output.interval)
  std::string file;               ///< empty: "<trace stem>_field.csv" beside the trace
  std::string file_location;      ///< "file:line:column: output.field.file", for messages
  std::string stations_location;  ///< "file:line:column: output.field.stations", for messages
};

/// The common part of a config (solver, output, initial state, disturbances) plus one model
/// section, parsed by that model's parser into a ModelSpec.
struct Scenario {
  std::string source;  ///< the config file it came from (for messages)
  std::string text;    ///< the config's text as read (a trace's provenance)
  std::string model;   ///< the config's `model`, e.g. "morita2002"
  std::shared_ptr<const models::ModelSpec> spec;
  SimulationOptions simulation;
  std::string output_file;  ///< trace path; default "<config stem>.csv"
  /// Where output_file came from, for messages: "file:line:column: output.file", "--set
  /// output.file", or "the default trace name (<config stem>.csv)".
  std::string output_location;
  bool output_file_given = false;  ///< output.file is in the config (or a --set), not the default
  long max_rows = 10000000;        ///< output.max_rows: the most rows a run may write (trace and field together)
  FieldOutput field;               ///< output.field
  long field_rows = 0;             ///< rows of the field file (stations × field times), 0 without one
  std::string method_location;     ///< "file:line:column: solver.method" (or "--set solver.method"), for messages
  std::string pulses_location;     ///< "file:line:column: disturbance.torque_pulses", for messages
  long torque_pulses = 0;          ///< how many of the pulses (the first ones) are disturbance.torque_pulses
  /// The model's size from the config alone (its parser's ModelParser::size), and what its
  /// build will take; absent for a parser without one (then only the built model is measured).
  std::optional<models::ModelSize> size;
  BuildEstimate build;
  /// What the config asks for that a run will not do, or will take long over, for the verbs
  /// to say before they start (e.g. a torque pulse after solver.t_end).
  std::vector<std::string> notes;
  long elements = 0;              ///< discretization.elements as given (0: not given)
  std::string elements_location;  ///< "file:line:column: discretization.elements" (or "--set …"), for messages

  /// The model section as its concrete type; throws Error if it is another model's.
  template <class Spec>
  [[nodiscard]] const Spec& model_as() const
  {
    const auto* s = dynamic_cast<const Spec*>(spec.get());
    if (!s) throw Error(source + ": the scenario's model is " + model + ", not the one asked for");
    return *s;
  }
};

}  // namespace flexarm::config
