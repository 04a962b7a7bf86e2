#include "flexarm/simulate.hpp"

#include <cmath>
#include <iomanip>
#include <iterator>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "support/morita.hpp"
#include "support/slider_contact.hpp"

using namespace flexarm;
using test_support::run_morita;
using test_support::Trace;

namespace {

/// Largest rise of V between consecutive rows, and V's scale.
double largest_rise(const Trace& tr, double from, double to)
{
  const std::size_t t = tr.col("t"), V = tr.col("lyapunov");
  const auto& rows = tr.rows;
  double rise = 0.0;
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (rows[k - 1][t] >= from && rows[k][t] <= to) rise = std::max(rise, rows[k][V] - rows[k - 1][V]);
  return rise;
}

}  // namespace

TEST_CASE("PD and PDS step runs: constraint exact, V non-increasing", "[simulate]")
{
  for (const char* config : {"pd_step.yaml", "pds_step.yaml"}) {
    const Trace tr = run_morita(
        config, {"solver.method=ida", "discretization.modes=all", "discretization.elements=6", "solver.t_end=0.4"});
    const auto& s = tr.summary;
    const auto& rows = tr.rows;
    const std::size_t V = tr.col("lyapunov");
    REQUIRE(rows.size() == 401);
    const double V0 = rows.front()[V];
    const double rise = largest_rise(tr, 0.0, 0.4);
    INFO(config << ": V(0) = " << V0 << ", V(end) = " << rows.back()[V] << ", largest rise " << rise << ", peak |Gq|/L "
                << s.peak_constraint_residual);
    // dV/dt = −K_d θ̇² exactly for the semi-discrete closed loop with the consistent reaction:
    // any rise is integration error, bounded by the tolerance (rtol = 1e-6) times V's scale.
    // (BDF damps: none was measured at all.)
    CHECK(rise <= 1e-6 * V0);
    CHECK(rows.back()[V] < 0.5 * V0);
    CHECK(s.peak_constraint_residual <= 1e-10);
    CHECK(s.peak_velocity_residual <= 1e-9);
  }
}

TEST_CASE("Rows are written at t = k·Δt and disturbances are breakpoints", "[simulate]")
{
  const Trace tr =
      run_morita("pds_disturbance.yaml", {"solver.method=ida", "discretization.modes=all", "discretization.elements=4",
                                          "solver.t_end=1.2", "output.interval=0.01"});
  const auto& rows = tr.rows;
  const std::size_t t = tr.col("t"), V = tr.col("lyapunov"), d = tr.col("tau_disturbance"), f = tr.col("contact_force");
  REQUIRE(rows.size() == 121);
  for (std::size_t k = 0; k < rows.size(); ++k) CHECK(rows[k][t] == double(k) * 0.01);
  for (const auto& r : rows) {
    // Rows on a breakpoint report the left limit: the pulse is on for 1 < t ≤ 1.05.
    const bool on = r[t] > 1.0 + 1e-12 && r[t] <= 1.05 + 1e-12;
    INFO("t = " << r[t]);
    CHECK(r[d] == (on ? 2.0 : 0.0));
  }
  // Starts at the desired state (V = 0, f = f_d); the pulse does work on the arm (V rises
  // while it acts), and V never rises outside it.
  CHECK(rows.front()[V] == Approx(0.0).margin(1e-20));
  CHECK(rows.front()[f] == Approx(2.0).epsilon(1e-12));
  double peak = 0.0;
  for (const auto& r : rows) peak = std::max(peak, r[V]);
  INFO("peak V " << peak);
  CHECK(largest_rise(tr, 1.0, 1.06) > 1e-2 * peak);
  CHECK(largest_rise(tr, 0.0, 1.0) <= 1e-12 * peak);
  CHECK(largest_rise(tr, 1.06, 1.2) <= 1e-8 * peak);
}

TEST_CASE("Strain-gauge and consistent root moments converge to each other as N grows", "[simulate]")
{
  // Gauge EI w_h''(0) and the motor balance τ − J_m θ̈ are two readings of one load; the
  // FE curvature at the root converges at second order (printed rate).
  std::vector<double> gap;
  for (int N : {2, 4, 8, 16}) {
    const Trace tr = run_morita("pds_step.yaml", {"solver.method=ida", "discretization.modes=all",
                                                  "discretization.elements=" + std::to_string(N), "solver.t_end=0.2",
                                                  "output.interval=0.01"});
    const std::size_t t = tr.col("t"), gauge = tr.col("root_moment_gauge"), reaction = tr.col("root_moment_reaction");
    double g = 0.0;
    for (const auto& r : tr.rows)
      if (r[t] >= 0.05) g = std::max(g, std::abs(r[gauge] - r[reaction]));
    gap.push_back(g);
  }
  for (std::size_t i = 1; i < gap.size(); ++i)
    WARN("N = " << (2 << i) << ": max |gauge - reaction| = " << gap[i] << " N·m, observed rate "
                << std::log2(gap[i - 1] / gap[i]));
  CHECK(gap.back() < gap.front() / 8);
}

TEST_CASE("A PDS step settles on the desired force within a minute", "[simulate][long]")
{
  // The slowest closed-loop mode decays at 0.206 /s (analysis::eigensystem), so after
  // 60 s its share is e^{-12}. The high modes are barely damped (the hub hardly moves in
  // them): the raw multiplier keeps a ripple of a few mN, the low-passed reading settles.
  const Trace tr =
      run_morita("pds_step.yaml", {"solver.method=ida", "discretization.modes=all", "discretization.elements=8",
                                   "solver.t_end=60", "output.interval=0.05"});
  const auto& s = tr.summary;
  const auto& last = tr.rows.back();
  const double f = last[tr.col("contact_force")], filtered = last[tr.col("contact_force_filtered")],
               theta = last[tr.col("theta")];
  INFO("f(60) = " << f << " N raw, " << filtered << " N filtered; theta(60) = " << theta
                  << "; peak |Gq|/L = " << s.peak_constraint_residual << "; wall " << s.wall_seconds << " s");
  CHECK(std::abs(filtered - 2.0) <= 1e-4);
  CHECK(std::abs(f - 2.0) <= 1e-2);
  CHECK(std::abs(theta - 0.0931462511363920) <= 1e-6);
  CHECK(s.peak_constraint_residual <= 1e-10);
  CHECK(largest_rise(tr, 0.0, 60.0) <= 1e-6 * tr.rows.front()[tr.col("lyapunov")]);
}

TEST_CASE("Property: every row is at exactly k·Δt, whatever t_end, Δt and pulse times near the grid", "[simulate]")
{
  // The slider model (two coordinates) is cheap enough for many runs with either method.
  // Times are drawn a few units of round-off (or up to 1e-9 Δt) off grid points: where the
  // two tests of the old loop disagreed, a run ended with "t_out is past the stop time".
  const test_support::slider_contact::SliderContact spec;
  const auto model = spec.build();
  std::mt19937_64 random(20240607);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(random); };
  auto near = [&](double t, double dt) {
    switch (random() % 4) {
      case 0: return t;
      case 1: return std::nextafter(t, 0.0);
      case 2: return t * (1.0 + double(int(random() % 9) - 4) * 1e-16);
      default: return t + uniform(-1.5e-9, 1.5e-9) * dt;
    }
  };
  const double dts[] = {1e-3, 0.01, 0.003, 1.0 / 3.0 * 1e-2, 0.1, 7e-4};
  for (int run = 0; run < 120; ++run) {
    SimulationOptions options;
    options.method = run % 3 == 0 ? Method::ida : Method::exact;
    const double dt = dts[random() % std::size(dts)];
    const long k_end = 5 + long(random() % 60);
    options.output_interval = dt;
    options.t_end = near(double(k_end) * dt, dt);
    for (int p = 0, n = int(random() % 3); p < n; ++p) {
      const long k0 = 1 + long(random() % std::size_t(k_end));
      const double start = near(double(k0) * dt, dt);
      const double end = random() % 2 ? near(double(k0 + 1 + long(random() % 5)) * dt, dt)
                                      : start + uniform(0.2, 3.0) * dt;
      options.disturbance.pulses.push_back({"slider_force", start, end, uniform(-5.0, 5.0)});
    }
    INFO("run " << run << ": method " << method_name(options.method) << ", dt = " << dt << ", t_end = "
                << std::setprecision(17) << options.t_end << ", pulses " << options.disturbance.pulses.size());
    for (const auto& p : options.disturbance.pulses) INFO("pulse [" << p.start << ", " << p.end << ")");
    test_support::Trace tr;
    REQUIRE_NOTHROW(tr = test_support::run(model, options));
    const std::size_t t = tr.col("t");
    REQUIRE(long(tr.rows.size()) == output_rows(options.t_end, dt));
    for (std::size_t k = 0; k < tr.rows.size(); ++k) REQUIRE(tr.rows[k][t] == double(k) * dt);
    CHECK(tr.rows.back()[t] <= options.t_end + time_tolerance(options.t_end, dt));
    CHECK(double(tr.rows.size()) * dt > options.t_end + time_tolerance(options.t_end, dt));  // none missing
  }
}

TEST_CASE("disturbance.pulses drive any actuator: a slider-force pulse on Endo's arm, both methods", "[simulate]")
{
  const std::string config = std::string(FLEXARM_DATA_DIR) + "/endo/step.yaml";
  auto endo = [&](const char* method) {
    const auto sc = config::load_scenario(
        config, {"solver.t_end=0.3", std::string("solver.method=") + method,
                 "disturbance.pulses=[{actuator: slider_force, start: 0.1, end: 0.2, value: 50}]"});
    REQUIRE(sc.simulation.disturbance.pulses.size() == 1);
    CHECK(sc.simulation.disturbance.pulses[0].actuator == "slider_force");
    return test_support::run(sc.spec->build(), sc.simulation);
  };
  const Trace exact = endo("exact"), ida = endo("ida");
  const std::size_t t = exact.col("t"), d = exact.col("F_s_disturbance"), tau = exact.col("tau_m_disturbance");
  for (const auto& row : exact.rows) {
    // Rows at a jump report its left limit (docs/trace.md): on at 0.1 < t <= 0.2.
    const bool on = row[t] > 0.1 + 1e-12 && row[t] <= 0.2 + 1e-12;
    CHECK(row[d] == (on ? 50.0 : 0.0));
    CHECK(row[tau] == 0.0);
  }
  // The pulse moves the contact force, the same on both methods (the low-passed force: the
  // raw one carries the barely damped high modes, which IDA damps numerically).
  const std::size_t f = exact.col("contact_force");
  CHECK(std::abs(exact.rows[150][f] - exact.rows[99][f]) > 1.0);
  CHECK(test_support::max_difference(exact, ida, "contact_force_filtered") < 1e-3 * 100.0);
  CHECK(test_support::max_difference(exact, ida, "s") < 1e-6 * 0.1);
}
