#pragma once
/// @file Streams trace rows to CSV; a file appears under its name only when complete.
#include <string>
#include <vector>

namespace flexarm::trace {

/// Where an output named `path` goes, checked before any work (check_output).
struct OutputTarget {
  std::string path;    ///< as the user gave it
  std::string target;  ///< the file written: `path`, or the file a symlink at `path` points to
  /// "<stem>.partial.csv" beside `target`: the first name tried for the rows of a failed or
  /// interrupted run (an existing file is never replaced: then "<stem>.partial.1.csv", …)
  std::string partial;
  std::string origin;  ///< where `path` came from, for messages ("-o", "file:line:column: output.file")
  /// A descriptor of this process that `path` names (/dev/stdout, /dev/fd/N, /proc/self/fd/N):
  /// the rows are streamed to it as it is (its offset and append mode kept; no temporary file,
  /// no rename, no partial); -1 for a file.
  int descriptor = -1;
};

/// Checks that an output can be written to `path` without destroying anything, and resolves
/// symlinks (a file is written through them, to the file they name). Throws ConfigError,
/// "<origin>: <reason>", when `path` is empty, is (or points to) a directory or anything but
/// a regular file (a device, a FIFO), is one of the `inputs` (compared by device and inode,
/// so another name or a hard link of the config is caught too), or lies in a directory that
/// does not exist or cannot be written. A path that resolves to one of this process's
/// descriptors (through /dev/fd, /proc/self/fd, /proc/PID/fd) is an OutputTarget::descriptor,
/// refused unless it is open for writing and none of the inputs; another process's descriptor
/// is refused. `what` names the output in messages ("the trace", "the mode shapes").
[[nodiscard]] OutputTarget check_output(const std::string& path, const std::vector<std::string>& inputs = {},
                                        const std::string& origin = "trace", const std::string& what = "the trace");

/// True when `path` resolves to a descriptor (a pipe given as `<(…)`, /dev/stdin): its name
/// is a number, no basis for naming other files.
[[nodiscard]] bool names_descriptor(const std::string& path);

/// The name beside `path` with its extension replaced by `suffix` ("run1.csv", "_field.csv" ->
/// "run1_field.csv"; the stem as std::filesystem gives it), the stem shortened (at a character
/// boundary) where the name would exceed the directory's limit on a name's length.
[[nodiscard]] std::string derived_name(const std::string& path, const std::string& suffix);

/// Writes `text` as the whole of a file `target` (checked by check_output; not a descriptor)
/// the way CsvWriter writes a trace: into a temporary file beside it, flushed, fsynced and
/// renamed onto it, so that the file appears only complete. Throws WriteError naming the file
/// and the system's reason (the temporary file removed).
void write_text_file(const OutputTarget& target, const std::string& text);

/// Writes a uniquely named temporary file ".<name>.XXXXXX.tmp" (the name shortened where it
/// would be too long), created exclusively beside the target, while running; commit() flushes,
/// fsyncs and renames it onto the target, and keep_partial() moves its complete rows to a
/// partial-trace name that no file has yet (a failed run never clobbers an existing trace or an
/// earlier partial, and no other file is ever touched). A descriptor target is streamed instead.
/// A failed write (disk full, a file-size limit, a closed pipe, an I/O error) throws WriteError
/// naming the file and the system's reason. Numbers are printed in the shortest form that reads
/// back as the same double (std::to_chars): the same run gives the same bytes.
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
  /// One row whose column `label_column` is the word `label` (no comma, quote or line break;
  /// its entry in `row` is not written), the others numbers.
  void write(const std::vector<double>& row, std::size_t label_column, const std::string& label);
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  /// Flushes, fsyncs and renames the trace onto its target (a stream: flushes); throws
  /// WriteError on failure (the temporary file is then still there for keep_partial()).
  void commit();
  /// Moves the complete rows written so far to a fresh partial-trace name and returns it;
  /// after a failed write, the rows that reached the disk whole (a cut last row is dropped).
  /// Without a complete row, removes the temporary file and returns "" (nothing to keep); a
  /// stream gets its complete rows flushed and returns "" too. Throws WriteError, the rows
  /// left in the temporary file it names, when no name can be had.
  std::string keep_partial();
  /// Rows (besides the header) that keep_partial() would keep, or commit() wrote.
  [[nodiscard]] long rows_on_disk() const { return rows_on_disk_; }
  /// Rows written (besides the header), on disk or still buffered.
  [[nodiscard]] long rows() const { return rows_on_disk_ + buffered_rows_; }
  /// True when the rows go to a descriptor as they are written (OutputTarget::descriptor).
  [[nodiscard]] bool streamed() const { return out_.descriptor >= 0; }

  [[nodiscard]] const std::string& path() const { return out_.path; }
  /// The temporary file's name while it exists (empty for a stream, after commit() or keep_partial()).
  [[nodiscard]] const std::string& temporary() const { return temporary_; }
  [[nodiscard]] const OutputTarget& target() const { return out_; }

 private:
  void flush();
  void close_file();
  [[noreturn]] void fail(const std::string& doing, int error);
  OutputTarget out_;
  std::string temporary_;
  std::vector<std::string> columns_;
  std::string buffer_;  // complete rows not yet written
  long buffered_rows_ = 0;
  long rows_on_disk_ = 0;   // complete rows in the file (not counting the header)
  long long complete_ = 0;  // bytes of the file up to its last complete row
  int fd_ = -1;
  bool failed_ = false;
};

}  // namespace flexarm::trace
