#include "flexarm/trace/csv_writer.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>

#include "flexarm/error.hpp"

namespace flexarm::trace {

CsvWriter::CsvWriter(std::string path, std::vector<std::string> columns)
    : path_(std::move(path)), temporary_(path_ + ".tmp"), columns_(std::move(columns))
{
  if (columns_.empty()) throw Error("CsvWriter: a trace needs at least one column");
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw ConfigError(path_ + ": cannot write the trace: " + std::strerror(errno));
  for (std::size_t i = 0; i < columns_.size(); ++i)
    std::fprintf(file_, "%s%c", columns_[i].c_str(), i + 1 < columns_.size() ? ',' : '\n');
}

CsvWriter::~CsvWriter()
{
  if (file_) {
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
}

void CsvWriter::write(const std::vector<double>& row)
{
  if (row.size() != columns_.size()) throw Error("CsvWriter: a row has " + std::to_string(row.size()) + " values for " +
                                                 std::to_string(columns_.size()) + " columns");
  // The shortest text that reads back as the same double (std::to_chars): exact, and several
  // times faster than printf's %.17g, which dominated long runs.
  char buffer[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    char* end = std::to_chars(buffer, buffer + sizeof buffer - 1, row[i]).ptr;
    *end++ = i + 1 < row.size() ? ',' : '\n';
    std::fwrite(buffer, 1, std::size_t(end - buffer), file_);
  }
}

void CsvWriter::close()
{
  const bool failed = std::ferror(file_) != 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed || !closed) {
    std::remove(temporary_.c_str());
    throw Error(path_ + ": writing the trace failed");
  }
}

void CsvWriter::commit()
{
  close();
  std::error_code error;
  std::filesystem::rename(temporary_, path_, error);
  if (error) {  // e.g. path_ is a directory: nothing is left behind, and the user is told why
    std::remove(temporary_.c_str());
    throw ConfigError(path_ + ": cannot write the trace: " + error.message());
  }
}

std::string CsvWriter::keep_partial()
{
  close();
  std::filesystem::path p(path_);
  const std::string partial = (p.parent_path() / (p.stem().string() + ".partial.csv")).string();
  std::error_code error;
  std::filesystem::rename(temporary_, partial, error);
  if (error) {
    std::remove(temporary_.c_str());
    throw Error(partial + ": cannot keep the partial trace: " + error.message());
  }
  return partial;
}

}  // namespace flexarm::trace
