#pragma once
/// @file Streams trace rows to CSV; the file appears under its name only when complete.
#include <cstdio>
#include <string>
#include <vector>

namespace flexarm::trace {

/// Writes to "<path>.tmp" while running; commit() renames it to `path`, keep_partial()
/// to "<stem>.partial.csv" beside it (a failed run never clobbers an existing `path`).
/// Numbers are printed with 17 significant digits: the same run gives the same bytes.
class CsvWriter {
 public:
  /// Writes the header row `columns` (trace::header) at once.
  CsvWriter(std::string path, std::vector<std::string> columns);
  ~CsvWriter();  ///< removes the temporary file unless committed or kept
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One row, a value per column, printed with 17 significant digits.
  void write(const std::vector<double>& row);
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  void commit();
  /// Returns the path of the partial trace.
  std::string keep_partial();

  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void close();
  std::string path_, temporary_;
  std::vector<std::string> columns_;
  std::FILE* file_ = nullptr;
};

}  // namespace flexarm::trace
