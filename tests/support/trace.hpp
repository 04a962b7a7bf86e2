#pragma once
// A run of a built model kept in memory: every row of its trace.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flexarm/error.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/scenario_runner.hpp"

namespace test_support {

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

/// max over rows of |a − b| in one column (same row count and times).
inline double max_difference(const Trace& a, const Trace& b, const std::string& column)
{
  const std::size_t c = a.col(column), d = b.col(column);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.rows.size() && k < b.rows.size(); ++k)
    worst = std::max(worst, std::abs(a.rows[k][c] - b.rows[k][d]));
  return worst;
}

}  // namespace test_support
