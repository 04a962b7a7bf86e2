#include "output_file.hpp"

#include <cstdio>

#include <sys/stat.h>
#include <unistd.h>

#include "flexarm/error.hpp"
#include "signals.hpp"

namespace flexsim {

namespace {

bool same_file(int a, int b)
{
  struct stat sa {
  }, sb{};
  return ::fstat(a, &sa) == 0 && ::fstat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace

OutputFile::OutputFile(const flexarm::trace::OutputTarget& target, std::vector<std::string> columns)
    : writer_(target, std::move(columns))
{
  slot_ = signal_state::remember_temporary(writer_.temporary());
  if (writer_.streamed() && same_file(target.descriptor, STDOUT_FILENO)) {
    std::fflush(stdout);
    ::dup2(STDERR_FILENO, STDOUT_FILENO);  // the writer holds its own copy of the stream
  }
}

OutputFile::~OutputFile() { release(); }

void OutputFile::release()
{
  signal_state::forget_temporary(slot_);
  slot_ = -1;
  if (holding_) signal_state::release_rows();
  holding_ = false;
}

void OutputFile::write(const std::vector<double>& row)
{
  writer_.write(row);
  if (!holding_) signal_state::hold_rows();
  holding_ = true;
}

void OutputFile::write(const std::vector<double>& row, std::size_t label_column, const std::string& label)
{
  writer_.write(row, label_column, label);
  if (!holding_) signal_state::hold_rows();
  holding_ = true;
}

void OutputFile::commit()
{
  writer_.commit();
  release();
  signal_state::completed();
}

std::string OutputFile::keep(const std::string& which)
{
  const std::string shown = flexarm::printable(writer_.path());
  const std::string partial = writer_.keep_partial();
  release();
  const std::string rows = std::to_string(writer_.rows_on_disk());
  if (writer_.streamed()) return "the " + rows + " complete rows " + which + " went to " + shown;
  const std::string untouched = shown + " was not written (a file of that name is left as it was)";
  if (partial.empty()) return "no row " + which + ", so nothing is kept; " + untouched;
  return "the " + rows + " complete rows " + which + " are in " + flexarm::printable(partial) + "; " + untouched;
}

void refuse_descriptor_stem(const std::string& config, const std::string& location)
{
  if (flexarm::trace::names_descriptor(config))
    throw flexarm::ConfigError(location + ": the config " + flexarm::printable(config) +
                               " is a pipe or a descriptor, whose name is no basis for an output's: name the "
                               "output (-o, or output.file in the config)");
}

int write_guarded(const std::vector<OutputFile*>& outputs, const std::function<void()>& work,
                  const std::function<std::string()>& reached)
{
  const char* which = "";
  int code = 0;
  std::string where;
  try {
    work();
    return 0;
  } catch (const flexarm::SolverError& e) {
    std::fprintf(stderr, "flexsim: solver failure at t = %.9g s: %s\n", e.time(),
                 flexarm::printable(e.what(), 4000).c_str());
    which = "computed before the failure";
    where = reached();
    code = 3;
  } catch (const flexarm::WriteError& e) {
    std::fprintf(stderr, "flexsim: %s\n", flexarm::printable(e.what(), 4000).c_str());
    which = "written before the failure";
    code = 3;
  } catch (const Interruption& i) {
    where = reached();
    std::fprintf(stderr, "flexsim: interrupted by %s%s%s; stopped\n", signal_name(i.signal).c_str(),
                 where.empty() ? "" : " after the row at ", where.c_str());
    which = "computed so far";
    code = 128 + i.signal;
  }
  const std::string to = where.empty() ? "" : " (to " + where + ")";
  for (OutputFile* out : outputs) {
    try {
      std::fprintf(stderr, "flexsim: %s\n", out->keep(which + to).c_str());
    } catch (const flexarm::WriteError& e) {  // the rows stay in the temporary file it names
      std::fprintf(stderr, "flexsim: %s\n", flexarm::printable(e.what(), 4000).c_str());
      code = 3;
    }
  }
  return code;
}

}  // namespace flexsim
