// flexsim compare: two traces (two runs, a run and its reference) column by column: the
// largest difference of each shared column, where it lies, and — where a trace carries error
// estimates — whether the differences lie within them.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "../verb.hpp"

#include "flexarm/error.hpp"
#include "flexarm/trace/csv_table.hpp"
#include "flexarm/trace/trace_difference.hpp"

namespace flexsim {

namespace {

using flexarm::printable;

struct CompareRequest {
  std::string a, b;
  std::string format = "text";
  std::optional<double> tolerance;  ///< relative: a column may differ by tolerance · its scale + absolute
  double absolute = 0.0;            ///< absolute part of that bound, in the column's unit
};

/// Exit code of a comparison beyond its --tolerance.
constexpr int beyond_tolerance = 4;

/// max |a − b| ≤ absolute + tolerance · max |value| (numpy.allclose's form, on the column's
/// scale): a column of round-off (a residual of 1e-17) passes by the absolute part.
bool within(const flexarm::trace::ColumnDifference& c, const CompareRequest& r)
{
  return !r.tolerance || c.max_difference <= r.absolute + *r.tolerance * c.scale;
}

int compare(const CompareRequest& r)
{
  using flexarm::trace::TraceDifference;
  const flexarm::trace::CsvTable a = flexarm::trace::read_csv(r.a), b = flexarm::trace::read_csv(r.b);
  const TraceDifference d = flexarm::trace::compare_traces(a, b);
  bool all_within = true;
  for (const auto& c : d.columns) all_within = all_within && within(c, r);
  const int code = all_within ? 0 : beyond_tolerance;
  const bool by_row = d.alignment == TraceDifference::Alignment::by_row;
  if (r.format == "json") {
    Json columns = Json::object();
    for (const auto& c : d.columns) {
      Json e = {{"max_difference", finite_or_null(c.max_difference)},
                {by_row ? "at_row" : "at_t", c.at},
                {"scale", finite_or_null(c.scale)},
                {"relative", finite_or_null(c.relative)}};
      if (c.has_estimate) {
        e["rows_beyond_estimate"] = c.beyond_estimate;
        e["worst_ratio_to_estimate"] = finite_or_null(c.worst_ratio);
      }
      if (r.tolerance) e["within_tolerance"] = within(c, r);
      columns[c.column] = e;
    }
    Json j;
    j["a"] = {{"path", r.a}, {"rows", a.rows.size()}};
    j["b"] = {{"path", r.b}, {"rows", b.rows.size()}};
    j["alignment"] = flexarm::trace::alignment_name(d.alignment);
    j["compared_rows"] = d.compared_rows;
    j["span"] = {d.from, d.to};
    j["columns"] = columns;
    j["only_in_a"] = d.only_in_a;
    j["only_in_b"] = d.only_in_b;
    j["tolerance"] = r.tolerance ? Json(*r.tolerance) : Json(nullptr);
    j["absolute_tolerance"] = r.absolute;
    j["within_tolerance"] = r.tolerance ? Json(all_within) : Json(nullptr);
    print_json(j);
    return code;
  }
  std::printf("compare %s (%zu rows) with %s (%zu rows)\n", printable(r.a).c_str(), a.rows.size(),
              printable(r.b).c_str(), b.rows.size());
  if (by_row) std::printf("  rows              paired row by row (no t column), %ld rows\n", d.compared_rows);
  else if (d.alignment == TraceDifference::Alignment::same_times)
    std::printf("  rows              the same times in every row, %ld rows, t = %g to %g s\n", d.compared_rows, d.from,
                d.to);
  else
    std::printf("  rows              %ld rows of the first, t = %g to %g s, the second interpolated linearly there\n",
                d.compared_rows, d.from, d.to);
  bool estimates = false;
  for (const auto& c : d.columns) estimates = estimates || c.has_estimate;
  std::printf("  %-24s %12s %12s %12s %10s%s\n", "column", "max |a - b|", by_row ? "at row" : "at t [s]", "max |value|",
              "relative", estimates ? "  within the error estimate" : "");
  for (const auto& c : d.columns) {
    std::string verdict;
    if (c.has_estimate)
      verdict = c.beyond_estimate == 0 ? "  yes"
                                       : "  NO: " + std::to_string(c.beyond_estimate) + " rows beyond, up to " +
                                             flexarm::readable(c.worst_ratio, 3) + " times it";
    std::printf("  %-24s %12.4g %12.6g %12.4g %10.2e%s%s\n", c.column.c_str(), c.max_difference, c.at, c.scale,
                c.relative, verdict.c_str(), within(c, r) ? "" : "  BEYOND --tolerance");
  }
  if (estimates)
    std::printf("  the error estimates (<column>_error) bound the error of the trace that carries them: a difference\n"
                "  beyond them is the other trace's own error (its discretisation, its solver)\n");
  const auto list = [](const char* which, const std::vector<std::string>& names) {
    if (names.empty()) return;
    std::printf("  only in %s:", which);
    for (const auto& n : names) std::printf(" %s", n.c_str());
    std::printf("\n");
  };
  list("the first", d.only_in_a);
  list("the second", d.only_in_b);
  if (r.tolerance)
    std::printf("  tolerance         %s: max |a - b| %s %g + %g x max |value| in every column\n",
                all_within ? "met" : "NOT met", all_within ? "at most" : "should be at most", r.absolute, *r.tolerance);
  return code;
}

}  // namespace

Verb add_compare(CLI::App& app)
{
  auto r = std::make_shared<CompareRequest>();
  auto tolerance = std::make_shared<double>(0.0);
  CLI::App* cmd = app.add_subcommand("compare",
                                     "two traces column by column: each shared column's largest "
                                     "difference, where it lies, and whether it is within the error estimates");
  cmd->add_option("a", r->a, "the first trace (CSV)")->required();
  cmd->add_option("b", r->b, "the second trace (CSV), interpolated at the first's times where they differ")->required();
  add_format_option(*cmd, r->format);
  CLI::Option* tolerance_option =
      cmd->add_option("--tolerance", *tolerance,
                      "relative: each column's max |a - b| at most this x its max |value| (+ --absolute); beyond "
                      "it exit 4")
          ->check(CLI::NonNegativeNumber);
  cmd->add_option("--absolute", r->absolute,
                  "with --tolerance: a difference this small passes in any column (round-off columns such as "
                  "the residuals)")
      ->check(CLI::NonNegativeNumber)
      ->needs(tolerance_option)
      ->capture_default_str();
  cmd->footer("A column <c>_error beside <c> (flexsim reference writes them) is the error estimate of <c>: the\n"
              "differences are checked against it (the two traces' estimates summed). Exit codes: 0 compared (and\n"
              "within --tolerance), 4 a column beyond --tolerance, 2 a file that cannot be read or paired.");
  return {cmd, [r, tolerance, tolerance_option] {
            if (tolerance_option->count()) r->tolerance = *tolerance;
            return compare(*r);
          }};
}

}  // namespace flexsim
