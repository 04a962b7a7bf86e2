#pragma once
/// @file Streams trace rows to CSV; the file appears under its name only when complete.
#include <string>
#include <vector>

namespace flexarm::trace {

/// Where a trace named `path` goes, checked before any work (check_output).
struct OutputTarget {
  std::string path;     ///< as the user gave it
  std::string target;   ///< the file written: `path`, or the file a symlink at `path` points to
  std::string partial;  ///< "<stem>.partial.csv" beside `target`: the rows of a failed or interrupted run
};

/// What a checked output holds, for check_output's messages: "the <noun>", "the partial
/// <noun>", and the option that names another file.
struct OutputRole {
  std::string noun = "trace";
  std::string option = "-o";
};

/// Checks that a trace can be written to `path` without destroying anything, and resolves
/// symlinks (the trace is written through them, to the file they name). Throws ConfigError,
/// "<origin>: <reason>", when `path` is empty, is (or points to) a directory or anything but
/// a regular file (a device, a FIFO), is one of the `inputs` (compared by device and inode,
/// so another name or a hard link of the config is caught too), lies in a directory that
/// does not exist or cannot be written, or when its partial-trace name is a directory, a
/// non-regular file or an input. `origin` says where the path came from ("-o", the config's
/// "file:line:column: output.file"); `role` what the file holds (default: a trace named by -o).
[[nodiscard]] OutputTarget check_output(const std::string& path, const std::vector<std::string>& inputs = {},
                                        const std::string& origin = "trace", const OutputRole& role = {});

/// Writes a uniquely named temporary file ".<name>.XXXXXX.tmp", created exclusively beside
/// the target, while running; commit() flushes, fsyncs and renames it onto the target, and
/// keep_partial() renames its complete rows to the partial-trace name instead (a failed run
/// never clobbers an existing trace, and no other file is ever touched). A failed write
/// (disk full, I/O error) throws WriteError naming the file and the system's reason.
/// Numbers are printed in the shortest form that reads back as the same double
/// (std::to_chars): the same run gives the same bytes.
class CsvWriter {
 public:
  /// Writes the header row `columns` (trace::header); `path` is checked by check_output.
  CsvWriter(std::string path, std::vector<std::string> columns);
  /// The same for a target check_output has already checked.
  CsvWriter(OutputTarget target, std::vector<std::string> columns);
  ~CsvWriter();  ///< removes the temporary file unless committed or kept
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One row, a value per column (shortest exact form).
  void write(const std::vector<double>& row);
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  /// Flushes, fsyncs and renames the trace onto its target; throws WriteError on failure
  /// (the temporary file is then still there for keep_partial()).
  void commit();
  /// Moves the complete rows written so far to the partial-trace name and returns its path.
  /// After a failed write, the rows that reached the disk whole (a cut last row is dropped).
  std::string keep_partial();
  /// Rows (besides the header) that keep_partial() would keep, or commit() wrote.
  [[nodiscard]] long rows_on_disk() const { return rows_on_disk_; }

  [[nodiscard]] const std::string& path() const { return out_.path; }
  /// The temporary file's name while it exists (empty after commit() or keep_partial()).
  [[nodiscard]] const std::string& temporary() const { return temporary_; }
  [[nodiscard]] const OutputTarget& target() const { return out_; }

 private:
  void flush();
  void close_file();
  OutputTarget out_;
  std::string temporary_;
  std::vector<std::string> columns_;
  std::string buffer_;         // complete rows not yet written
  long buffered_rows_ = 0;
  long rows_on_disk_ = 0;      // complete rows in the file (not counting the header)
  long long complete_ = 0;     // bytes of the file up to its last complete row
  int fd_ = -1;
  bool failed_ = false;
};

}  // namespace flexarm::trace
