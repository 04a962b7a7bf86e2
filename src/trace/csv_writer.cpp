#include "flexarm/trace/csv_writer.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "flexarm/error.hpp"

namespace flexarm::trace {

CsvWriter::CsvWriter(std::string path) : path_(std::move(path)), temporary_(path_ + ".tmp")
{
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw ConfigError(path_ + ": cannot write the trace: " + std::strerror(errno));
  for (int i = 0; i < TraceRow::n_columns; ++i)
    std::fprintf(file_, "%s%c", TraceRow::names[std::size_t(i)], i + 1 < TraceRow::n_columns ? ',' : '\n');
}

CsvWriter::~CsvWriter()
{
  if (file_) {
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
}

void CsvWriter::write(const TraceRow& row)
{
  const auto v = row.values();
  for (int i = 0; i < TraceRow::n_columns; ++i)
    std::fprintf(file_, "%.17g%c", v[std::size_t(i)], i + 1 < TraceRow::n_columns ? ',' : '\n');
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
  std::filesystem::rename(temporary_, path_);
}

std::string CsvWriter::keep_partial()
{
  close();
  std::filesystem::path p(path_);
  const std::string partial = (p.parent_path() / (p.stem().string() + ".partial.csv")).string();
  std::filesystem::rename(temporary_, partial);
  return partial;
}

}  // namespace flexarm::trace
