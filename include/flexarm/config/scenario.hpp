#pragma once
/// @file A simulation scenario as plain data: what a YAML config describes (docs/config.md).
#include <memory>
#include <string>

#include "flexarm/error.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/simulation_options.hpp"

namespace flexarm::config {

/// The common part of a config (solver, output, initial state, disturbances) plus one model
/// section, parsed by that model's parser into a ModelSpec.
struct Scenario {
  std::string source;  ///< the config file it came from (for messages)
  std::string model;   ///< the config's `model`, e.g. "morita2002"
  std::shared_ptr<const models::ModelSpec> spec;
  SimulationOptions simulation;
  std::string output_file;  ///< trace path; default "<config stem>.csv"
  /// Where output_file came from, for messages: "file:line:column: output.file", "--set
  /// output.file", or "the default trace name (<config stem>.csv)".
  std::string output_location;
  long max_rows = 10000000;  ///< output.max_rows: the most rows a run may write
  std::string method_location;  ///< "file:line:column: solver.method" (or "--set solver.method"), for messages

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
