#pragma once
/// @file Streams TraceRows to CSV; the file appears under its name only when complete.
#include <cstdio>
#include <string>

#include "flexarm/trace/trace_row.hpp"

namespace flexarm::trace {

/// Writes to "<path>.tmp" while running; commit() renames it to `path`, keep_partial()
/// to "<stem>.partial.csv" beside it (a failed run never clobbers an existing `path`).
/// Numbers are printed with 17 significant digits: the same run gives the same bytes.
class CsvWriter {
 public:
  explicit CsvWriter(std::string path);
  ~CsvWriter();  ///< removes the temporary file unless committed or kept
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void write(const TraceRow& row);
  void commit();
  /// Returns the path of the partial trace.
  std::string keep_partial();

  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void close();
  std::string path_, temporary_;
  std::FILE* file_ = nullptr;
};

}  // namespace flexarm::trace
