#pragma once
/// @file A CSV trace read back: its header and its rows of numbers (what CsvWriter writes, or
/// any CSV of numbers with one header row).
#include <string>
#include <vector>

namespace flexarm::trace {

struct CsvTable {
  std::string path;                       ///< as given, for messages
  std::vector<std::string> columns;       ///< the header row
  std::vector<std::vector<double>> rows;  ///< one value per column ("nan", "inf" read as such)

  /// The column's index, or -1.
  [[nodiscard]] long index_of(const std::string& column) const;
};

/// Reads `path`. Throws ConfigError "<path>:<line>: …" for a file that cannot be read, an
/// empty one, a header with an empty or repeated name, a row with too few or too many
/// values, or a value that is not a number. Lines end with LF or CRLF; empty lines are skipped.
[[nodiscard]] CsvTable read_csv(const std::string& path);

}  // namespace flexarm::trace
