#include "flexarm/models/morita2002/closed_forms.hpp"

#include <algorithm>

#include <catch2/catch.hpp>

#include "flexarm/analysis/statics.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "../../support/morita.hpp"

using namespace flexarm;
using namespace flexarm::models::morita2002;

TEST_CASE("Closed forms (16)-(18) with the paper's Section 5 parameters", "[models][morita2002][closed_forms]")
{
  const auto arm = test_support::morita_arm();
  const auto d = desired_state(arm, 2.0);
  // By hand: θ_d = L²f/(3EI) + l_z²f/GJ = 0.7225·2/16.29 + 0.0169·2/7.61.
  CHECK(d.theta_d == Approx(0.7225 * 2 / 16.29 + 0.0169 * 2 / 7.61).epsilon(1e-14));
  CHECK(d.theta_d == Approx(0.0931462511).epsilon(1e-9));
  CHECK(d.root_moment_d == Approx(1.7));      // EI w_d''(0) = L f_d
  CHECK(d.torsion_moment_d == Approx(0.26));  // GJ φ_d'(0) = l_z f_d
  // The constraint (4) holds at the desired state.
  CHECK(arm.length * d.theta_d - d.w_tip_d - arm.tip.contact_offset * d.phi_tip_d == Approx(0.0).margin(1e-15));
  // The paper prints θ_d = 0.0693 rad, EIw_d''(0) = 1.76 N·m, GJφ_d'(0) = −0.260 N·m; its
  // formulas give the values above (docs/validation.md discusses the difference).
}

TEST_CASE("FE static solution equals (16)-(18) at every node for any N", "[models][morita2002][closed_forms]")
{
  const auto arm = test_support::morita_arm();
  const double fd = 2.0;
  const auto d = desired_state(arm, fd);
  for (int N : {1, 2, 3, 7, 16, 64, 257}) {
    const auto disc = assemble_morita(arm, N);
    const auto& S = disc.system;
    const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(1, -fd);
    const auto s = analysis::static_solve(S, lambda, {S.actuator("hub_torque")});
    const double theta = s.read(S.reading("theta").functional, lambda);
    const double gauge = s.read(S.reading("root_moment_gauge").functional, lambda);
    const double torsion = s.read(S.reading("torsion_moment").functional, lambda);
    double worst = 0.0;
    auto rel = [](double a, double b, double scale) { return std::abs(a - b) / scale; };
    for (int i = 1; i <= N; ++i) {
      const double r = disc.dofs.node_position(i);
      worst = std::max(worst, rel(s.q[disc.dofs.w(i)], d.w(r), d.w_tip_d));
      worst = std::max(worst, rel(s.q[disc.dofs.slope(i)], d.slope(r), d.slope(arm.length)));
      worst = std::max(worst, rel(s.q[disc.dofs.twist(i)], d.phi(r), d.phi_tip_d));
    }
    worst = std::max(worst, rel(theta, d.theta_d, d.theta_d));
    worst = std::max(worst, rel(s.u[0], d.root_moment_d, d.root_moment_d));
    worst = std::max(worst, rel(gauge, d.root_moment_d, d.root_moment_d));
    worst = std::max(worst, rel(torsion, d.torsion_moment_d, d.torsion_moment_d));
    INFO("N = " << N << ": largest relative nodal error " << worst);
    CHECK(worst <= 1e-10);
  }
}

TEST_CASE("equilibrium compares the root moment at the root, wherever the gauge is",
          "[models][morita2002][closed_forms]")
{
  // EI w_d'' is linear, so a gauge at r_g reads L − r_g times f_d; the closed form (16)–(18)
  // gives the root value L f_d, and so must the FE column beside it.
  for (double rg : {0.0, 0.4, 0.85}) {
    Morita2002 spec;
    spec.sensors.gauge_position = rg;
    spec.root_moment = models::LoadSensor::strain_gauge;
    spec.discretization.elements = 5;
    const auto model = spec.build();
    for (const auto& row : model.equilibrium) {
      INFO("r_g = " << rg << ": " << row.key << " closed form " << row.closed_form << ", FE " << row.fe);
      CHECK(row.fe == Approx(row.closed_form).epsilon(1e-12));
    }
    const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(1, -spec.desired_force);
    analysis::StaticSolution fe{model.q_static, model.u_static};
    CHECK(fe.read(model.system.reading("root_moment_gauge").functional, lambda) ==
          Approx((spec.arm.length - rg) * spec.desired_force).epsilon(1e-12).margin(1e-12));
  }
}
