// flexsim reference: the continuum closed loop's exact response (a residue series over its
// poles) as a trace with an error estimate per column, and a sidecar saying what produced it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../output_file.hpp"
#include "../sidecar.hpp"
#include "../signals.hpp"
#include "../verb.hpp"
#include "../verb_results.hpp"

#include "flexarm/error.hpp"
#include "flexarm/analysis/reference.hpp"
#include "flexarm/trace/csv_writer.hpp"

namespace flexsim {

using flexarm::ConfigError;
using flexarm::printable;

void check_reference_config(const flexarm::config::Scenario& sc)
{
  // The continuum is solved in the Laplace domain with the tip held on the surface.
  if (sc.simulation.contact.unilateral)
    throw flexarm::ConfigError(printable(sc.source) +
                               ": contact.type: unilateral: the continuum reference holds the tip on the surface "
                               "(a linear, bilateral contact); compare with --set contact.type=bilateral");
  // ... under the continuous law, aiming at a constant force, with ideal sensors and actuators.
  const auto& o = sc.simulation;
  std::string departs;
  if (o.sampling.active()) departs = "controller.sample_period (a sampled law)";
  else if (o.reference.varies()) departs = "contact.desired_force as a trajectory";
  else if (!o.sensors.channels.empty()) departs = "sensors.<reading> (offsets)";
  else if (!o.actuator_limits.empty()) departs = "actuators.<name>.limit (saturation)";
  if (!departs.empty())
    throw flexarm::ConfigError(printable(sc.source) + ": " + departs +
                               ": the continuum reference is the continuous law's, aiming at a constant force "
                               "through ideal sensors and actuators; compare the continuous configuration");
}

void ReferenceSummary::add(const flexarm::analysis::ReferenceTrace& so_far, const std::vector<double>& row)
{
  for (const double v : row)
    if (!std::isfinite(v)) throw flexarm::SolverError(row[0], "the continuum reference is not finite");
  if (rows == 0) {
    worst.assign(so_far.units.size(), 0.0);
    late = worst;
  }
  last = row;
  ++rows;
  const std::size_t n = worst.size();
  for (std::size_t j = 0; j < n; ++j) {
    worst[j] = std::max(worst[j], row[1 + n + j]);
    if (row[0] >= 0.1) late[j] = std::max(late[j], row[1 + n + j]);
  }
}

Json ReferenceSummary::json(const flexarm::analysis::ReferenceTrace& trace) const
{
  Json columns = Json::object();
  for (std::size_t c = 0; c < worst.size(); ++c)
    columns[trace.header[1 + c]] = {{"at_t_end", finite_or_null(last[1 + c])},
                                    {"max_error_estimate", finite_or_null(worst[c])},
                                    {"max_error_estimate_after_0.1_s", finite_or_null(late[c])}};
  return {{"poles",
           {{"counted", trace.poles.counted},
            {"rectangle", finite_list({trace.poles.re_min, trace.poles.re_max, trace.poles.im_max})}}},
          {"terms", trace.terms},
          {"fe_left_out", trace.left_out},
          {"abscissa", finite_or_null(trace.abscissa)},
          {"not_in_reference", trace.skipped},
          {"rows", rows},
          {"columns", columns}};
}

flexarm::analysis::ReferenceTrace continuum_reference(const flexarm::config::Scenario& sc,
                                                      const flexarm::models::BuiltModel& model, double frequency,
                                                      const flexarm::analysis::ReferenceRow& observe)
{
  flexarm::analysis::ReferenceOptions options;
  options.frequency = frequency;
  options.frequency_source = "--frequency";
  double t = 0.0;
  try {
    return flexarm::analysis::reference(
        model, sc.simulation, options,
        [&](const flexarm::analysis::ReferenceTrace& so_far, const std::vector<double>& row) {
          t = row[0];
          observe(so_far, row);
        });
  } catch (const ConfigError&) {
    throw;
  } catch (const flexarm::SolverError&) {
    throw;
  } catch (const flexarm::WriteError&) {
    throw;
  } catch (const flexarm::Error& e) {
    throw flexarm::SolverError(t, std::string("the continuum reference: ") + e.what());
  }
}

namespace {

struct ReferenceRequest {
  ConfigInput input;
  std::optional<std::string> output;  ///< default: <trace stem>_reference.csv
  double frequency = 0.0;             ///< poles up to this |im| [rad/s] (0: the default)
  bool quiet = false;
};

int reference(const ReferenceRequest& r)
{
  const flexarm::config::Scenario sc = load_config(r.input);
  check_reference_config(sc);
  flexarm::trace::OutputTarget target;
  if (r.output) {
    target = flexarm::trace::check_output(*r.output, {r.input.config}, "-o", "the reference");
  } else {
    const std::string fallback = flexarm::trace::derived_name(sc.output_file, "_reference.csv");
    const std::string origin = "the default reference name (" + printable(fallback) + ")";
    if (!sc.output_file_given) refuse_descriptor_stem(r.input.config, origin);
    target = flexarm::trace::check_output(fallback, {r.input.config}, origin, "the reference");
  }
  const std::optional<flexarm::trace::OutputTarget> sidecar = sidecar_target(target, {r.input.config});
  const flexarm::models::BuiltModel model = sc.spec->build();
  // Rows are written as they are computed; the file opens at the first, when the columns are
  // known.
  std::unique_ptr<OutputFile> out;
  std::vector<OutputFile*> outputs;  // write_guarded reads it after a failure: then it holds `out`
  ReferenceSummary summary;
  flexarm::analysis::ReferenceTrace trace;
  const auto observe = [&](const flexarm::analysis::ReferenceTrace& so_far, const std::vector<double>& row) {
    summary.add(so_far, row);
    if (!out) {
      out = std::make_unique<OutputFile>(target, so_far.header);
      outputs.push_back(out.get());
    }
    out->write(row);
    stop_if_asked();
  };
  const int code = write_guarded(
      outputs,
      [&] {
        trace = continuum_reference(sc, model, r.frequency, observe);
        if (out) out->commit();
      },
      [&] {
        char at[64] = "";
        if (!summary.last.empty()) std::snprintf(at, sizeof at, "t = %.9g s", summary.last[0]);
        return std::string(at);
      });
  const std::vector<double>&last = summary.last, &worst = summary.worst, &late = summary.late;
  const long rows = summary.rows;
  if (code != 0) return code;
  if (sidecar) {
    Json j = provenance("reference", r.input, sc);
    j["method"] = "residue series over the continuum closed loop's poles";
    std::vector<std::string> units{"s"};  // t, the columns, then their error estimates
    for (int twice = 0; twice < 2; ++twice) units.insert(units.end(), trace.units.begin(), trace.units.end());
    j["columns"] = column_list(trace.header, units);
    j["summary"] = summary.json(trace);
    write_sidecar(*sidecar, target.path, j);
  }
  if (r.quiet) return 0;
  std::printf("continuum reference of %s (%s control)\n", printable(sc.source).c_str(),
              model.controller->name().c_str());
  std::printf("  poles             %d in re [%.6g, %.6g] 1/s, im [0, %.6g] rad/s (argument principle), %zu terms\n",
              trace.poles.counted, trace.poles.re_min, trace.poles.re_max, trace.poles.im_max, trace.terms);
  if (trace.left_out > 0)
    std::printf("                    %d FE eigenvalues left of re_min (%s): counted in the error estimate\n",
                trace.left_out, trace.left_out_reason.c_str());
  if (trace.abscissa > 0.0)
    std::printf("  unstable          the closed loop grows like e^(%.6g t): the series has its growing poles\n",
                trace.abscissa);
  std::printf("  %-24s %16s %16s %12s\n", "column", "at t_end", "max |error est.|", "after 0.1 s");
  for (std::size_t j = 0; j < worst.size(); ++j)
    std::printf("  %-24s %16.9g %16.3g %12.3g\n", trace.header[1 + j].c_str(), last[1 + j], worst[j], late[j]);
  if (!trace.skipped.empty()) {
    std::printf("  not in the reference (no continuum value):");
    for (const auto& s : trace.skipped) std::printf(" %s", s.c_str());
    std::printf("\n");
  }
  std::printf("  trace             %s (%ld rows)\n", printable(target.path).c_str(), rows);
  return 0;
}

}  // namespace

Verb add_reference(CLI::App& app)
{
  auto r = std::make_shared<ReferenceRequest>();
  auto output = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "reference", "exact response of the continuum closed loop (residue series over its poles), with error estimates");
  add_config_options(*cmd, r->input);
  CLI::Option* output_option =
      cmd->add_option("-o,--output", *output, "CSV path (default: <trace stem>_reference.csv)");
  cmd->add_option("--frequency", r->frequency,
                  "poles up to this |im| [rad/s] enter the series; those above half of it estimate its error")
      ->check(frequency_value);
  cmd->add_flag("-q,--quiet", r->quiet, "no summary");
  cmd->footer("Columns: those of flexsim run that the continuum defines, then <column>_error for each "
              "(docs/trace.md).\nBeside the file, <file>.json says what produced it. Exit codes: 0 ok, 2 bad input, "
              "3 the pole search or the series'\nself-check failed (nothing written) or a row is not finite (rows so "
              "far kept as <name>.partial.csv),\n128 + n ended by signal n (likewise).");
  return {cmd, [r, output, output_option] {
            if (output_option->count()) r->output = *output;
            return reference(*r);
          }};
}

}  // namespace flexsim
