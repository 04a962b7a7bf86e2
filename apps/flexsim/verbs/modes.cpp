// flexsim modes: natural frequencies (with round-off bounds) and mode shapes of the arm a
// config describes, and with --exact the continuum arm's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "../output_file.hpp"
#include "../signals.hpp"
#include "../verb.hpp"
#include "../verb_results.hpp"

#include "flexarm/analysis/continuum.hpp"
#include "flexarm/analysis/modes.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/math_constants.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/trace/csv_writer.hpp"

namespace flexsim {

namespace {

using flexarm::ConfigError;
using flexarm::printable;

/// The mode shapes as a long CSV: mode, omega, x, then the model's field quantities; returns
/// the exit code (write_guarded).
int write_shapes(const flexarm::trace::OutputTarget& target, const flexarm::models::BuiltModel& model,
                 const flexarm::analysis::NaturalModes& modes, const std::vector<double>& xs)
{
  std::vector<std::string> columns{"mode", "omega", "x"};
  for (const auto& q : model.field_quantities) columns.push_back(q.name);
  std::vector<std::vector<flexarm::dae::Functional>> at(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (std::size_t k = 0; k < model.field_quantities.size(); ++k) at[i].push_back(model.field_at(k, xs[i]));
  OutputFile shapes(target, columns);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(model.system.n_dofs());
  const Eigen::VectorXd no_input = Eigen::VectorXd::Zero(model.system.n_actuators());
  const Eigen::VectorXd no_multiplier = Eigen::VectorXd::Zero(model.system.n_constraints());
  std::vector<double> row;
  return write_guarded(
      {&shapes},
      [&] {
        for (Eigen::Index j = 0; j < modes.omega.size(); ++j)
          for (std::size_t i = 0; i < xs.size(); ++i) {
            row = {double(j + 1), modes.omega[j], xs[i]};
            for (const auto& f : at[i])
              row.push_back(flexarm::dae::evaluate(f, modes.shapes.col(j), none, none, no_input, no_multiplier));
            shapes.write(row);
            stop_if_asked();
          }
        shapes.commit();
      },
      [&] {
        char where[64] = "";
        if (!row.empty()) std::snprintf(where, sizeof where, "mode %ld, x = %g m", long(row[0]), row[2]);
        return std::string(where);
      });
}

/// The most exact roots `modes --exact` computes: each Wittrick–Williams count is a dense
/// eigenvalue problem whose size grows with the root, and there are as many counts as roots.
constexpr Eigen::Index max_exact_modes = 250;

/// Refuses, before it starts, a solve that would take too long or need more memory than the
/// process may use, naming what the user chose (--method, --count) and what to do instead.
void check_solve(const flexarm::analysis::ModesPlan& plan, const ModesRequest& r, const std::string& elements,
                 double memory_limit)
{
  using flexarm::analysis::EigenMethod;
  const bool dense = plan.method == EigenMethod::dense;
  const bool memory = plan.memory_bytes > 0.9 * memory_limit;
  if (!memory && plan.seconds <= max_solve_seconds) return;
  const std::string cost =
      "about " + flexarm::formatted("%.3g", plan.seconds) + " s and " +
      flexarm::formatted("%.3g", plan.memory_bytes * 1e-6) + " MB" +
      (memory ? " (this machine allows " + flexarm::formatted("%.3g", memory_limit * 1e-6) + " MB, less a tenth)"
              : " (at most " + flexarm::formatted("%.0f", max_solve_seconds) + " s)");
  const std::string size = std::to_string(plan.coordinates) + " free coordinates (" + elements + ")";
  if (dense && r.method == "dense")
    throw ConfigError("--method dense: the arm has " + size + "; the dense solver would need " + cost +
                      ": use --method lanczos or auto for the lowest modes, or fewer elements");
  if (dense)
    throw ConfigError("--count " + std::to_string(r.count) + ": that many modes of the arm's " + size +
                      " need the dense solver, which would need " + cost + ": ask for at most " +
                      std::to_string(std::max<Eigen::Index>(1, (plan.coordinates - 41) / 3)) +
                      " modes (shift-invert Lanczos) or use fewer elements");
  throw ConfigError("--count " + std::to_string(r.count) + ": shift-invert Lanczos for that many modes of the arm's " +
                    size + " would need " + cost + ": ask for fewer modes or use fewer elements");
}

/// Round-off bounds above these (relative, docs/validation.md §11) make a frequency a warning,
/// or meaningless: refused.
constexpr double roundoff_warning = 1e-6, roundoff_limit = 1e-2;

/// The bound of the lowest elastic modes on some mesh: (elements, bound), and how it grows
/// with the elements (∝ N^growth), from which the bound on any other mesh of the arm follows.
struct RoundoffAnchor {
  int elements = 0;
  double worst = 0.0;  ///< the largest relative bound of the lowest (at most 5) elastic modes
  int growth = 4;
  [[nodiscard]] double at(int n) const { return worst * std::pow(double(n) / elements, growth); }
  /// The most elements whose bound stays below `limit`.
  [[nodiscard]] long largest(double limit) const
  {
    return std::max(1L, long(double(elements) * std::pow(limit / worst, 1.0 / growth)));
  }
};

/// Each FE frequency's relative round-off bound (infinite where ω = 0 but for a rigid motion,
/// which is left at 0).
std::vector<double> relative_roundoff(const flexarm::analysis::NaturalModes& fe, const Eigen::VectorXd& bound)
{
  std::vector<double> relative(std::size_t(fe.omega.size()), 0.0);
  for (Eigen::Index j = fe.rigid; j < fe.omega.size(); ++j)
    relative[std::size_t(j)] = fe.omega[j] > 0.0 ? bound[j] / fe.omega[j] : std::numeric_limits<double>::infinity();
  return relative;
}

/// The anchor from the modes computed on `mesh`: the worst bound of their lowest elastic modes
/// among the first `asked` (the highest bounds are the lowest elastic modes').
std::optional<RoundoffAnchor> anchor_of(const flexarm::analysis::NaturalModes& fe, const std::vector<double>& relative,
                                        const flexarm::analysis::FeMesh* mesh, int asked)
{
  const Eigen::Index end = std::min<Eigen::Index>({fe.omega.size(), Eigen::Index(asked), fe.rigid + 5});
  if (!mesh || mesh->elements < 1 || fe.rigid >= end) return std::nullopt;
  RoundoffAnchor a{mesh->elements, 0.0, mesh->growth};
  for (Eigen::Index j = fe.rigid; j < end; ++j) a.worst = std::max(a.worst, relative[std::size_t(j)]);
  if (!(a.worst > 0.0) || !std::isfinite(a.worst)) return std::nullopt;
  return a;
}

/// Beyond this many elements the round-off is predicted from the same arm on this mesh, whose
/// low modes are resolved and free of round-off (on the finer mesh the computed shapes, not
/// only their frequencies, may be spoilt, and with them their own bound).
constexpr int anchor_elements = 64;

/// The anchor from the config's arm rebuilt as the full FE arm of anchor_elements elements
/// (nullopt if the config cannot be rebuilt so), hubs held as `locked` says.
std::optional<RoundoffAnchor> reference_anchor(const ModesRequest& r, bool locked)
{
  std::vector<std::string> sets = r.input.sets;
  for (const char* s : {"discretization.modes=all", "damping.modal_ratio=0"}) sets.emplace_back(s);
  sets.push_back("discretization.elements=" + std::to_string(anchor_elements));
  try {
    const flexarm::config::Scenario sc = flexarm::config::load_scenario(r.input.config, sets);
    const flexarm::models::BuiltModel model = sc.spec->build();
    const std::vector<Eigen::Index> held =
        locked ? model.hub_coordinates : flexarm::analysis::held_by_constraints(model.system, model.hub_coordinates);
    const flexarm::analysis::NaturalModes fe =
        flexarm::analysis::natural_modes(model.system, held, 8, flexarm::analysis::EigenMethod::dense);
    const Eigen::VectorXd bound = flexarm::analysis::frequency_roundoff(fe, model.system, model.fe_mesh.get());
    return anchor_of(fe, relative_roundoff(fe, bound), model.fe_mesh.get(), r.count);
  } catch (const flexarm::Error&) {
    return std::nullopt;
  }
}

/// Refuses figures whose round-off bound (`worst`, of `modes`) exceeds roundoff_limit, naming
/// the mesh size and the largest one that gives meaningful figures.
[[noreturn]] void refuse_roundoff(const std::string& elements_location, const std::string& modes, double worst,
                                  const std::optional<RoundoffAnchor>& anchor)
{
  throw ConfigError(
      elements_location + ": the round-off bound of " + modes + " is " + flexarm::formatted("%.1e", worst) +
      " relative (it grows like N^" + (anchor ? std::to_string(anchor->growth) : "p") +
      " with K's condition), so the frequencies would be meaningless; " +
      (anchor ? "use at most N = " + std::to_string(anchor->largest(roundoff_limit)) + " elements (bound below " +
                    flexarm::formatted("%g", roundoff_limit) + "; below " + flexarm::formatted("%g", roundoff_warning) +
                    " up to N = " + std::to_string(anchor->largest(roundoff_warning)) + ")"
              : std::string("use fewer elements")) +
      "; docs/validation.md section 11");
}

/// The computed figures' check: a refusal when one's bound exceeds roundoff_limit, a warning on
/// stderr when one exceeds roundoff_warning.
void check_roundoff(const std::vector<double>& relative, Eigen::Index rigid, const std::string& elements_location,
                    const std::optional<RoundoffAnchor>& anchor)
{
  double worst = 0.0;
  std::vector<std::size_t> over;
  for (std::size_t j = std::size_t(rigid); j < relative.size(); ++j) {
    worst = std::max(worst, relative[j]);
    if (relative[j] > roundoff_warning) over.push_back(j + 1);
  }
  if (over.empty()) return;
  std::string modes;  // "mode 1", "modes 1-3, 5"
  for (std::size_t i = 0; i < over.size(); ++i) {
    std::size_t last = i;
    while (last + 1 < over.size() && over[last + 1] == over[last] + 1) ++last;
    modes += (modes.empty() ? "" : ", ") + std::to_string(over[i]) + (last > i ? "-" + std::to_string(over[last]) : "");
    i = last;
  }
  modes = (over.size() == 1 ? "mode " : "modes ") + modes;
  if (worst > roundoff_limit) refuse_roundoff(elements_location, modes, worst, anchor);
  std::fprintf(stderr, "flexsim: warning: the round-off of %s may exceed %g (up to %.1e relative)%s\n", modes.c_str(),
               roundoff_warning, worst,
               anchor ? ("; at most N = " + std::to_string(anchor->largest(roundoff_warning)) +
                         " elements keep it below (docs/validation.md section 11)")
                            .c_str()
                      : "");
}

/// "hubs locked", "hubs free", or which hubs the config's drives hold although --hub is free.
std::string describe_hubs(const flexarm::models::BuiltModel& model, bool locked, const std::vector<Eigen::Index>& held)
{
  if (locked || model.hub_coordinates.empty()) return locked ? "hubs locked" : "hubs free";
  std::string text;
  for (std::size_t i = 0; i < model.hub_coordinates.size(); ++i) {
    const bool h = std::find(held.begin(), held.end(), model.hub_coordinates[i]) != held.end();
    const std::string name = i < model.hub_names.size() ? model.hub_names[i] : "hub " + std::to_string(i + 1);
    text += (text.empty() ? "" : ", ") + name + (h ? " held by its drive" : " free");
  }
  return held.empty() ? "hubs free" : "--hub free: " + text;
}

/// The verb; with `result`, the JSON object goes there instead of stdout.
int modes(const ModesRequest& r, Json* result)
{
  const flexarm::config::Scenario sc = load_config(r.input);
  std::optional<flexarm::trace::OutputTarget> shapes;  // checked before any work
  if (r.shapes) shapes = flexarm::trace::check_output(*r.shapes, {r.input.config}, "--shapes", "the mode shapes");
  const bool locked = r.hub == "locked";
  // Round-off on a mesh finer than anchor_elements: predicted from the arm on that mesh before
  // this one is built, then checked on the figures computed.
  std::optional<RoundoffAnchor> anchor;
  if (sc.elements > anchor_elements) anchor = reference_anchor(r, locked);
  if (anchor && anchor->at(int(sc.elements)) > roundoff_limit)
    refuse_roundoff(sc.elements_location, "the lowest modes", anchor->at(int(sc.elements)), anchor);
  const flexarm::models::BuiltModel model = sc.spec->build();
  if (r.exact && !model.continuum)
    throw ConfigError("--exact: the exact natural frequencies are those of a model's continuum counterpart, which "
                      "model " +
                      model.name + " (" + model.discretization + ") does not have: " + model.continuum_unavailable);
  // --hub free frees what the analysis would hold, not a hub the config's drive holds (locked,
  // or prescribed: a motion holds its hub in the homogeneous problem); FE and exact alike.
  const std::vector<Eigen::Index> held =
      locked ? model.hub_coordinates : flexarm::analysis::held_by_constraints(model.system, model.hub_coordinates);
  const flexarm::analysis::EigenMethod method = r.method == "dense"     ? flexarm::analysis::EigenMethod::dense
                                                : r.method == "lanczos" ? flexarm::analysis::EigenMethod::lanczos
                                                                        : flexarm::analysis::EigenMethod::automatic;
  const flexarm::analysis::ModesPlan plan = flexarm::analysis::plan_natural_modes(model.system, held, r.count, method);
  std::vector<double> xs;
  if (shapes) {
    if (model.field_quantities.empty()) throw ConfigError("--shapes: model " + model.name + " has no field output");
    xs = flexarm::field_stations(model, r.stations, {}, "--stations");
    const double rows = double(plan.modes) * double(xs.size());
    if (rows > double(sc.max_rows))
      throw ConfigError("--count " + std::to_string(r.count) + " --stations " + std::to_string(r.stations) +
                        ": the shapes file would have " + flexarm::formatted("%.0f", rows) + " rows (" +
                        std::to_string(plan.modes) + " modes x " + std::to_string(xs.size()) + " stations, about " +
                        flexarm::formatted("%.3g", rows * double(3 + model.field_quantities.size()) * 24e-6) +
                        " MB of CSV), more than output.max_rows = " + std::to_string(sc.max_rows) +
                        ": ask fewer modes (--count) or stations (--stations), or raise output.max_rows");
  }
  if (r.exact && plan.modes > max_exact_modes)
    throw ConfigError("--count " + std::to_string(r.count) +
                      " --exact: the exact roots' cost grows like the count^4 "
                      "(200 roots: 1-10 s, 400: 1-2 min on the machine of docs/validation.md section 11); at most " +
                      std::to_string(max_exact_modes) + " with --exact");
  const std::string elements = model.discretization_brief.empty() ? model.discretization
                                                                  : model.discretization_brief + " elements";
  check_solve(plan, r, elements, flexarm::estimate_run(model, sc.simulation).memory_limit);
  const flexarm::analysis::FeMesh* mesh = model.fe_mesh.get();
  const flexarm::analysis::NaturalModes fe = flexarm::analysis::natural_modes(model.system, held, r.count, plan.method);
  const Eigen::VectorXd bound = flexarm::analysis::frequency_roundoff(fe, model.system, mesh);
  const std::vector<double> relative = relative_roundoff(fe, bound);
  if (!anchor) anchor = anchor_of(fe, relative, mesh, r.count);
  check_roundoff(relative, fe.rigid, sc.elements_location, anchor);
  std::vector<double> omega(fe.omega.data(), fe.omega.data() + fe.omega.size()), exact;
  std::vector<double> roundoff(bound.data(), bound.data() + bound.size());
  if (r.exact) exact = model.continuum->natural_frequencies(held, int(omega.size()));
  if (shapes)
    if (const int code = write_shapes(*shapes, model, fe, xs); code != 0) return code;

  const std::string hubs = describe_hubs(model, locked, held);
  const bool fewer = std::size_t(r.count) > omega.size();
  if (r.format == "json") {
    Json held_names = Json::array();
    for (std::size_t i = 0; i < model.hub_coordinates.size() && i < model.hub_names.size(); ++i)
      if (std::find(held.begin(), held.end(), model.hub_coordinates[i]) != held.end())
        held_names.push_back(model.hub_names[i]);
    const std::vector<double>& shown = r.exact ? exact : omega;
    std::vector<double> hz;
    for (double w : shown) hz.push_back(w / (2.0 * flexarm::pi));
    Json j;
    j["model"] = model.name;
    j["hub"] = r.hub;
    j["method"] = fe.method;
    j["coordinates"] = long(model.system.n_dofs());
    j["held"] = held_names;
    j["requested"] = r.count;
    j["available"] = long(plan.coordinates);
    j["omega"] = finite_list(shown);
    if (r.exact) j["fe_omega"] = finite_list(omega);
    j["roundoff"] = finite_list(roundoff);
    j["hz"] = finite_list(hz);
    return emit(j, result);
  }
  std::printf("natural modes of %s (%s; %s): %s, %s\n", printable(sc.source).c_str(), model.discretization.c_str(),
              model.name.c_str(), hubs.c_str(), fe.method.c_str());
  if (fewer)
    std::printf("  %zu modes, not the %d asked for by --count: %s\n", omega.size(), r.count,
                plan.method == flexarm::analysis::EigenMethod::lanczos
                    ? "shift-invert Lanczos gives at most one fewer than the free coordinates"
                : model.fe_mesh && model.fe_mesh->basis.size() > 0
                    ? "the modal arm has no more (discretization.modes; all: the full FE arm's)"
                    : "the arm has no more (one per free coordinate)");
  if (r.exact)
    std::printf("  %4s %22s %14s %22s %10s %10s\n", "mode", "exact omega [rad/s]", "f [Hz]", "FE omega [rad/s]",
                "rel. err", "round-off");
  else std::printf("  %4s %22s %14s %10s\n", "mode", "omega [rad/s]", "f [Hz]", "round-off");
  for (std::size_t j = 0; j < omega.size(); ++j) {
    const std::string off = Eigen::Index(j) < fe.rigid ? "rigid" : flexarm::formatted("%.1e", relative[j]);
    if (r.exact)
      std::printf("  %4zu %22.15g %14.8g %22.15g %10.2e %10s\n", j + 1, exact[j], exact[j] / (2.0 * flexarm::pi),
                  omega[j], exact[j] > 0.0 ? (omega[j] - exact[j]) / exact[j] : omega[j] - exact[j], off.c_str());
    else std::printf("  %4zu %22.15g %14.8g %10s\n", j + 1, omega[j], omega[j] / (2.0 * flexarm::pi), off.c_str());
  }
  if (shapes) std::printf("  shapes            %s (%zu stations)\n", printable(shapes->path).c_str(), xs.size());
  return 0;
}


}  // namespace

Json modes_result(const ModesRequest& request)
{
  ModesRequest r = request;
  r.format = "json";
  Json j;
  if (const int code = modes(r, &j); code != 0)
    throw flexarm::WriteError("the mode shapes were not written (exit " + std::to_string(code) + ")");
  return j;
}

Verb add_modes(CLI::App& app)
{
  auto r = std::make_shared<ModesRequest>();
  CLI::App* cmd = app.add_subcommand("modes", "natural frequencies and mode shapes of the arm the config describes");
  add_config_options(*cmd, r->input);
  cmd->add_option("--hub", r->hub,
                  "locked (hub coordinates held) or free (held only where the config's drive is locked or prescribed)")
      ->check(CLI::IsMember({"locked", "free"}))
      ->capture_default_str();
  cmd->add_option("--count", r->count, "how many of the lowest modes")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_flag("--exact", r->exact,
                "also the continuum arm's exact frequencies (counted by Wittrick-Williams), hubs held as the FE's");
  add_format_option(*cmd, r->format);
  cmd->add_option("--method", r->method,
                  "eigensolver: auto (dense up to 1500 free coordinates), dense, or lanczos (sparse shift-invert)")
      ->check(CLI::IsMember({"auto", "dense", "lanczos"}))
      ->capture_default_str();
  CLI::Option* shapes =
      cmd->add_option("--shapes", r->shapes, "write the mode shapes to this CSV (mode,omega,x,<field>)");
  cmd->add_option("--stations", r->stations, "stations of --shapes along the arm (with --shapes only)")
      ->check(CLI::Range(2, 100000))
      ->needs(shapes)
      ->capture_default_str();
  cmd->footer("The model as configured: a modal arm (discretization.modes) gives its basis' modes; "
              "--set discretization.modes=all the full FE arm's.\nEach FE frequency carries a round-off bound "
              "(K's condition grows like N^4): above 1e-6 a warning, above 1e-2 a refusal naming the largest "
              "N (docs/validation.md section 11).");
  return {cmd, [r] { return modes(*r, nullptr); }};
}

}  // namespace flexsim
