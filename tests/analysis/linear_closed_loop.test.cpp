#include "flexarm/analysis/linear_closed_loop.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "flexarm/models/morita2002/closed_forms.hpp"
#include "../support/morita.hpp"

using namespace flexarm;
using test_support::morita_scenario;

TEST_CASE("IDA runs agree with the exact solution of the semi-discrete closed loop", "[analysis][simulate]")
{
  // The integrator's own error, separated from the discretisation's: same N, exact in time.
  for (const char* sensor : {"consistent_reaction", "strain_gauge"}) {
    const auto sc = morita_scenario("pds_step.yaml", {"solver.method=ida", "discretization.modes=all", "discretization.elements=6", "solver.t_end=0.5",
                                                      std::string("sensors.root_moment=") + sensor});
    const auto model = sc.spec->build();
    const analysis::LinearClosedLoop exact(model.system, *model.controller, model.instrument);
    const auto tr = test_support::run(model, sc.simulation);
    const std::size_t t = tr.col("t"), theta = tr.col("theta"), force = tr.col("contact_force"),
                      filtered = tr.col("contact_force_filtered");
    double dtheta = 0, dforce = 0, dfiltered = 0;
    for (const auto& r : tr.rows) {
      const auto e = exact.from_rest(r[t]);
      dtheta = std::max(dtheta, std::abs(r[theta] - exact.read("theta", e)));
      dforce = std::max(dforce, std::abs(r[force] - exact.read("contact_force", e)));
      dfiltered = std::max(dfiltered, std::abs(r[filtered] - e.filtered));
    }
    INFO(sensor << ": max |theta - exact| = " << dtheta << " rad, max |f - exact| = " << dforce
                << " N, filtered " << dfiltered << " N");
    CHECK(dtheta < 1e-7);  // rtol = 1e-8 on θ ~ 0.1 rad, accumulated over ~10^5 steps
    CHECK(dforce < 1e-3);
    CHECK(dfiltered < 1e-4);
  }
}

TEST_CASE("Closed-loop spectrum: stable, and the equilibrium is the desired state", "[analysis]")
{
  for (double ks : {0.0, 5.0}) {
    const auto sc = morita_scenario("pds_step.yaml", {"discretization.modes=all", "discretization.modes=all", "discretization.elements=8", "controller.ks=" + std::to_string(ks)});
    const auto model = sc.spec->build();
    const analysis::LinearClosedLoop lti(model.system, *model.controller);
    double slowest = -1e300, radius = 0;
    double slowest_low = -1e300;  // among the modes below 100 rad/s
    for (const auto& l : lti.eigenvalues()) {
      slowest = std::max(slowest, l.real());
      radius = std::max(radius, std::abs(l));
      if (std::abs(l.imag()) < 100) slowest_low = std::max(slowest_low, l.real());
    }
    INFO("K_s = " << ks << ": largest real part " << slowest << " (spectral radius " << radius
                  << "), among |Im| < 100 rad/s: " << slowest_low);
    // No growing mode beyond the eigensolver's round-off (ε·|λ|max); the high modes barely
    // move the hub, so the hub damper hardly damps them.
    CHECK(slowest <= 1e-12 * radius);
    // The slow torsion-like mode: about 0.2 /s under PDS (DESIGN.md), four times slower under PD.
    CHECK(slowest_low < -0.05);
    const auto& morita = sc.model_as<models::morita2002::Morita2002>();
    const double theta_d = models::morita2002::desired_state(morita.arm, morita.desired_force).theta_d;
    CHECK(lti.read("contact_force", lti.equilibrium()) == Approx(2.0).epsilon(1e-8));
    CHECK(lti.read("theta", lti.equilibrium()) == Approx(theta_d).epsilon(1e-8));
  }
}
