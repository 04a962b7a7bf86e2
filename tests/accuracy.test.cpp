// The shipped step configs at their defaults (a modal arm of N elements, exact propagation)
// against the full FE arm with 4N elements, also propagated exactly: the discretisation's
// error alone, at every output row. The same for method ida at the shipped tolerances.
#include <cmath>
#include <iostream>

#include <catch2/catch.hpp>

#include "flexarm/config/load_scenario.hpp"
#include "support/morita.hpp"

using namespace flexarm;
using test_support::Trace;

namespace {

struct Errors {
  double theta = 0, force = 0, filtered = 0, t_force = 0;
};

Errors against(const Trace& run, const Trace& reference)
{
  REQUIRE(run.rows.size() == reference.rows.size());
  const std::size_t t = run.col("t"), theta = run.col("theta"), force = run.col("contact_force"),
                    filtered = run.col("contact_force_filtered");
  Errors e;
  for (std::size_t k = 0; k < run.rows.size(); ++k) {
    const auto &r = run.rows[k], &x = reference.rows[k];
    REQUIRE(r[t] == x[t]);
    e.theta = std::max(e.theta, std::abs(r[theta] - x[theta]));
    if (std::abs(r[force] - x[force]) > e.force) {
      e.force = std::abs(r[force] - x[force]);
      e.t_force = r[t];
    }
    e.filtered = std::max(e.filtered, std::abs(r[filtered] - x[filtered]));
  }
  return e;
}

}  // namespace

TEST_CASE("Shipped step configs agree with 4x the elements at every row", "[accuracy][long]")
{
  for (const char* name : {"pds_step.yaml", "pd_step.yaml"}) {
    const config::Scenario sc = test_support::morita_scenario(name);
    const auto& morita = sc.model_as<models::morita2002::Morita2002>();
    const int N = morita.discretization.elements;
    const Trace reference = test_support::run_morita(
        name, {"discretization.modes=all", "discretization.elements=" + std::to_string(4 * N), "solver.method=exact"});
    const Trace shipped = test_support::run(sc.spec->build(), sc.simulation);
    const Trace ida = test_support::run_morita(name, {"solver.method=ida"});
    const Errors e = against(shipped, reference), i = against(ida, reference);
    std::cout << name << " (N = " << N << ", " << morita.discretization.modes << " modes, " << shipped.summary.method
              << ") vs the full arm with N = " << 4 * N << ": max |dtheta| = " << e.theta
              << " rad, max |d contact_force| = " << e.force << " N (at t = " << e.t_force
              << " s), max |d contact_force_filtered| = " << e.filtered << " N; method ida (rtol "
              << sc.simulation.ida.rtol << ", " << ida.summary.stats.steps << " steps): " << i.theta << " rad, "
              << i.force << " N, " << i.filtered << " N\n";
    INFO(name);
    CHECK(shipped.summary.method == "exact");
    // docs/validation.md §5: the raw multiplier carries every mode a step excites and
    // converges like 1/N (2.3e-2 N at N = 16, 1.0e-2 at 32, 3.5e-3 at 64 for the full arm).
    CHECK(e.force <= 5e-3);
    CHECK(e.theta <= 1e-6);
    CHECK(e.filtered <= 5e-3);
    // IDA at the shipped tolerances: the accuracy the issue asked of it.
    CHECK(i.theta <= 1e-6);
    CHECK(i.filtered <= 5e-3);
  }
}

TEST_CASE("The shipped Endo step agrees with 4x the elements at every row", "[accuracy][long][endo]")
{
  // data/endo/step.yaml (64 elements on 16 modes, exact) against the full arm with 256
  // elements, exact: the target is s and θ within 1e-6 at every row.
  const std::string config = std::string(FLEXARM_DATA_DIR) + "/endo/step.yaml";
  const config::Scenario sc = config::load_scenario(config);
  const config::Scenario fine =
      config::load_scenario(config, {"discretization.modes=all", "discretization.elements=256", "solver.method=exact"});
  const Trace shipped = test_support::run(sc.spec->build(), sc.simulation);
  const Trace reference = test_support::run(fine.spec->build(), fine.simulation);
  REQUIRE(shipped.rows.size() == reference.rows.size());
  const double ds = test_support::max_difference(shipped, reference, "s");
  const double dtheta = test_support::max_difference(shipped, reference, "theta");
  const double dforce = test_support::max_difference(shipped, reference, "contact_force");
  const double dfiltered = test_support::max_difference(shipped, reference, "contact_force_filtered");
  std::cout << "endo step.yaml (" << shipped.summary.method << ", " << shipped.summary.wall_seconds
            << " s) vs 256 full elements: max |ds| = " << ds << " m, |dtheta| = " << dtheta
            << " rad, |d contact_force| = " << dforce << " N, |d contact_force_filtered| = " << dfiltered << " N\n";
  CHECK(shipped.summary.method == "exact");
  CHECK(ds <= 1e-6);
  CHECK(dtheta <= 1e-6);
  // The raw force rings at kHz with ζ ~ 1e-5 (docs/validation.md §9): its phase drifts with
  // any change of the model, so only the low-passed force is compared row by row.
  CHECK(dfiltered <= 1e-2);
}
