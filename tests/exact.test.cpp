// solver.method: exact (analysis::propagator) against IDA at tight tolerances on
// every shipped scenario: two independent ways to the same semi-discrete solution.
#include <cmath>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"
#include "support/morita.hpp"
#include "support/slider_contact.hpp"

using namespace flexarm;
using test_support::Trace;

namespace {

/// The slider model run by exact propagation for 1 s against its closed form, every row.
void check_against_closed_form(const test_support::slider_contact::SliderContact& spec)
{
  SimulationOptions options;
  options.method = Method::exact;
  options.t_end = 1.0;
  options.output_interval = 0.01;
  const Trace tr = test_support::run(spec.build(), options);
  const test_support::slider_contact::ClosedForm exact(spec);
  const std::size_t t = tr.col("t"), s = tr.col("s");
  double worst = 0.0;
  for (const auto& r : tr.rows) worst = std::max(worst, std::abs(r[s] - exact.s(r[t])));
  INFO("max |s - closed form| = " << worst << " m, s_d = " << exact.s_d << " m");
  CHECK(worst <= 1e-12 * exact.s_d);
}

}  // namespace

TEST_CASE("Exact propagation and tight IDA agree on the shipped scenarios", "[simulate][exact]")
{
  struct Case {
    const char* config;
    double t_end;  // past the pulse (1 ≤ t < 1.05 s) for the disturbance scenarios
  };
  for (const Case c : {Case{"pd_step.yaml", 0.5}, Case{"pds_step.yaml", 0.5}, Case{"pd_disturbance.yaml", 1.2},
                       Case{"pds_disturbance.yaml", 1.2}}) {
    const std::vector<std::string> common{"discretization.modes=all", "discretization.modes=all",
                                          "discretization.elements=6", "solver.t_end=" + std::to_string(c.t_end),
                                          "output.interval=0.005"};
    auto with = [&](std::vector<std::string> extra) {
      extra.insert(extra.begin(), common.begin(), common.end());
      return extra;
    };
    const Trace ida =
        test_support::run_morita(c.config, with({"solver.method=ida", "solver.rtol=1e-10", "solver.atol=1e-12"}));
    const Trace exact = test_support::run_morita(c.config, with({"solver.method=exact"}));
    REQUIRE(ida.columns == exact.columns);
    REQUIRE(ida.rows.size() == exact.rows.size());
    // Tolerances: IDA's own error at rtol 1e-10 (the exact side has none but round-off).
    const std::vector<std::pair<const char*, double>> bounds{{"theta", 1e-9},
                                                             {"contact_force", 1e-5},
                                                             {"contact_force_filtered", 1e-6},
                                                             {"root_moment_gauge", 1e-5},
                                                             {"root_moment_reaction", 1e-5},
                                                             {"tau", 1e-5},
                                                             {"lyapunov", 1e-8},
                                                             {"tau_disturbance", 0.0}};
    for (const auto& [name, bound] : bounds) {
      const std::size_t col = ida.col(name);
      double worst = 0.0, at = 0.0;
      for (std::size_t k = 0; k < ida.rows.size(); ++k) {
        const double e = std::abs(ida.rows[k][col] - exact.rows[k][col]);
        if (e > worst) {
          worst = e;
          at = ida.rows[k][0];
        }
      }
      INFO(c.config << ": max |" << name << " ida - exact| = " << worst << " (t = " << at << ")");
      CHECK(worst <= bound);
    }
    // The constraint holds to round-off on the exact side too, and V never rises without a pulse.
    CHECK(exact.summary.peak_constraint_residual <= 1e-14);
    CHECK(exact.summary.stats.steps == 0);
    const std::size_t V = exact.col("lyapunov"), t = exact.col("t");
    for (std::size_t k = 1; k < exact.rows.size(); ++k) {
      const bool pulse = exact.rows[k][t] > 1.0 - 1e-9 && exact.rows[k - 1][t] < 1.05 + 1e-9;
      if (!pulse) CHECK(exact.rows[k][V] <= exact.rows[k - 1][V] + 1e-12 * exact.rows[0][V] + 1e-15);
    }
  }
}

TEST_CASE("Exact propagation needs a linear stateless controller", "[simulate][exact]")
{
  // A law that does not declare itself linear is refused (the config error names the key).
  struct Cubic final : control::Controller {
    std::vector<std::string> readings() const override { return {"s"}; }
    std::vector<std::string> actuators() const override { return {"slider_force"}; }
    void command(double, const ConstVector& m, const ConstVector&, Vector u) const override
    {
      u[0] = -m[0] * m[0] * m[0];
    }
    std::string name() const override { return "cubic"; }
  };
  auto model = test_support::slider_contact::SliderContact().build();
  model.controller = std::make_unique<Cubic>();
  SimulationOptions options;
  options.method = Method::exact;
  options.t_end = 0.1;
  CHECK_THROWS_WITH(test_support::run(model, options), Catch::Contains("solver.method: exact"));
  CHECK_THROWS_AS(test_support::run(model, options), ConfigError);
  options.method = Method::ida;
  CHECK_NOTHROW(test_support::run(model, options));
}

TEST_CASE("Exact propagation of the second model matches its closed form", "[simulate][exact]")
{
  // The slider model's response is a damped oscillator (tests/models/slider_contact.test.cpp);
  // the propagator reproduces it to round-off at every row, including a pulse's partial steps.
  const test_support::slider_contact::SliderContact spec;
  check_against_closed_form(spec);
}

TEST_CASE("Exact rows come from the propagator's state: affine and energy columns by their form, others from (y, y')",
          "[simulate][exact][trace]")
{
  // The slider model's plate_energy column is `general` (evaluated from y); add the same
  // energy as an energy column and the plate deflection w as an affine one, and check all
  // three against each other at every row: the form path and the fallback agree.
  const test_support::slider_contact::SliderContact spec;
  auto model = spec.build();
  const Eigen::Index n = model.system.n_dofs();
  trace::Energy plate;
  plate.wq.resize(n, n);
  plate.wq.insert(1, 1) = spec.parameters.plate_stiffness;
  plate.wv.resize(n, n);
  plate.q_ref = Eigen::VectorXd::Zero(n);
  model.columns.push_back(trace::energy_column("plate_energy_form", "J", plate));
  model.columns.push_back({"w",
                           "m",
                           [](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
                             return y[dae.layout().q() + 1];
                           },
                           trace::Column::Form::affine,
                           nullptr,
                           {}});
  SimulationOptions options;
  options.method = Method::exact;
  options.t_end = 0.5;
  options.output_interval = 0.01;
  const Trace tr = test_support::run(model, options);
  const std::size_t general = tr.col("plate_energy"), energy = tr.col("plate_energy_form"), w = tr.col("w");
  double worst = 0.0, peak = 0.0;
  for (const auto& r : tr.rows) {
    const double direct = 0.5 * spec.parameters.plate_stiffness * r[w] * r[w];
    worst = std::max({worst, std::abs(r[general] - direct), std::abs(r[energy] - direct)});
    peak = std::max(peak, direct);
  }
  INFO("max difference " << worst << " J, peak energy " << peak << " J");
  CHECK(peak > 0.01);
  CHECK(worst <= 1e-13 * peak);

  // A column that declares a form it does not have is refused before any row is written.
  model.columns.push_back({"w_squared",
                           "m^2",
                           [](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd&) {
                             return y[dae.layout().q() + 1] * y[dae.layout().q() + 1];
                           },
                           trace::Column::Form::affine,
                           nullptr,
                           {}});
  long rows = 0;
  CHECK_THROWS_WITH(run_model(model, options, [&](const std::vector<double>&) { ++rows; }),
                    Catch::Contains("w_squared is declared affine"));
  CHECK(rows == 0);
}

TEST_CASE("A result that cannot be right is a solver failure, not a trace", "[simulate][guard]")
{
  // A custom law that turns NaN after 50 ms: IDA cannot step past it, and run_model says so.
  struct Broken final : control::Controller {
    std::vector<std::string> readings() const override { return {"s", "s_dot"}; }
    std::vector<std::string> actuators() const override { return {"slider_force"}; }
    void command(double t, const ConstVector& m, const ConstVector&, Vector u) const override
    {
      u[0] = t < 0.05 ? -200 * m[0] - 40 * m[1] : std::nan("");
    }
    std::string name() const override { return "broken"; }
  };
  auto model = test_support::slider_contact::SliderContact().build();
  model.controller = std::make_unique<Broken>();
  SimulationOptions options;
  options.t_end = 0.2;
  options.output_interval = 0.01;
  long rows = 0;
  try {
    (void)run_model(model, options, [&](const std::vector<double>&) { ++rows; });
    FAIL("a NaN-producing controller ran to the end");
  } catch (const SolverError& e) {
    INFO(e.what());
    CHECK(e.time() >= 0.04);
    CHECK(e.time() <= 0.06);
    CHECK(rows >= 5);  // the rows before the failure reached the sink
  }
}

TEST_CASE("The Lyapunov guard stops an unstable integration", "[simulate][guard]")
{
  // BDF3 with loose tolerances on the undamped high modes: V grew by 20 orders of magnitude
  // (issue 8). With the consistent reaction dV/dt = −K_d θ̇² exactly, so any clear rise is
  // the integrator's.
  const auto sc =
      test_support::morita_scenario("pds_step.yaml", {"solver.method=ida", "solver.max_order=3", "solver.rtol=1e-4",
                                                      "solver.atol=1e-6", "solver.t_end=2", "output.interval=0.01"});
  const auto model = sc.spec->build();
  REQUIRE(model.non_increasing == "lyapunov");
  CHECK_THROWS_WITH(run_model(model, sc.simulation, [](const std::vector<double>&) {}),
                    Catch::Contains("lyapunov rose by") && Catch::Contains("solver.max_order=2"));
  // The same scenario at order 2 and at the defaults runs through.
  const auto ok =
      test_support::morita_scenario("pds_step.yaml", {"solver.method=ida", "solver.max_order=2", "solver.rtol=1e-4",
                                                      "solver.atol=1e-6", "solver.t_end=0.5", "output.interval=0.01"});
  CHECK_NOTHROW(run_model(ok.spec->build(), ok.simulation, [](const std::vector<double>&) {}));
}

TEST_CASE("Exact propagation holds for a nearly defective closed loop", "[simulate][exact]")
{
  // The slider model tuned to the edge of critical damping: the eigenvalue pair −σ ± iω_d
  // with ω_d = 3.6e-4 rad/s next to σ ≈ 20 /s (the Endo closed loop has −4 ± 3.6e-4 i), so A
  // is nearly defective and its eigenvector basis nearly singular. The augmented matrix
  // exponential does not use that basis.
  test_support::slider_contact::SliderContact spec;
  const auto& p = spec.parameters;
  const double mass = p.slider_mass + p.plate_mass;
  const double wn = std::sqrt((p.plate_stiffness + spec.kp) / mass), wd = 3.6e-4;
  const double sigma = std::sqrt(wn * wn - wd * wd);
  spec.kd = 2 * sigma * mass;
  check_against_closed_form(spec);
}

TEST_CASE("Exact propagation gives way to IDA where its round-off over t_end would pass 1e-7", "[simulate][exact]")
{
  // α = 5e8 1/s (within the damping's range, 0.9e8 ω_b): ‖A‖₁ ≈ 3e10 1/s, so ε‖A‖₁ t_end =
  // 6.1e-8 · (t_end / 0.01 s); at 0.02 s that is past the limit.
  for (double t_end : {0.01, 0.02}) {
    auto sc = test_support::morita_scenario("pds_step.yaml",
                                            {"damping.rayleigh.alpha=5e8", "solver.t_end=" + std::to_string(t_end)});
    const auto model = sc.spec->build();
    const auto tr = test_support::run(model, sc.simulation);
    INFO("t_end = " << t_end << ": " << tr.summary.method << " (" << tr.summary.method_reason << ")");
    if (t_end < 0.015) {
      CHECK(tr.summary.method == "exact");
    } else {
      CHECK(tr.summary.method == "ida");
      CHECK(tr.summary.method_reason.find("round-off") != std::string::npos);
      sc.simulation.method = Method::exact;
      CHECK_THROWS_AS(test_support::run(model, sc.simulation), ConfigError);
    }
  }
}
