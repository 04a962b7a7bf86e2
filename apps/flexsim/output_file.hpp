#pragma once
// One CSV output of a verb (a run's trace and field, a reference, the mode shapes), written by
// flexarm::trace::CsvWriter and tied to flexsim's signal handling (signals.hpp): the handler
// removes its temporary file when it ends the process, and from its first row until commit()
// or keep() a signal stops the verb at the next row instead, so that keep() saves the rows.
// write_guarded() is the one place where a verb's failure or interruption becomes a message,
// the rows kept and an exit code.
#include <functional>
#include <string>
#include <vector>

#include "flexarm/trace/csv_writer.hpp"

namespace flexsim {

class OutputFile {
 public:
  /// An output streamed to standard output moves what the verb prints there (its summary, its
  /// table) to standard error, so that the stream stays pure CSV.
  OutputFile(const flexarm::trace::OutputTarget& target, std::vector<std::string> columns);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(const std::vector<double>& row);
  /// A row with the word `label` in column `label_column` (flexarm::trace::CsvWriter).
  void write(const std::vector<double>& row, std::size_t label_column, const std::string& label);
  void commit();
  /// Keeps the complete rows so far (CsvWriter::keep_partial) and says where they are, e.g.
  /// "the 12 complete rows computed so far (to t = 0.011 s) are in x.partial.csv; x.csv was not
  /// written (a file of that name is left as it was)"; `which` is "computed so far (…)".
  [[nodiscard]] std::string keep(const std::string& which);
  [[nodiscard]] long rows() const { return writer_.rows(); }
  [[nodiscard]] bool streamed() const { return writer_.streamed(); }

 private:
  void release();
  flexarm::trace::CsvWriter writer_;
  int slot_ = -1;
  bool holding_ = false;
};

/// Runs `work`, which writes `outputs` (the main one first) and commits them. A solver failure,
/// a write failure or a signal (Interruption) is reported on stderr — where the rows stopped
/// from `reached()`, e.g. "t = 0.011 s" — the rows so far of every output are kept, and the
/// exit code is returned: 3, 3 or 128 + the signal; 0 when `work` returns.
/// Throws ConfigError, "<location>: …", when `config` is a pipe or a descriptor (`flexsim run
/// <(…)` reads /dev/fd/63): its name, a number, would make the default output name (63.csv).
void refuse_descriptor_stem(const std::string& config, const std::string& location);

[[nodiscard]] int write_guarded(const std::vector<OutputFile*>& outputs, const std::function<void()>& work,
                                const std::function<std::string()>& reached);

}  // namespace flexsim
