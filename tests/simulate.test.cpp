#include "flexarm/simulate.hpp"

#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/scenario_runner.hpp"

using namespace flexarm;

namespace {

std::vector<trace::TraceRow> run(const std::string& config, const std::vector<std::string>& sets,
                                 trace::RunSummary* summary = nullptr)
{
  const config::Scenario sc = config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/morita2002/" + config, sets);
  std::vector<trace::TraceRow> rows;
  const auto s = run_scenario(sc, [&](const trace::TraceRow& r) { rows.push_back(r); });
  if (summary) *summary = s;
  return rows;
}

/// Largest rise of V between consecutive rows, and V's scale.
double largest_rise(const std::vector<trace::TraceRow>& rows, double from, double to)
{
  double rise = 0.0;
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (rows[k - 1].t >= from && rows[k].t <= to) rise = std::max(rise, rows[k].lyapunov - rows[k - 1].lyapunov);
  return rise;
}

}  // namespace

TEST_CASE("PD and PDS step runs: constraint exact, V non-increasing", "[simulate]")
{
  for (const char* config : {"pd_step.yaml", "pds_step.yaml"}) {
    trace::RunSummary s;
    const auto rows = run(config, {"discretization.elements=6", "solver.t_end=0.4"}, &s);
    REQUIRE(rows.size() == 401);
    const double V0 = rows.front().lyapunov;
    const double rise = largest_rise(rows, 0.0, 0.4);
    INFO(config << ": V(0) = " << V0 << ", V(end) = " << rows.back().lyapunov << ", largest rise " << rise
                << ", peak |Gq|/L " << s.peak_constraint_residual);
    // dV/dt = −K_d θ̇² exactly for the semi-discrete closed loop with the consistent reaction:
    // any rise is integration error, bounded by the tolerance (rtol = 1e-6) times V's scale.
    // (BDF damps: none was measured at all.)
    CHECK(rise <= 1e-6 * V0);
    CHECK(rows.back().lyapunov < 0.5 * V0);
    CHECK(s.peak_constraint_residual <= 1e-10);
    CHECK(s.peak_velocity_residual <= 1e-9);
  }
}

TEST_CASE("Rows are written at t = k·Δt and disturbances are breakpoints", "[simulate]")
{
  const auto rows = run("pds_disturbance.yaml", {"discretization.elements=4", "solver.t_end=1.2",
                                                 "output.interval=0.01"});
  REQUIRE(rows.size() == 121);
  for (std::size_t k = 0; k < rows.size(); ++k) CHECK(rows[k].t == double(k) * 0.01);
  for (const auto& r : rows) {
    // Rows on a breakpoint report the left limit: the pulse is on for 1 < t ≤ 1.05.
    const bool on = r.t > 1.0 + 1e-12 && r.t <= 1.05 + 1e-12;
    INFO("t = " << r.t);
    CHECK(r.tau_disturbance == (on ? 2.0 : 0.0));
  }
  // Starts at the desired state (V = 0, f = f_d); the pulse does work on the arm (V rises
  // while it acts), and V never rises outside it.
  CHECK(rows.front().lyapunov == Approx(0.0).margin(1e-20));
  CHECK(rows.front().contact_force == Approx(2.0).epsilon(1e-12));
  double peak = 0.0;
  for (const auto& r : rows) peak = std::max(peak, r.lyapunov);
  INFO("peak V " << peak);
  CHECK(largest_rise(rows, 1.0, 1.06) > 1e-2 * peak);
  CHECK(largest_rise(rows, 0.0, 1.0) <= 1e-12 * peak);
  CHECK(largest_rise(rows, 1.06, 1.2) <= 1e-8 * peak);
}

TEST_CASE("Strain-gauge and consistent root moments converge to each other as N grows", "[simulate]")
{
  // Gauge EI w_h''(0) and the motor balance τ − J_m θ̈ are two readings of one load; the
  // FE curvature at the root converges at second order (printed rate).
  std::vector<double> gap;
  for (int N : {2, 4, 8, 16}) {
    const auto rows = run("pds_step.yaml", {"discretization.elements=" + std::to_string(N), "solver.t_end=0.2",
                                            "output.interval=0.01"});
    double g = 0.0;
    for (const auto& r : rows)
      if (r.t >= 0.05) g = std::max(g, std::abs(r.root_moment_gauge - r.root_moment_reaction));
    gap.push_back(g);
  }
  for (std::size_t i = 1; i < gap.size(); ++i)
    WARN("N = " << (2 << i) << ": max |gauge - reaction| = " << gap[i]
                << " N·m, observed rate " << std::log2(gap[i - 1] / gap[i]));
  CHECK(gap.back() < gap.front() / 8);
}

TEST_CASE("A PDS step settles on the desired force within a minute", "[simulate][long]")
{
  // The slowest closed-loop mode decays at 0.206 /s (analysis::LinearClosedLoop), so after
  // 60 s its share is e^{-12}. The high modes are barely damped (the hub hardly moves in
  // them): the raw multiplier keeps a ripple of a few mN, the low-passed reading settles.
  trace::RunSummary s;
  const auto rows = run("pds_step.yaml", {"discretization.elements=8", "solver.t_end=60", "output.interval=0.05"}, &s);
  const auto& last = rows.back();
  INFO("f(60) = " << last.contact_force << " N raw, " << last.contact_force_filtered << " N filtered; theta(60) = "
                  << last.theta << "; peak |Gq|/L = " << s.peak_constraint_residual << "; wall " << s.wall_seconds << " s");
  CHECK(std::abs(last.contact_force_filtered - 2.0) <= 1e-4);
  CHECK(std::abs(last.contact_force - 2.0) <= 1e-2);
  CHECK(std::abs(last.theta - 0.0931462511363920) <= 1e-6);
  CHECK(s.peak_constraint_residual <= 1e-10);
  CHECK(largest_rise(rows, 0.0, 60.0) <= 1e-6 * rows.front().lyapunov);
}
