#include "flexarm/models/morita2002/discretization.hpp"

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "../../support/locked_hub.hpp"
#include "../../support/morita.hpp"

using flexarm::models::morita2002::assemble_morita;

TEST_CASE("Assembled M is symmetric positive definite and K has only the motor's null space",
          "[models][morita2002][discretization]")
{
  const auto arm = test_support::morita_arm();
  for (int N : {1, 2, 5, 12}) {
    const auto d = assemble_morita(arm, N);
    const Eigen::MatrixXd M(d.system.M), K(d.system.K);
    INFO("N = " << N);
    CHECK((M - M.transpose()).norm() < 1e-14 * M.norm());
    CHECK((K - K.transpose()).norm() < 1e-14 * K.norm());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> em(M), ek(K);
    CHECK(em.eigenvalues()(0) > 0.0);
    // Root clamped: only the rigid motor rotation θ costs no strain energy.
    const double kmax = ek.eigenvalues().maxCoeff();
    CHECK(std::abs(ek.eigenvalues()(0)) < 1e-12 * kmax);
    CHECK(ek.eigenvalues()(1) > 1e-8 * kmax);
    CHECK(std::abs(ek.eigenvectors()(0, 0)) == Approx(1.0));
  }
}

TEST_CASE("Assembled M reproduces the kinetic energy (5) of an exactly representable motion",
          "[models][morita2002][discretization]")
{
  // θ̇ = 1, ẇ(r) = a r² + b r³, φ̇(r) = c r: all lie in the element spaces, so vᵀMv/2 must
  // equal T of eq. (5) integrated by hand:
  //   T_arm = ½ρ∫₀ᴸ(r − a r² − b r³)² dr + ½ρκ²c²L³/3,
  //   T_tip = ½m(L − ẇ_E − e_z cL)² + ½J_x c²L²,  T_motor = ½J_m.
  const auto arm = test_support::morita_arm();
  const double a = 0.7, b = -0.4, c = 0.9, L = arm.length;
  const double rho = arm.mass_per_length, ez = arm.tip.com_offset;
  const double integral = L * L * L / 3 + a * a * std::pow(L, 5) / 5 + b * b * std::pow(L, 7) / 7 -
                          2 * a * std::pow(L, 4) / 4 - 2 * b * std::pow(L, 5) / 5 + 2 * a * b * std::pow(L, 6) / 6;
  const double wE = a * L * L + b * L * L * L;
  const double T = 0.5 * arm.motor_inertia + 0.5 * rho * integral +
                   0.5 * arm.torsional_inertia_per_length * c * c * L * L * L / 3 +
                   0.5 * arm.tip.mass * std::pow(L - wE - ez * c * L, 2) + 0.5 * arm.tip.inertia_x * c * c * L * L;
  for (auto torsion :
       {flexarm::models::morita2002::TorsionElement::linear, flexarm::models::morita2002::TorsionElement::quadratic})
    for (int N : {1, 3, 8}) {
      const auto d = assemble_morita(arm, {N, torsion});
      Eigen::VectorXd v = Eigen::VectorXd::Zero(d.dofs.n_dofs());
      v[d.dofs.theta()] = 1.0;
      for (int i = 1; i <= N; ++i) {
        const double r = d.dofs.node_position(i);
        v[d.dofs.w(i)] = a * r * r + b * r * r * r;
        v[d.dofs.slope(i)] = 2 * a * r + 3 * b * r * r;
        v[d.dofs.twist(i)] = c * r;
        if (d.dofs.twist_mid(i - 1) >= 0) v[d.dofs.twist_mid(i - 1)] = c * (r - 0.5 * d.dofs.element_length());
      }
      INFO("N = " << N);
      CHECK(0.5 * v.dot(d.system.M * v) == Approx(T).epsilon(1e-13));
    }
}

TEST_CASE("Contact row and sensors follow the paper's conventions", "[models][morita2002][discretization]")
{
  const auto arm = test_support::morita_arm();
  const auto d = assemble_morita(arm, 4);
  const Eigen::MatrixXd G(d.system.G);
  CHECK(G(0, d.dofs.theta()) == Approx(arm.length));
  CHECK(G(0, d.dofs.w(4)) == Approx(-1.0));
  CHECK(G(0, d.dofs.twist(4)) == Approx(-arm.tip.contact_offset));
  CHECK(G.cwiseAbs().sum() == Approx(arm.length + 1.0 + arm.tip.contact_offset));
  CHECK(d.system.B(d.dofs.theta(), 0) == 1.0);
  CHECK(d.system.B.cwiseAbs().sum() == 1.0);
  REQUIRE(d.system.actuators.size() == 1);
  CHECK(d.system.actuators[0].name == "hub_torque");
  // Every reading of docs/trace.md is declared once, and reads what its name says.
  for (const char* name : {"theta", "theta_dot", "contact_force", "root_moment_gauge", "root_moment_reaction",
                           "torsion_moment", "w_tip", "rotation_tip", "phi_tip"}) {
    INFO(name);
    CHECK(d.system.find_reading(name) >= 0);
  }
  CHECK(d.system.readings.size() == 9);
  const auto& w_tip = d.system.reading("w_tip").functional.terms;
  REQUIRE(w_tip.size() == 1);
  CHECK(w_tip[0].index == d.dofs.w(4));
  const auto& force = d.system.reading("contact_force").functional.terms;
  REQUIRE(force.size() == 1);
  CHECK((force[0].part == flexarm::dae::Part::multiplier && force[0].coefficient == -1.0));
  CHECK_THROWS_AS(d.system.reading("root_moment"), flexarm::ConfigError);  // no alias: the controller chooses
}

TEST_CASE("A strain gauge off the arm is refused, not clamped", "[models][morita2002][discretization]")
{
  const auto arm = test_support::morita_arm();
  CHECK_THROWS_AS(assemble_morita(arm, 4, {arm.length * 1.01}), flexarm::ConfigError);
  CHECK_THROWS_AS(assemble_morita(arm, 4, {-1e-3}), flexarm::ConfigError);
  CHECK_NOTHROW(assemble_morita(arm, 4, {arm.length}));
}

TEST_CASE("Assembly storage grows linearly with the element count", "[models][morita2002][discretization]")
{
  const auto arm = test_support::morita_arm();
  const auto small = assemble_morita(arm, 100);
  const auto large = assemble_morita(arm, 10000);
  // θ couples to the 2N bending dofs (a dense row and column); the rest is banded.
  const double per_element_small = double(small.system.M.nonZeros()) / 100;
  const double per_element_large = double(large.system.M.nonZeros()) / 10000;
  INFO("nnz(M)/N: " << per_element_small << " at N = 100, " << per_element_large << " at N = 10^4");
  CHECK(per_element_large < 1.05 * per_element_small);
  CHECK(large.system.K.nonZeros() < 30 * 10000);
}

TEST_CASE("Rayleigh damping: locked-hub modes have zeta = alpha/(2 omega) + beta omega/2",
          "[models][morita2002][discretization]")
{
  const auto arm = test_support::morita_arm();
  flexarm::models::morita2002::MoritaDiscretizationOptions options{4};
  options.damping = {0.4, 2e-6};  // all modes of N = 4 stay underdamped (βω_max/2 < 1)
  const auto d = assemble_morita(arm, options);
  const Eigen::MatrixXd C(d.system.C);
  // The rigid hub rotation is not damped through the coupling terms.
  CHECK(C.col(d.dofs.theta()).cwiseAbs().maxCoeff() == 0.0);
  CHECK((C - C.transpose()).norm() <= 1e-14 * C.norm());
  // Motor locked, tip on the surface.
  const Eigen::VectorXcd lambda = test_support::locked_hub_eigenvalues(d.system);
  int checked = 0;
  for (const auto& l : lambda) {
    if (l.imag() <= 0.0) continue;  // one of each conjugate pair
    const double omega = std::abs(l), zeta = -l.real() / omega;
    INFO("omega = " << omega << " rad/s: zeta = " << zeta);
    CHECK(zeta == Approx(options.damping.alpha / (2 * omega) + options.damping.beta * omega / 2).epsilon(1e-6));
    ++checked;
  }
  CHECK(checked == d.dofs.n_dofs() - 2);  // every mode underdamped and checked (θ locked, one constraint)
  // Negative coefficients are refused.
  options.damping = {-0.1, 0.0};
  CHECK_THROWS_AS(assemble_morita(arm, options), flexarm::ConfigError);
}
