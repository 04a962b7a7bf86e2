// Convergence versus element count, for both papers and every element type: static errors
// against the closed forms, the first 8 hub-locked frequencies against the exact roots
// (Wittrick–Williams) with observed orders, the closed-loop eigenvalues against the exact
// closed-loop poles, trace errors of the shipped step runs against the continuum's exact
// response (flexsim reference), and the cost of each run.
// Writes <out>/<case>.csv and <out>/summary.json; bench/plot_convergence.py draws them and
// docs/accuracy.md reads them.
//
//   build/bench/flexarm_convergence [--max-n 512] [--trace-max-n 128] [--reference-frequency W]
//                                   [--out bench/results/convergence]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flexarm/analysis/closed_loop_spectrum.hpp"
#include "flexarm/analysis/continuum.hpp"
#include "flexarm/analysis/modes.hpp"
#include "flexarm/analysis/reference.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/scenario_runner.hpp"

using namespace flexarm;

namespace {

constexpr int n_modes = 8;
constexpr int n_closed_loop = 6;  ///< closed-loop eigenvalues compared (smallest |im|)

struct Case {
  std::string name;    ///< CSV file stem
  std::string config;  ///< under data/
  std::vector<std::string> sets;
  std::string element;  ///< for the plot legend
};

struct Row {
  int n = 0;
  long coordinates = 0;
  double static_error = NAN;
  std::vector<double> omega_error = std::vector<double>(n_modes, NAN);
  double abscissa = NAN;
  std::vector<std::complex<double>> closed_loop;
  std::vector<double> closed_loop_error;  ///< relative distance of each to the nearest exact closed-loop pole
  double theta_error = NAN, s_error = NAN, force_error = NAN, filtered_error = NAN;
  double wall = NAN;
  long rows = 0;
  std::vector<std::vector<double>> trace;  ///< kept for the finest run only
  std::vector<std::string> columns;
};

double column_error(const Row& a, const Row& ref, const std::string& name)
{
  const auto ia = std::find(a.columns.begin(), a.columns.end(), name),
             ir = std::find(ref.columns.begin(), ref.columns.end(), name);
  if (ia == a.columns.end() || ir == ref.columns.end()) return NAN;
  const std::size_t ca = std::size_t(ia - a.columns.begin()), cr = std::size_t(ir - ref.columns.begin());
  double worst = 0.0;
  for (std::size_t k = 0; k < a.trace.size() && k < ref.trace.size(); ++k)
    worst = std::max(worst, std::abs(a.trace[k][ca] - ref.trace[k][cr]));
  return worst;
}

/// The continuum closed loop's exact response (flexsim reference) and poles for a case, once.
struct Exact {
  Row trace;                                             ///< its columns (and their `_error`) and rows
  std::vector<std::complex<double>> poles;               ///< upper half plane, with the instrument's
  std::vector<std::pair<std::string, double>> estimate;  ///< largest error estimate after 0.1 s
};

Exact exact_of(const Case& c, double t_end, double frequency)
{
  std::vector<std::string> sets = c.sets;
  sets.push_back("solver.t_end=" + std::to_string(t_end));
  const config::Scenario sc = config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/" + c.config, sets);
  const models::BuiltModel model = sc.spec->build();
  analysis::ReferenceOptions o;
  o.frequency = frequency;
  Exact e;
  const analysis::ReferenceTrace rt = analysis::reference(
      model, sc.simulation, o,
      [&](const analysis::ReferenceTrace&, const std::vector<double>& r) { e.trace.trace.push_back(r); });
  e.trace.columns = rt.header;
  e.poles = rt.poles.poles;  // the series' own, searched once
  if (model.instrument.bandwidth > 0.0) e.poles.push_back(model.instrument.pole());
  const std::size_t n = rt.units.size();
  for (const char* name : {"theta", "s", "contact_force", "contact_force_filtered"})
    for (std::size_t j = 1; j <= n; ++j)
      if (rt.header[j] == name) {
        double worst = 0.0;
        for (const auto& r : e.trace.trace)
          if (r[0] >= 0.1) worst = std::max(worst, r[n + j]);
        e.estimate.emplace_back(name, worst);
      }
  return e;
}

std::vector<Row> sweep(const Case& c, int max_n, int trace_max_n, double t_end, const Exact& exact_response)
{
  std::vector<Row> rows;
  std::vector<double> exact;
  for (int N = 1; N <= max_n; N *= 2) {
    std::vector<std::string> sets = c.sets;
    sets.push_back("discretization.elements=" + std::to_string(N));
    sets.push_back("solver.t_end=" + std::to_string(t_end));
    config::Scenario sc;
    models::BuiltModel model;
    try {
      sc = config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/" + c.config, sets);
      model = sc.spec->build();
    } catch (const ConfigError&) {
      continue;  // e.g. more modes than a coarse mesh has
    }
    Row r;
    r.n = N;
    r.coordinates = long(model.system.n_dofs());
    for (const auto& e : model.equilibrium)
      r.static_error = std::max(std::isnan(r.static_error) ? 0.0 : r.static_error,
                                std::abs(e.fe - e.closed_form) / std::max(std::abs(e.closed_form), 1e-300));
    if (model.continuum) {
      const auto fe = analysis::natural_modes(model.system, model.hub_coordinates, n_modes);
      if (exact.empty()) exact = model.continuum->natural_frequencies(model.hub_coordinates, n_modes);  // hubs locked
      for (Eigen::Index i = 0; i < fe.omega.size() && i < n_modes; ++i)
        r.omega_error[std::size_t(i)] = fe.omega[i] / exact[std::size_t(i)] - 1;
    }
    const bool dense_ok = 2 * model.system.n_dofs() <= 2200;
    if (dense_ok) {
      const auto spectrum = analysis::closed_loop_spectrum(model.system, *model.controller, model.instrument);
      const auto& cl = spectrum.eigenvalues;
      r.abscissa = spectrum.abscissa;
      r.closed_loop.assign(cl.begin(), cl.begin() + std::min<std::ptrdiff_t>(n_closed_loop, std::ptrdiff_t(cl.size())));
      for (const auto& l : r.closed_loop) {
        double nearest = INFINITY;
        for (const auto& p : exact_response.poles) nearest = std::min(nearest, std::abs(l - p) / std::abs(p));
        r.closed_loop_error.push_back(nearest);
      }
    }
    if (N <= trace_max_n || model.system.n_dofs() <= 100) {  // a modal arm runs at any N
      r.columns = trace::header(model.columns);
      const auto start = std::chrono::steady_clock::now();
      const trace::RunSummary summary =
          run_model(model, sc.simulation, [&](const std::vector<double>& row) { r.trace.push_back(row); });
      r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      r.rows = summary.rows;
    }
    std::fprintf(stderr, "  %-28s N = %4d: %ld coordinates, static %.1e, omega_1 %.1e, wall %.3f s\n", c.name.c_str(),
                 N, r.coordinates, r.static_error, r.omega_error[0], r.wall);
    rows.push_back(std::move(r));
  }
  // Traces against the continuum's exact response (flexsim reference).
  const Row* ref = &exact_response.trace;
  for (auto& r : rows) {
    if (r.trace.empty()) continue;
    r.theta_error = column_error(r, *ref, "theta");
    r.s_error = column_error(r, *ref, "s");
    r.force_error = column_error(r, *ref, "contact_force");
    r.filtered_error = column_error(r, *ref, "contact_force_filtered");
  }
  return rows;
}

void write_csv(const std::filesystem::path& path, const std::vector<Row>& rows)
{
  std::ofstream out(path);
  out << "N,coordinates,static_error";
  for (int i = 1; i <= n_modes; ++i) out << ",omega" << i << "_error";
  out << ",spectral_abscissa";
  for (int i = 1; i <= n_closed_loop; ++i) out << ",cl" << i << "_re,cl" << i << "_im";
  out << ",theta_error,s_error,contact_force_error,contact_force_filtered_error,wall_s,rows";
  for (int i = 1; i <= n_closed_loop; ++i) out << ",cl" << i << "_error";
  out << "\n";
  out.precision(10);
  for (const auto& r : rows) {
    out << r.n << "," << r.coordinates << "," << r.static_error;
    for (double e : r.omega_error) out << "," << e;
    out << "," << r.abscissa;
    for (int i = 0; i < n_closed_loop; ++i) {
      if (std::size_t(i) < r.closed_loop.size())
        out << "," << r.closed_loop[std::size_t(i)].real() << "," << r.closed_loop[std::size_t(i)].imag();
      else out << ",nan,nan";
    }
    out << "," << r.theta_error << "," << r.s_error << "," << r.force_error << "," << r.filtered_error << "," << r.wall
        << "," << r.rows;
    for (int i = 0; i < n_closed_loop; ++i)
      out << "," << (std::size_t(i) < r.closed_loop_error.size() ? r.closed_loop_error[std::size_t(i)] : NAN);
    out << "\n";
  }
}

}  // namespace

int main(int argc, char** argv)
{
  int max_n = 512, trace_max_n = 128;
  double t_end = 5.0, reference_frequency = 0.0;
  std::filesystem::path out = "bench/results/convergence";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--max-n") max_n = std::atoi(value.c_str());
    else if (key == "--trace-max-n") trace_max_n = std::atoi(value.c_str());
    else if (key == "--t-end") t_end = std::atof(value.c_str());
    else if (key == "--reference-frequency") reference_frequency = std::atof(value.c_str());
    else if (key == "--out") out = value;
    else {
      std::fprintf(stderr,
                   "usage: flexarm_convergence [--max-n N] [--trace-max-n N] [--t-end T] [--reference-frequency W] "
                   "[--out DIR]\n");
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  const std::vector<Case> cases = {
      {"morita_hermite_quadratic",
       "morita2002/pds_step.yaml",
       {"discretization.modes=all"},
       "Hermite EB, quadratic torsion"},
      {"morita_hermite_linear",
       "morita2002/pds_step.yaml",
       {"discretization.modes=all", "discretization.torsion_element=linear"},
       "Hermite EB, linear torsion"},
      {"morita_modal_16", "morita2002/pds_step.yaml", {"discretization.modes=16"}, "Hermite EB, modal arm (16 modes)"},
      {"endo_timoshenko_exact",
       "endo/step.yaml",
       {"discretization.modes=all", "discretization.timoshenko_element=exact"},
       "Timoshenko, exact element"},
      {"endo_timoshenko_linear",
       "endo/step.yaml",
       {"discretization.modes=all", "discretization.timoshenko_element=linear"},
       "Timoshenko, linear element"},
      {"endo_modal_16", "endo/step.yaml", {"discretization.modes=16"}, "Timoshenko exact, modal arm (16 modes)"},
  };
  std::ofstream summary(out / "summary.json");
  summary << "{\n  \"max_n\": " << max_n << ",\n  \"trace_max_n\": " << trace_max_n << ",\n  \"t_end\": " << t_end
          << ",\n  \"cases\": [\n";
  for (std::size_t k = 0; k < cases.size(); ++k) {
    Exact exact;
    try {
      exact = exact_of(cases[k], t_end, reference_frequency);
    } catch (const Error& e) {  // e.g. a --reference-frequency without a pole in its last octave for this case
      std::fprintf(stderr, "flexarm_convergence: %s: %s\n", cases[k].name.c_str(), e.what());
      return 2;
    }
    const auto rows = sweep(cases[k], max_n, trace_max_n, t_end, exact);
    write_csv(out / (cases[k].name + ".csv"), rows);
    summary << "    {\"name\": \"" << cases[k].name << "\", \"element\": \"" << cases[k].element
            << "\", \"config\": \"data/" << cases[k].config << "\", \"rows\": " << rows.size()
            << ", \"exact_poles\": " << exact.poles.size() << ", \"reference_error_estimate\": {";
    for (std::size_t j = 0; j < exact.estimate.size(); ++j)
      summary << (j ? ", " : "") << "\"" << exact.estimate[j].first << "\": " << exact.estimate[j].second;
    summary << "}}" << (k + 1 < cases.size() ? "," : "") << "\n";
  }
  summary << "  ]\n}\n";
  std::printf("results in %s\n", out.string().c_str());
  return 0;
}
