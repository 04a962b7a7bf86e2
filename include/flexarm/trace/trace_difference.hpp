#pragma once
/// @file Two traces compared column by column: the largest difference of each column they
/// share, where it lies, and whether it lies within the error estimates either carries
/// (`<column>_error`, as flexsim reference writes them).
#include <string>
#include <vector>

#include "flexarm/trace/csv_table.hpp"

namespace flexarm::trace {

struct ColumnDifference {
  std::string column;
  double max_difference = 0.0;  ///< max |a − b| over the rows compared (∞ where one is NaN, the other not)
  double at = 0.0;              ///< t of that row (its index, from 0, when the traces have no t)
  double scale = 0.0;           ///< max(|a|, |b|) over the rows compared
  double relative = 0.0;        ///< max_difference / scale (0 where both columns are 0 throughout)
  bool has_estimate = false;    ///< either trace has `<column>_error`
  long beyond_estimate = 0;     ///< rows where |a − b| exceeds the estimates (summed where both have one)
  double worst_ratio = 0.0;     ///< max |a − b| / estimate (∞ where a difference meets a zero estimate)
};

struct TraceDifference {
  /// How rows were paired: the same t in every row; b interpolated linearly at a's t (rows of
  /// a outside b's span left out); row by row (neither trace has a `t` column).
  enum class Alignment { same_times, interpolated, by_row } alignment = Alignment::same_times;
  long compared_rows = 0;
  double from = 0.0, to = 0.0;                    ///< the t (or row) span compared
  std::vector<ColumnDifference> columns;          ///< the columns both have, in a's order
  std::vector<std::string> only_in_a, only_in_b;  ///< not compared (error estimates are not listed)
};

[[nodiscard]] const char* alignment_name(TraceDifference::Alignment a);

/// Compares `b` with `a`. Throws ConfigError naming the file when a `t` column does not
/// increase (interpolation needs it), when only one trace has a `t` column, when rows cannot be
/// paired (row by row with different counts; spans of t that do not overlap), or when the
/// traces share no column.
[[nodiscard]] TraceDifference compare_traces(const CsvTable& a, const CsvTable& b);

}  // namespace flexarm::trace
