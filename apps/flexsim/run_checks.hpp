#pragma once
// What `run` checks before its work and `validate` checks instead of it: where the outputs go,
// whether the method suits the loop, and what exact propagation would cost.
#include <optional>
#include <string>

#include "flexarm/config/scenario.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/resource_estimate.hpp"
#include "flexarm/trace/csv_writer.hpp"

namespace flexsim {

/// Where a run's trace goes (-o, else output.file, else "<config stem>.csv"), checked.
[[nodiscard]] flexarm::trace::OutputTarget output_target(const flexarm::config::Scenario& sc, const std::string& config,
                                                         const std::optional<std::string>& output);

/// Where the field output goes: output.field.file — a relative name from the trace's directory,
/// as the default "<trace stem>_field.csv" beside the trace — checked like the trace and
/// refused when it would be the trace or its partial. A trace streamed to a descriptor has no
/// directory: a relative field file is then from the current one, and the default is refused.
[[nodiscard]] std::optional<flexarm::trace::OutputTarget> field_target(const flexarm::config::Scenario& sc,
                                                                       const std::string& config,
                                                                       const flexarm::trace::OutputTarget& trace);

/// Where a unilateral contact's events go: "<trace stem>_events.csv" beside the trace, checked
/// like the trace and refused when it would be the trace's, the field file's or a partial of
/// theirs. None for a bilateral contact, and none for a trace streamed to a descriptor (no
/// directory to put it in: the summary still counts the events).
[[nodiscard]] std::optional<flexarm::trace::OutputTarget> events_target(
    const flexarm::config::Scenario& sc, const std::string& config, const flexarm::trace::OutputTarget& trace,
    const std::optional<flexarm::trace::OutputTarget>& field);

/// `solver.method: exact` propagates an LTI closed loop: the controller must say it is linear;
/// `initial.state: equilibrium` needs a loop without prescribed motions.
void check_method(const flexarm::config::Scenario& sc, const flexarm::models::BuiltModel& model);

/// The model `run` runs: built, its contact's columns added, and every check above made
/// (resources and set-up announced): what run and the Python module's run share.
[[nodiscard]] flexarm::models::BuiltModel build_for_run(const flexarm::config::Scenario& sc);

/// A long set-up before the first row (exact propagation's, O(states³)) is said up front.
void announce_setup(const flexarm::RunEstimate& e);

/// Exact propagation's round-off over t_end (flexarm::exact_roundoff_drift), where the
/// propagator is quick to build (at most 1000 states; a larger one is checked as its run
/// starts): beyond flexarm::exact_drift_limit, solver.method: exact is refused and auto runs
/// IDA (e.method). Returns what validate says of it ("" where it was not estimated).
std::string check_exact_drift(const flexarm::config::Scenario& sc, const flexarm::models::BuiltModel& model,
                              flexarm::RunEstimate& e);

}  // namespace flexsim
