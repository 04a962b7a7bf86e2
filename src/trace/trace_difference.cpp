#include "flexarm/trace/trace_difference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flexarm/error.hpp"

namespace flexarm::trace {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

bool ends_with(const std::string& s, const std::string& tail)
{
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// `<c>_error` beside a column `c` of the same trace: an error estimate, not a quantity.
bool is_estimate(const CsvTable& t, const std::string& column)
{
  return ends_with(column, "_error") && t.index_of(column.substr(0, column.size() - 6)) >= 0;
}

/// Throws unless `t` never decreases.
void check_times(const CsvTable& table, long t)
{
  for (std::size_t i = 1; i < table.rows.size(); ++i)
    if (table.rows[i][std::size_t(t)] < table.rows[i - 1][std::size_t(t)] || std::isnan(table.rows[i][std::size_t(t)]))
      throw ConfigError(printable(table.path) + ": data row " + std::to_string(i + 1) + ": t does not increase (" +
                        readable(table.rows[i - 1][std::size_t(t)]) + " then " +
                        readable(table.rows[i][std::size_t(t)]) + "): rows cannot be paired by time");
}

/// Row `i` of a, and b's values at its time (or its row): what one comparison step sees.
struct Pairing {
  std::vector<std::size_t> a_rows;
  std::vector<std::size_t> b_rows;  ///< b's row at or after a's time
  std::vector<double> weight;       ///< of b_rows[k] − 1 (0: b_rows[k] itself)
};

Pairing pair_rows(const CsvTable& a, const CsvTable& b, long ta, long tb, TraceDifference& d)
{
  Pairing p;
  const std::size_t na = a.rows.size(), nb = b.rows.size();
  if (ta < 0) {
    d.alignment = TraceDifference::Alignment::by_row;
    if (na != nb)
      throw ConfigError(printable(a.path) + " and " + printable(b.path) + " have no t column and " +
                        std::to_string(na) + " and " + std::to_string(nb) + " rows: rows cannot be paired");
    for (std::size_t i = 0; i < na; ++i) {
      p.a_rows.push_back(i);
      p.b_rows.push_back(i);
      p.weight.push_back(0.0);
    }
    return p;
  }
  check_times(a, ta);
  check_times(b, tb);
  const auto ta_ = std::size_t(ta), tb_ = std::size_t(tb);
  bool same = na == nb;
  for (std::size_t i = 0; same && i < na; ++i) same = a.rows[i][ta_] == b.rows[i][tb_];
  if (same) {
    d.alignment = TraceDifference::Alignment::same_times;
    for (std::size_t i = 0; i < na; ++i) {
      p.a_rows.push_back(i);
      p.b_rows.push_back(i);
      p.weight.push_back(0.0);
    }
    return p;
  }
  d.alignment = TraceDifference::Alignment::interpolated;
  std::size_t k = 0;  // b's first row with t ≥ a's t
  for (std::size_t i = 0; i < na && nb > 0; ++i) {
    const double t = a.rows[i][ta_];
    if (t < b.rows.front()[tb_] || t > b.rows.back()[tb_]) continue;
    while (b.rows[k][tb_] < t) ++k;
    double w = 0.0;
    if (k > 0 && b.rows[k][tb_] > t) w = (b.rows[k][tb_] - t) / (b.rows[k][tb_] - b.rows[k - 1][tb_]);
    p.a_rows.push_back(i);
    p.b_rows.push_back(k);
    p.weight.push_back(w);
  }
  if (p.a_rows.empty())
    throw ConfigError(printable(a.path) + " and " + printable(b.path) + ": their spans of t do not overlap");
  return p;
}

double value_at(const CsvTable& b, const Pairing& p, std::size_t k, long column)
{
  const std::size_t r = p.b_rows[k], c = std::size_t(column);
  const double w = p.weight[k];
  return w == 0.0 ? b.rows[r][c] : w * b.rows[r - 1][c] + (1.0 - w) * b.rows[r][c];
}

}  // namespace

const char* alignment_name(TraceDifference::Alignment a)
{
  switch (a) {
    case TraceDifference::Alignment::same_times: return "same times";
    case TraceDifference::Alignment::interpolated: return "interpolated";
    case TraceDifference::Alignment::by_row: return "row by row";
  }
  return "";
}

TraceDifference compare_traces(const CsvTable& a, const CsvTable& b)
{
  const long ta = a.index_of("t"), tb = b.index_of("t");
  if ((ta < 0) != (tb < 0))
    throw ConfigError(printable(ta < 0 ? a.path : b.path) + " has no t column, " + printable(ta < 0 ? b.path : a.path) +
                      " has one: rows cannot be paired");
  TraceDifference d;
  const Pairing p = pair_rows(a, b, ta, tb, d);
  d.compared_rows = long(p.a_rows.size());
  const auto time_of = [&](std::size_t k) { return ta < 0 ? double(k) : a.rows[p.a_rows[k]][std::size_t(ta)]; };
  d.from = time_of(0);
  d.to = time_of(p.a_rows.size() - 1);
  for (const auto& c : a.columns)
    if (c != "t" && !is_estimate(a, c) && b.index_of(c) < 0) d.only_in_a.push_back(c);
  for (const auto& c : b.columns)
    if (c != "t" && !is_estimate(b, c) && a.index_of(c) < 0) d.only_in_b.push_back(c);
  for (const auto& name : a.columns) {
    const long ca = a.index_of(name), cb = b.index_of(name);
    if (name == "t" || cb < 0 || is_estimate(a, name) || is_estimate(b, name)) continue;
    const long ea = a.index_of(name + "_error"), eb = b.index_of(name + "_error");
    ColumnDifference c;
    c.column = name;
    c.has_estimate = ea >= 0 || eb >= 0;
    c.at = d.from;
    for (std::size_t k = 0; k < p.a_rows.size(); ++k) {
      const double va = a.rows[p.a_rows[k]][std::size_t(ca)], vb = value_at(b, p, k, cb);
      const bool both_nan = std::isnan(va) && std::isnan(vb);
      const double diff = both_nan ? 0.0 : std::isnan(va - vb) ? (va == vb ? 0.0 : infinity) : std::abs(va - vb);
      if (diff > c.max_difference) {
        c.max_difference = diff;
        c.at = time_of(k);
      }
      for (const double v : {va, vb})
        if (!std::isnan(v)) c.scale = std::max(c.scale, std::abs(v));
      if (c.has_estimate) {
        const double estimate = (ea >= 0 ? a.rows[p.a_rows[k]][std::size_t(ea)] : 0.0) +
                                (eb >= 0 ? value_at(b, p, k, eb) : 0.0);
        if (diff > estimate) ++c.beyond_estimate;
        if (diff > 0.0) c.worst_ratio = std::max(c.worst_ratio, estimate > 0.0 ? diff / estimate : infinity);
      }
    }
    c.relative = c.max_difference == 0.0 ? 0.0 : c.scale > 0.0 ? c.max_difference / c.scale : infinity;
    d.columns.push_back(c);
  }
  if (d.columns.empty())
    throw ConfigError(printable(a.path) + " and " + printable(b.path) +
                      " share no column besides t: nothing to compare");
  return d;
}

}  // namespace flexarm::trace
