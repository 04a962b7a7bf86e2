#include "flexarm/resource_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <sys/resource.h>
#include <unistd.h>

#include "flexarm/error.hpp"
#include "flexarm/simulate.hpp"
#include "flexarm/trace/columns.hpp"

namespace flexarm {

namespace {


}  // namespace

double memory_limit()
{
  double limit = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
  for (const char* file : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(file);
    double value = 0.0;
    if (in >> value && value > 0.0) limit = std::min(limit, value);  // "max" reads as no number
  }
  for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    struct rlimit r {};
    if (::getrlimit(resource, &r) == 0 && r.rlim_cur != RLIM_INFINITY) limit = std::min(limit, double(r.rlim_cur));
  }
  return limit;
}

std::string format_bytes(double b)
{
  const char* unit[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int i = 0;
  while (b >= 1000.0 && i < 6) {
    b /= 1000.0;
    ++i;
  }
  return formatted((b >= 100 && b < 1e6) || i == 0 ? "%.0f" : "%.3g", b) + " " + unit[i];  // 1e+12 EB, not 13 digits
}

std::string format_duration(double s)
{
  if (s < 1.0) return "under a second";
  if (s < 90.0) return formatted("about %.0f s", s);
  if (s < 5400.0) return formatted("about %.0f min", s / 60.0);
  if (s < 2.0 * 86400.0) return formatted("about %.0f h", s / 3600.0);
  return formatted("about %.3g days", s / 86400.0);
}

namespace {

/// The program, libraries and the model's own matrices for small N [bytes].
constexpr double base_bytes = 64e6;
/// Dense O(n³) work (a generalised symmetric eigensolver, the closed loop's matrix
/// exponential and its reductions): measured CPU seconds per n³ (190 s at n = 3202, 2.4 s
/// at 802).
constexpr double dense_seconds_per_n3 = 6e-9;

/// The memory, and what it says, for a refusal.
[[noreturn]] void refuse_memory(const std::string& what, double needed, double limit, const std::string& advice)
{
  throw ConfigError(what + " needs about " + format_bytes(needed) + " of memory, more than this machine allows (" +
                    format_bytes(limit) + ", less a tenth): " + advice);
}

}  // namespace

BuildEstimate estimate_build(const models::ModelSize& size)
{
  BuildEstimate e;
  // Measured at N = 2·10⁴ and 10⁵ of each shipped arm: 2.9 to 3.6 kB of address space (a
  // third of it resident) and 3 to 4 µs of CPU per FE coordinate (triplets, the sparse
  // matrices, the static solve's factors, the readings).
  const double n = double(size.fe_coordinates);
  e.memory_bytes = base_bytes + 4000.0 * n;
  e.seconds = 4e-6 * n;
  if (size.modes > 0) {
    const double ni = double(size.interior), k = double(size.modes), basis = double(size.coordinates);
    if (ni <= 200 || 3 * k + 40 >= ni) {
      // The dense generalised eigensolver on the interior: K, M, the eigenvectors, workspace.
      e.memory_bytes += 5.0 * 8.0 * ni * ni;
      e.seconds += dense_seconds_per_n3 * ni * ni * ni;
    } else {
      // Shift-invert Lanczos: ncv = 2k + 1 Lanczos vectors, the modes, the basis and K·X.
      const double ncv = std::max(2 * k + 1, k + 20);
      e.memory_bytes += 8.0 * ni * (ncv + 2 * k + basis);
      // CPU measured on Morita's arm: 1.5 s (interior 10⁴, k = 100), 3.5 s (2·10⁴, 100),
      // 10.5 s (2·10⁴, 200), 15.4 s (8·10⁴, 100): about n^1.1 k^1.6.
      e.seconds += 3.5 * std::pow(ni / 2e4, 1.1) * std::pow(k / 100.0, 1.6);
    }
  }
  return e;
}

BuildEstimate check_build(const models::ModelSize& size, const std::string& where)
{
  const BuildEstimate e = estimate_build(size);
  const double limit = memory_limit();
  if (e.memory_bytes > 0.9 * limit)
    refuse_memory(where + ": building the model (" + std::to_string(size.fe_coordinates) + " FE coordinates" +
                      (size.modes > 0 ? ", " + std::to_string(size.modes) + " modes" : std::string()) + ")",
                  e.memory_bytes, limit,
                  size.modes > 0 ? "use fewer discretization.elements or discretization.modes"
                                 : "use fewer discretization.elements");
  return e;
}

RunEstimate estimate_run(const models::ModelSize& size, const SimulationOptions& options)
{
  RunEstimate e;
  // A continuous law through a saturation or along a trajectory is not LTI (a sampled one is,
  // between its samples).
  bool saturates = false;
  for (const auto& l : options.actuator_limits) saturates = saturates || l.saturates();
  const bool exact_applies = size.exact_applies &&
                             (options.sampling.active() || !(saturates || options.reference.varies()));
  e.method = options.method == Method::automatic ? (exact_applies ? Method::exact : Method::ida) : options.method;
  e.rows = output_rows(options.t_end, options.output_interval);
  e.trace_bytes = double(e.rows) * 25.0 * 24.0;
  const double n_dofs = double(size.coordinates), n_c = double(size.constraints);
  const double filter = double(size.filter_states);
  if (e.method == Method::exact) {
    // Dense: M, K, the reduction's bases, A, the augmented matrix and its exponential's
    // workspace: measured 11.6·8n² bytes at n = 1602 and 3202 (N = 200, 400).
    const double n = 2.0 * (n_dofs - n_c) + filter;
    e.states = Eigen::Index(n);
    e.memory_bytes = base_bytes + 13.0 * 8.0 * n * n;
    e.setup_seconds = dense_seconds_per_n3 * n * n * n;
  } else {
    const double n = 2.0 * n_dofs + 2.0 * n_c + filter + double(size.controller_states) + double(size.actuators.size());
    e.states = Eigen::Index(n);
    // Measured on Morita's arm: 2.0 and 2.3 bytes per n_dofs² at N = 500 and 1000 (the
    // factors of the hub-coupled iteration matrix fill in), plus vectors of the BDF history.
    e.memory_bytes = base_bytes + 3.0 * n_dofs * n_dofs + 30.0 * 8.0 * n;
  }
  e.memory_limit = memory_limit();
  return e;
}

models::ModelSize size_of(const models::BuiltModel& model)
{
  models::ModelSize s;
  s.coordinates = long(model.system.n_dofs());
  s.fe_coordinates = s.coordinates;
  s.constraints = long(model.system.n_constraints());
  for (const auto& a : model.system.actuators) s.actuators.push_back(a.name);
  s.filter_states = model.instrument.bandwidth > 0.0 ? 2 : 0;
  s.controller_states = long(model.controller->n_states());
  s.exact_applies = propagates_exactly(*model.controller) && motions_propagate_exactly(model.system);
  return s;
}

RunEstimate estimate_run(const models::BuiltModel& model, const SimulationOptions& options)
{
  RunEstimate e = estimate_run(size_of(model), options);
  e.trace_bytes = double(e.rows) * double(trace::header(model.columns).size()) * 24.0;
  return e;
}

RunEstimate check_resources(const models::ModelSize& size, const SimulationOptions& options)
{
  const RunEstimate e = estimate_run(size, options);
  if (e.memory_bytes > 0.9 * e.memory_limit)
    refuse_memory(std::string("the run (") + method_name(e.method) + ", " + std::to_string(e.states) + " states)",
                  e.memory_bytes, e.memory_limit,
                  std::string("use fewer discretization.elements, a modal arm (discretization.modes)") +
                      (e.method == Method::exact ? ", or solver.method: ida" : ""));
  return e;
}

RunEstimate check_resources(const models::BuiltModel& model, const SimulationOptions& options)
{
  (void)check_resources(size_of(model), options);
  return estimate_run(model, options);
}

}  // namespace flexarm
