#pragma once
// What `run` says of a finished run: the summary as text on stdout, the same as one JSON object
// (keys: docs/trace.md), and the warning when it left the linear model's range.
#include <optional>
#include <string>
#include <vector>

#include "verb.hpp"

#include "flexarm/config/scenario.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/trace/run_summary.hpp"

namespace flexsim {

/// Where a run's field output went, for the summary.
struct FieldShown {
  std::string file;
  std::size_t stations = 0;
  long stride = 1;
};

/// The summary as text (flexsim run's default output).
void print_summary(const flexarm::config::Scenario& sc, const flexarm::models::BuiltModel& model,
                   const std::string& trace_path, const flexarm::trace::RunSummary& s,
                   const std::optional<FieldShown>& field, const std::optional<std::string>& events_file = {});

/// The same summary as one JSON object. JSON has no NaN or infinity: a figure the run does not
/// define is null (each key's doc says when), and one that overflowed is null with its key
/// listed under "overflowed".
[[nodiscard]] Json summary_json(const flexarm::config::Scenario& sc, const flexarm::models::BuiltModel& model,
                                const std::string& trace_path, const flexarm::trace::RunSummary& s,
                                const std::optional<FieldShown>& field,
                                const std::optional<std::string>& events_file = {});

/// On stderr, where -q and JSON readers see it: the run left the linear model's range (a
/// warning, not a failure: the trace is still the linear model's exact answer).
void warn_if_out_of_range(const flexarm::trace::RunSummary& s);

}  // namespace flexsim
