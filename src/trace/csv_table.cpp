#include "flexarm/trace/csv_table.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "flexarm/error.hpp"

namespace flexarm::trace {

namespace {

/// The fields of one line, split at commas (a CSV of numbers has no quoting to undo).
std::vector<std::string_view> fields_of(std::string_view line)
{
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::string_view trimmed(std::string_view s)
{
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// A number as CsvWriter or another program printed it: from_chars' forms, "nan" and "inf" of
/// either sign and case, a leading '+'.
bool parse_number(std::string_view text, double& value)
{
  text = trimmed(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error == std::errc::result_out_of_range && end == text.data() + text.size()) {
    value = text.front() == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  return error == std::errc() && end == text.data() + text.size();
}

}  // namespace

long CsvTable::index_of(const std::string& column) const
{
  const auto it = std::find(columns.begin(), columns.end(), column);
  return it == columns.end() ? -1 : long(it - columns.begin());
}

CsvTable read_csv(const std::string& path)
{
  const std::string file = printable(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(file + ": a directory, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot read it: " + std::strerror(errno));
  CsvTable table;
  table.path = path;
  std::string line;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trimmed(line).empty()) continue;
    const std::vector<std::string_view> fields = fields_of(line);
    const std::string at = file + ":" + std::to_string(number) + ": ";
    if (table.columns.empty()) {
      for (const auto f : fields) {
        const std::string name(trimmed(f));
        if (name.empty()) throw ConfigError(at + "the header has an empty column name");
        if (table.index_of(name) >= 0)
          throw ConfigError(at + "the header names column '" + printable(name) + "' twice");
        table.columns.push_back(name);
      }
      continue;
    }
    if (fields.size() != table.columns.size())
      throw ConfigError(at + std::to_string(fields.size()) + " values for the header's " +
                        std::to_string(table.columns.size()) + " columns");
    std::vector<double> row(fields.size());
    for (std::size_t j = 0; j < fields.size(); ++j)
      if (!parse_number(fields[j], row[j]))
        throw ConfigError(at + "column '" + printable(table.columns[j]) + "': '" +
                          printable(std::string(fields[j]), 40) + "' is not a number");
    table.rows.push_back(std::move(row));
  }
  if (in.bad()) throw ConfigError(file + ": reading it failed: " + std::strerror(errno));
  if (table.columns.empty()) throw ConfigError(file + ": empty (a trace has a header row)");
  return table;
}

}  // namespace flexarm::trace
