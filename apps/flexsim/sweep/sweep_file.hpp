#pragma once
// A sweep file (docs/sweeps.md): a base config, the keys it varies (a grid, or random draws),
// fixed overrides and the metrics each task reports; and its deterministic list of tasks.
#include <cstdint>
#include <string>
#include <vector>

namespace flexsim::sweep {

/// `v` in the shortest text that reads back as the same double (as CsvWriter writes numbers).
[[nodiscard]] std::string shortest(double v);

/// The metrics a task may report, in the order of the results' columns.
extern const std::vector<std::string> known_metrics;

/// One run of the study: the base config under `sets`.
struct Task {
  long id = 0;                      ///< 1, 2, …: the order of the plan
  std::vector<std::string> values;  ///< each swept key's value, as YAML text (the override's)
  std::uint64_t seed = 0;           ///< sensors.seed where the base has noisy sensors
  std::vector<std::string> sets;    ///< the overrides: the sweep's `set`, then the swept keys (and the seed)
  std::string hash;                 ///< 16 hex digits of what the task's result depends on
};

struct Sweep {
  std::string path;                  ///< the sweep file, as given
  std::string text;                  ///< its text
  std::string base;                  ///< the base config's path (relative to the sweep file's folder)
  std::vector<std::string> keys;     ///< the swept keys, dotted, in the file's order
  std::vector<std::string> metrics;  ///< in known_metrics' order
  std::string sample_periods;        ///< largest_stable_sample_period's scan (spectrum --sample-periods)
  std::string kind;                  ///< "grid" or "random"
  std::vector<Task> tasks;
  [[nodiscard]] bool wants(const std::string& metric) const;
};

/// Reads and checks `path` (ConfigError "file:line:column: key: …" on a bad one) and plans its
/// tasks: a grid's in the order of nested loops, the file's first key outermost; random draws
/// from std::mt19937_64 (a standard-fixed sequence) by flexarm's own transforms, so that a
/// seed gives the same tasks on every platform. The base config is loaded once with the
/// sweep's `set` (a bad base is the sweep's error, not every task's).
[[nodiscard]] Sweep read_sweep(const std::string& path);

}  // namespace flexsim::sweep
