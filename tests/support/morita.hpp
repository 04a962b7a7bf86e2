#pragma once
// The Morita et al. (2002) Section 5 parameters, and shipped-config runs as in-memory traces.
#include <algorithm>
#include <string>
#include <vector>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/morita2002/model.hpp"
#include "flexarm/models/morita2002/parameters.hpp"
#include "flexarm/scenario_runner.hpp"

namespace test_support {

inline flexarm::models::morita2002::MoritaArm morita_arm() { return flexarm::models::morita2002::morita2002_arm(); }

/// A whole trace in memory: the header and the rows.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  flexarm::trace::RunSummary summary;

  /// Index of a column; throws if the trace has none of that name.
  [[nodiscard]] std::size_t col(const std::string& name) const
  {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw flexarm::Error("trace has no column " + name);
    return std::size_t(it - columns.begin());
  }
};

/// Runs a built model, keeping every row.
inline Trace run(const flexarm::models::BuiltModel& model, const flexarm::SimulationOptions& options)
{
  Trace tr;
  tr.columns = flexarm::trace::header(model.columns);
  tr.summary = flexarm::run_model(model, options, [&](const std::vector<double>& r) { tr.rows.push_back(r); });
  return tr;
}

inline flexarm::config::Scenario morita_scenario(const std::string& config, const std::vector<std::string>& sets = {})
{
  return flexarm::config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/morita2002/" + config, sets);
}

/// Loads data/morita2002/<config> with `sets` and runs it.
inline Trace run_morita(const std::string& config, const std::vector<std::string>& sets = {})
{
  const auto sc = morita_scenario(config, sets);
  return run(sc.spec->build(), sc.simulation);
}

}  // namespace test_support
