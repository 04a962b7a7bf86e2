#include "flexarm/analysis/statics.hpp"

#include <algorithm>

#include <catch2/catch.hpp>

#include "../support/morita.hpp"

using namespace flexarm;

TEST_CASE("Closed forms (16)-(18) with the paper's Section 5 parameters", "[analysis][statics]")
{
  const auto arm = test_support::morita_arm();
  const auto d = analysis::desired_state(arm, 2.0);
  // By hand: θ_d = L²f/(3EI) + l_z²f/GJ = 0.7225·2/16.29 + 0.0169·2/7.61.
  CHECK(d.theta_d == Approx(0.7225 * 2 / 16.29 + 0.0169 * 2 / 7.61).epsilon(1e-14));
  CHECK(d.theta_d == Approx(0.0931462511).epsilon(1e-9));
  CHECK(d.root_moment_d == Approx(1.7));      // EI w_d''(0) = L f_d
  CHECK(d.torsion_moment_d == Approx(0.26));  // GJ φ_d'(0) = l_z f_d
  // The constraint (4) holds at the desired state.
  CHECK(arm.length * d.theta_d - d.w_tip_d - arm.tip.contact_offset * d.phi_tip_d ==
        Approx(0.0).margin(1e-15));
  // The paper prints θ_d = 0.0693 rad, EIw_d''(0) = 1.76 N·m, GJφ_d'(0) = −0.260 N·m; its
  // formulas give the values above (docs/validation.md discusses the difference).
  CHECK(std::abs(d.theta_d - 0.0693) > 0.02);
}

TEST_CASE("FE static solution equals (16)-(18) at every node for any N", "[analysis][statics]")
{
  const auto arm = test_support::morita_arm();
  const double fd = 2.0;
  const auto d = analysis::desired_state(arm, fd);
  for (int N : {1, 2, 3, 7, 16, 64, 257}) {
    const auto disc = assembly::assemble_morita(arm, N);
    const auto s = analysis::fe_static_solve(disc, fd);
    double worst = 0.0;
    auto rel = [](double a, double b, double scale) { return std::abs(a - b) / scale; };
    for (int i = 1; i <= N; ++i) {
      const double r = disc.dofs.node_position(i);
      worst = std::max(worst, rel(s.q[disc.dofs.w(i)], d.w(r), d.w_tip_d));
      worst = std::max(worst, rel(s.q[disc.dofs.slope(i)], d.slope(r), d.slope(arm.length)));
      worst = std::max(worst, rel(s.q[disc.dofs.phi(i)], d.phi(r), d.phi_tip_d));
    }
    worst = std::max(worst, rel(s.theta, d.theta_d, d.theta_d));
    worst = std::max(worst, rel(s.hub_torque, d.root_moment_d, d.root_moment_d));
    worst = std::max(worst, rel(s.root_moment_gauge, d.root_moment_d, d.root_moment_d));
    worst = std::max(worst, rel(s.torsion_moment, d.torsion_moment_d, d.torsion_moment_d));
    INFO("N = " << N << ": largest relative nodal error " << worst);
    CHECK(worst <= 1e-10);
  }
}
