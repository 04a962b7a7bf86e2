// The Morita model as the pipeline builds it, full FE or reduced to a few modes
// (discretization.modes: analysis::craig_bampton_basis + analysis::project).
#include "flexarm/models/morita2002/model.hpp"

#include <cmath>
#include <iostream>

#include <catch2/catch.hpp>

#include "../../support/locked_hub.hpp"
#include "../../support/morita.hpp"

using namespace flexarm;
using namespace flexarm::models::morita2002;
using test_support::max_difference;
using test_support::Trace;

namespace {

Trace run_exact(const Morita2002& spec, double t_end)
{
  SimulationOptions options;
  options.method = Method::exact;
  options.t_end = t_end;
  options.output_interval = 1e-3;
  return test_support::run(spec.build(), options);
}

}  // namespace

TEST_CASE("A modal arm keeping every mode is the full FE model", "[models][morita2002][modal]")
{
  Morita2002 full;
  full.discretization.elements = 4;
  Morita2002 modal = full;
  modal.discretization.modes = 16;  // every coordinate but θ: the basis spans all of q
  const auto m = modal.build();
  REQUIRE(m.system.n_dofs() == 17);
  const Trace a = run_exact(full, 0.3), b = run_exact(modal, 0.3);
  for (const char* column : {"theta", "contact_force", "root_moment_gauge", "root_moment_reaction", "lyapunov",
                             "contact_force_filtered", "w_tip", "phi_tip"}) {
    const double scale = std::max(1e-3, std::abs(a.rows.back()[a.col(column)]));
    INFO(column << ": max |full - all modes| = " << max_difference(a, b, column));
    CHECK(max_difference(a, b, column) <= 1e-9 * scale);
  }
}

TEST_CASE("A modal arm has exact statics for every number of modes", "[models][morita2002][modal]")
{
  for (int k : {1, 2, 4, 8}) {
    Morita2002 spec;
    spec.discretization.modes = k;
    const auto m = spec.build();
    CHECK(m.system.n_dofs() == 2 + k);  // θ, the contact force's static shape, k modes
    for (const auto& row : m.equilibrium) {
      INFO(k << " modes: " << row.key << " closed form " << row.closed_form << ", FE " << row.fe);
      CHECK(row.fe == Approx(row.closed_form).epsilon(1e-10));
    }
  }
}

TEST_CASE("A modal arm converges to the full FE model as modes are added", "[models][morita2002][modal]")
{
  // PDS step, N = 16, exact in time, 1 s: the difference to the full N = 16 model. The raw
  // multiplier carries every mode, so it converges slowest; θ and the low-passed force fast.
  Morita2002 full;
  const Trace reference = run_exact(full, 1.0);
  std::cout << "\nmodal arm vs full FE (N = 16, PDS step, 1 s, exact in time)\n  k   theta [rad]   f raw [N]   f "
               "low-passed [N]\n";
  std::vector<double> theta, raw, filtered;
  for (int k = 1; k <= 12; ++k) {
    Morita2002 modal;
    modal.discretization.modes = k;
    const Trace tr = run_exact(modal, 1.0);
    theta.push_back(max_difference(reference, tr, "theta"));
    raw.push_back(max_difference(reference, tr, "contact_force"));
    filtered.push_back(max_difference(reference, tr, "contact_force_filtered"));
    std::cout << "  " << k << "   " << theta.back() << "   " << raw.back() << "   " << filtered.back() << "\n";
  }
  // Four modes (Morita's own model) against one, and twelve against four.
  CHECK(theta[3] < 0.1 * theta[0]);
  CHECK(filtered[3] < 0.1 * filtered[0]);
  CHECK(theta[11] < theta[3]);
  CHECK(filtered[11] < filtered[3]);
  CHECK(raw[11] < raw[0]);
}

TEST_CASE("discretization.modes is checked against the arm", "[models][morita2002][modal][config]")
{
  const std::string pds = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_step.yaml";
  const std::string sixteen = "discretization.elements=16";
  CHECK_THROWS_WITH(config::load_scenario(pds, {sixteen, "discretization.modes=0"}),
                    Catch::Contains("--set discretization.modes: must be in [1, 64]"));
  CHECK_THROWS_WITH(config::load_scenario(pds, {sixteen, "discretization.modes=65"}),
                    Catch::Contains("must be in [1, 64]"));
  CHECK(config::load_scenario(pds, {sixteen, "discretization.modes=64"}).model_as<Morita2002>().discretization.modes ==
        64);
  CHECK(config::load_scenario(pds, {"discretization.modes=all"}).model_as<Morita2002>().discretization.modes == 0);
  CHECK_THROWS_WITH(config::load_scenario(pds, {"discretization.modes=some"}), Catch::Contains("expected an integer"));
  const auto four = test_support::morita_scenario("pds_step_4modes.yaml");
  CHECK(four.model_as<Morita2002>().discretization.modes == 4);
}

TEST_CASE("damping.modal_ratio: every locked-hub mode of the modal arm has that damping ratio",
          "[models][morita2002][modal][damping]")
{
  const double zeta = 0.02;
  const auto sc = test_support::morita_scenario(
      "pds_step.yaml", {"discretization.elements=8", "discretization.modes=6", "damping.modal_ratio=0.02"});
  const auto model = sc.spec->build();
  const auto& S = model.system;
  const Eigen::MatrixXd C(S.C);
  // The hub is not damped: C has no θ row or column.
  CHECK(C.col(0 /* θ */).cwiseAbs().maxCoeff() == 0.0);
  CHECK(C.row(0 /* θ */).cwiseAbs().maxCoeff() == 0.0);
  // Motor locked, tip on the surface.
  const Eigen::VectorXcd lambda = test_support::locked_hub_eigenvalues(S);
  int checked = 0;
  for (const auto& l : lambda) {
    if (l.imag() <= 0.0) continue;  // one of each conjugate pair
    INFO("omega = " << std::abs(l) << " rad/s: zeta = " << -l.real() / std::abs(l));
    CHECK(-l.real() / std::abs(l) == Approx(zeta).epsilon(1e-8));
    ++checked;
  }
  CHECK(checked == S.n_dofs() - 2);  // θ locked, one constraint
  // Undamped otherwise: without the key, C is zero.
  const auto plain =
      test_support::morita_scenario("pds_step.yaml", {"discretization.elements=8", "discretization.modes=6"});
  CHECK(plain.spec->build().system.C.nonZeros() == 0);
}

TEST_CASE("A Timoshenko arm of huge shear stiffness reproduces Morita's Euler-Bernoulli results",
          "[models][morita2002][timoshenko]")
{
  // The exact-stiffness Timoshenko element with φ = 12EI/(κGA h²) → 0 and no rotary inertia
  // is the Hermite element (its w shape functions and its stiffness tend to Hermite's), so
  // the whole closed loop must agree to O(φ): here φ = 1e-8.
  Morita2002 eb;
  eb.discretization.elements = 8;
  Morita2002 tim = eb;
  const double h = eb.arm.length / 8;
  tim.discretization.beam = BeamTheory::timoshenko;
  tim.arm.shear_stiffness = 12 * eb.arm.bending_stiffness / (1e-8 * h * h);
  tim.arm.rotary_inertia_per_length = 0.0;
  const Trace a = run_exact(eb, 1.0), b = run_exact(tim, 1.0);
  for (const char* column : {"theta", "contact_force", "root_moment_gauge", "root_moment_reaction", "torsion_moment",
                             "w_tip", "phi_tip", "lyapunov"}) {
    const double scale = std::max(1e-3, std::abs(a.rows.back()[a.col(column)]));
    INFO(column << ": max |Euler-Bernoulli - Timoshenko| = " << max_difference(a, b, column) << " (scale " << scale
                << ")");
    CHECK(max_difference(a, b, column) <= 1e-6 * scale);
  }
  // A real shear stiffness changes the answer (the check above is not vacuous): κGA = 100 EI/L².
  Morita2002 soft = tim;
  soft.arm.shear_stiffness = 100 * eb.arm.bending_stiffness / (eb.arm.length * eb.arm.length);
  const Trace c = run_exact(soft, 1.0);
  CHECK(max_difference(a, c, "theta") > 1e-4 * std::abs(a.rows.back()[a.col("theta")]));
  // Its statics are still exact at the nodes: the closed forms (16)-(18) with the shear term.
  for (const auto& row : soft.build().equilibrium) {
    INFO(row.key << ": closed form " << row.closed_form << ", FE " << row.fe);
    CHECK(row.fe == Approx(row.closed_form).epsilon(1e-10).margin(1e-15));
  }
}
