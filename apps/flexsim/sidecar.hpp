#pragma once
// Every CSV a verb writes to a file (a run's trace and field, a reference) gets a sidecar
// "<file>.json" beside it (the file's stem shortened where that name would be too long) that says what produced it: flexsim's version, the config's path
// and text, every --set, the method, each column's unit, and the verb's summary (keys:
// docs/trace.md). An output streamed to a descriptor has none (there is nothing beside it).
#include <optional>
#include <string>
#include <vector>

#include "verb.hpp"

#include "flexarm/config/scenario.hpp"
#include "flexarm/trace/csv_writer.hpp"

namespace flexsim {

/// The sidecar's place beside `output`, checked before any work like the output's own (never
/// one of the `inputs`, a directory or a device); nullopt where `output` is a stream.
[[nodiscard]] std::optional<flexarm::trace::OutputTarget> sidecar_target(const flexarm::trace::OutputTarget& output,
                                                                         const std::vector<std::string>& inputs);

/// The sidecar's common part: {"flexsim": {"version"}, "verb", "config": {"path", "text"}, "sets"}.
[[nodiscard]] Json provenance(const std::string& verb, const ConfigInput& input, const flexarm::config::Scenario& sc);

/// One entry per column, {"name", "unit"}.
[[nodiscard]] Json column_list(const std::vector<std::string>& names, const std::vector<std::string>& units);

/// Writes the sidecar as a whole file (flexarm::trace::write_text_file; the signals that would
/// end flexsim are held back for the moment it takes, so that no temporary file is left). On
/// a failure the stale sidecar of an earlier output of that name is removed (it would describe
/// another run) and WriteError says that `output` itself is complete.
void write_sidecar(const flexarm::trace::OutputTarget& sidecar, const std::string& output, const Json& content);

}  // namespace flexsim
