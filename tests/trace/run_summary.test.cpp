#include "flexarm/trace/run_summary.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"

using flexarm::trace::SummaryAccumulator;

namespace {

const std::vector<std::string> columns{"t", "contact_force", "constraint_residual", "phi_tip", "lyapunov"};

/// Feeds rows (t, f, residual, φ, V) and finishes.
flexarm::trace::RunSummary summarise(const std::vector<std::vector<double>>& rows, double fd = 2.0)
{
  SummaryAccumulator acc(columns, fd, {"phi_tip"});
  for (const auto& r : rows) acc.add(r);
  return acc.finish({}, 0.0);
}

}  // namespace

TEST_CASE("Overshoot, final force and peaks come from the named columns", "[trace][summary]")
{
  const auto s = summarise({{0.0, 0.0, 1e-17, 0.0, 1.0},
                            {0.1, 2.5, -3e-16, -0.02, 0.9},
                            {0.2, 1.9, 2e-16, 0.01, 0.8},
                            {0.3, 2.01, 0.0, 0.0, 0.7}});
  CHECK(s.final_force == 2.01);
  CHECK(s.overshoot == Approx(0.25));  // (2.5 − 2)/2
  CHECK(s.peak_constraint_residual == 3e-16);
  REQUIRE(s.peaks.size() == 1);
  CHECK(s.peaks[0].first == "phi_tip");
  CHECK(s.peaks[0].second == 0.02);
  CHECK(s.min_force == 0.0);
  CHECK(std::isnan(s.first_pull_time));
  CHECK(s.has_lyapunov);
  CHECK(s.peak_lyapunov_increase == 0.0);  // V only fell
  CHECK(s.rows == 4);
  CHECK(s.t_end == 0.3);
  CHECK(std::isnan(s.final_force_filtered));  // no such column
}

TEST_CASE("Settling time is the start of the last streak inside the 2 % band", "[trace][summary]")
{
  // In the band (|f − 2| ≤ 0.04) at 0.1, out at 0.2, in again from 0.3 on.
  const auto s = summarise(
      {{0.0, 0.0, 0, 0, 0}, {0.1, 2.03, 0, 0, 0}, {0.2, 2.05, 0, 0, 0}, {0.3, 1.97, 0, 0, 0}, {0.4, 2.0, 0, 0, 0}});
  CHECK(s.settling_time == 0.3);
  // Leaving the band at the last row: not settled.
  CHECK(std::isnan(summarise({{0.0, 2.0, 0, 0, 0}, {0.1, 2.1, 0, 0, 0}}).settling_time));
  // Inside from the second row on.
  CHECK(summarise({{0.0, 0.0, 0, 0, 0}, {0.1, 2.0, 0, 0, 0}}).settling_time == 0.1);
  // No overshoot below the target.
  CHECK(summarise({{0.0, 0.0, 0, 0, 0}, {0.1, 1.5, 0, 0, 0}}).overshoot == 0.0);
}

TEST_CASE("A negative desired force overshoots below it", "[trace][summary]")
{
  // f_d = −0.5 N reached through −0.7 N: 40 % beyond it; staying above it (−0.4 N) is none.
  CHECK(summarise({{0.0, 0.0, 0, 0, 0}, {0.1, -0.7, 0, 0, 0}, {0.2, -0.5, 0, 0, 0}}, -0.5).overshoot == Approx(0.4));
  CHECK(summarise({{0.0, 0.0, 0, 0, 0}, {0.1, -0.4, 0, 0, 0}}, -0.5).overshoot == 0.0);
  // The same trace mirrored at f_d > 0 gives the same figure.
  CHECK(summarise({{0.0, 0.0, 0, 0, 0}, {0.1, 0.7, 0, 0, 0}, {0.2, 0.5, 0, 0, 0}}, 0.5).overshoot == Approx(0.4));
}

TEST_CASE("A pull on the bilateral contact and a rise of V are reported", "[trace][summary]")
{
  const auto s = summarise({{0.0, 0.5, 0, 0, 1.0},
                            {0.1, -0.3, 0, 0, 0.6},
                            {0.2, -0.1, 0, 0, 0.7},  // V rises 0.1 above its running minimum 0.6
                            {0.3, 1.0, 0, 0, 0.65}});
  CHECK(s.min_force == -0.3);
  CHECK(s.first_pull_time == 0.1);
  CHECK(s.peak_lyapunov_increase == Approx(0.1));
}

TEST_CASE("The summary needs t, and the peak columns it is asked for", "[trace][summary]")
{
  CHECK_THROWS_AS(SummaryAccumulator({"contact_force"}, 2.0), flexarm::Error);
  CHECK_THROWS_AS(SummaryAccumulator(columns, 2.0, {"w_tip"}), flexarm::Error);
  // A model without a contact force or V: those fields stay empty.
  SummaryAccumulator acc({"t", "x"}, 0.0);
  acc.add({0.0, 1.0});
  const auto s = acc.finish({}, 0.0);
  CHECK(std::isnan(s.final_force));
  CHECK(!s.has_lyapunov);
  CHECK(s.overshoot == 0.0);
}

TEST_CASE("The decay rate is the slope of ln|f - f_d| between 10 % and 0.1 % of f_d", "[trace][summary]")
{
  // f = f_d(1 − e^{−3t}): the error falls through 10 % at t = ln 10/3 ≈ 0.77 s and through
  // 0.1 % at ln 1000/3 ≈ 2.3 s; the fit of an exact exponential is exact.
  std::vector<std::vector<double>> rows;
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.01 * k;
    rows.push_back({t, 2.0 * (1.0 - std::exp(-3.0 * t)), 0, 0, 0});
  }
  const auto s = summarise(rows);
  CHECK(s.decay_rate == Approx(3.0).epsilon(1e-9));
  CHECK(s.decay_from == Approx(0.77).margin(0.01));
  CHECK(s.decay_to == Approx(2.30).margin(0.01));
  // An error that settles at an offset (here 5 %) has no decay rate.
  for (auto& r : rows) r[1] = 2.0 * (0.95 - 0.95 * std::exp(-3.0 * r[0]));
  CHECK(std::isnan(summarise(rows).decay_rate));
}

TEST_CASE("The linear range: the peak angle of each measure the columns allow, and when", "[trace][summary][range]")
{
  using flexarm::trace::linear_range_limit;
  // The documented limit: 1 − cos a, the largest of the linearisations' errors, is 2 % there.
  CHECK(1.0 - std::cos(linear_range_limit) == Approx(0.02).epsilon(0.01));
  const double length = 0.85;
  SummaryAccumulator acc({"t", "theta", "w_tip", "rotation_tip", "contact_force"}, 2.0, {}, length);
  // θ prescribed to 1 rad with the tip on the surface, so that w_tip ≈ L θ.
  acc.add({0.0, 0.0, 0.0, 0.0, 0.0});
  acc.add({0.1, -1.0, 0.86, 0.05, 277.0});
  acc.add({0.2, 0.5, -0.1, -0.19, 2.0});
  const auto s = acc.finish({}, 0.0);
  REQUIRE(s.range.size() == 3);  // no phi_tip: no twist measure
  CHECK(s.range[0].name == "hub_rotation");
  CHECK(s.range[0].column == "theta");
  CHECK(s.range[0].peak == 1.0);
  CHECK(s.range[0].exceeded_from == 0.1);
  CHECK(s.range[0].exceeded());
  CHECK(s.range[1].name == "tip_deflection");
  CHECK(s.range[1].peak == Approx(0.86 / length));
  CHECK(s.range[1].exceeded());
  CHECK(s.range[2].name == "tip_slope");
  CHECK(s.range[2].peak == 0.19);
  CHECK(!s.range[2].exceeded());  // 0.19 rad < 0.2 rad
  CHECK(std::isnan(s.range[2].exceeded_from));

  // Small angles throughout: inside.
  SummaryAccumulator small({"t", "theta", "phi_tip"}, 2.0, {}, length);
  small.add({0.0, 0.0, 0.0});
  small.add({0.1, 0.0958, 0.0});
  const auto in = small.finish({}, 0.0);
  REQUIRE(in.range.size() == 2);
  CHECK(!in.range[0].exceeded());
  CHECK(in.range[1].name == "tip_twist");
  CHECK(in.range[1].peak == 0.0);
  CHECK(std::isnan(in.range[1].exceeded_from));
  // Without the arm's length, nothing is measured.
  SummaryAccumulator none({"t", "theta"}, 2.0);
  none.add({0.0, 3.0});
  CHECK(none.finish({}, 0.0).range.empty());
}

TEST_CASE("Numbers in messages stay readable at any magnitude", "[trace][summary]")
{
  CHECK(flexarm::readable(8.0276752541137572e295, 3) == "8.03e+295");
  CHECK(flexarm::readable(1e-300) == "1e-300");
  CHECK(flexarm::readable(2.0) == "2");
  CHECK(flexarm::readable(0.001) == "0.001");
}
