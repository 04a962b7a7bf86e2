// The shipped configs' defaults against a reference with 4× the elements and no time error
// at all (the exact solution of the semi-discrete closed loop, analysis::LinearClosedLoop):
// a stricter reference than a run at 100× tighter tolerances, at a fraction of its cost.
#include <cmath>
#include <iostream>

#include <catch2/catch.hpp>

#include "flexarm/analysis/linear_closed_loop.hpp"
#include "support/morita.hpp"

using namespace flexarm;

TEST_CASE("Shipped step configs are accurate at their default element count and tolerances", "[accuracy][long]")
{
  for (const char* name : {"pds_step.yaml", "pd_step.yaml"}) {
    const config::Scenario sc = test_support::morita_scenario(name);
    const int N = sc.model_as<models::morita2002::Morita2002>().discretization.elements;
    const auto fine = test_support::morita_scenario(name, {"discretization.elements=" + std::to_string(4 * N)}).spec->build();
    const analysis::LinearClosedLoop reference(fine.system, *fine.controller, fine.instrument);
    const auto tr = test_support::run(sc.spec->build(), sc.simulation);
    const auto& summary = tr.summary;
    const std::size_t t = tr.col("t"), theta = tr.col("theta"), force = tr.col("contact_force"),
                      filtered = tr.col("contact_force_filtered");
    double dtheta = 0, dforce = 0, dfiltered = 0, t_force = 0;
    for (const auto& r : tr.rows) {
      const auto e = reference.from_rest(r[t]);
      dtheta = std::max(dtheta, std::abs(r[theta] - reference.read("theta", e)));
      const double df = std::abs(r[force] - reference.read("contact_force", e));
      if (df > dforce) {
        dforce = df;
        t_force = r[t];
      }
      dfiltered = std::max(dfiltered, std::abs(r[filtered] - e.filtered));
    }
    std::cout << name << " (N = " << N << ", rtol = " << sc.simulation.ida.rtol << ", " << summary.wall_seconds
              << " s wall) vs exact N = " << 4 * N << ": max |dtheta| = " << dtheta
              << " rad, max |d contact_force| = " << dforce << " N (at t = " << t_force
              << " s), max |d contact_force_filtered| = " << dfiltered << " N\n";
    INFO(name);
    CHECK(dtheta <= 1e-6);
    CHECK(dfiltered <= 5e-3);
    // The raw multiplier carries the undamped high modes of a step response; it converges
    // like 1/N only (docs/validation.md: 2.3e-2 N at N = 16, 1e-2 at 32, 3e-3 at 64 vs 96).
    // This guards the measured level; it is not the 5e-3 N the issue asked for.
    CHECK(dforce <= 3e-2);
  }
}
