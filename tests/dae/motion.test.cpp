// Prescribed motions g(t): values and their derivatives agree (central differences), and the
// table's spline goes through its points with zero end slopes, C² between them.
#include "flexarm/dae/motion.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"

using namespace flexarm;

namespace {

/// max over t of |ġ − (g(t+h) − g(t−h))/2h| and the same for g̈, relative to the scale of ġ, g̈.
void check_derivatives(const dae::Motion& m, double t_end)
{
  const double h = 1e-6 * t_end;
  double worst_rate = 0.0, worst_acc = 0.0, rate_scale = 1e-300, acc_scale = 1e-300;
  for (int i = 1; i < 400; ++i) {
    const double t = t_end * i / 400.0;
    worst_rate = std::max(worst_rate, std::abs(m.rate(t) - (m.value(t + h) - m.value(t - h)) / (2 * h)));
    worst_acc = std::max(worst_acc, std::abs(m.acceleration(t) - (m.rate(t + h) - m.rate(t - h)) / (2 * h)));
    rate_scale = std::max(rate_scale, std::abs(m.rate(t)));
    acc_scale = std::max(acc_scale, std::abs(m.acceleration(t)));
  }
  INFO(m.describe());
  CHECK(worst_rate <= 1e-6 * rate_scale);
  CHECK(worst_acc <= 1e-6 * acc_scale);
}

}  // namespace

TEST_CASE("Motions: rates and accelerations are the derivatives of the values", "[dae][motion]")
{
  check_derivatives(*dae::cosine_ramp(1e-3, 600), 0.05);
  check_derivatives(*dae::sine(2.0, 3.0), 5.0);
  check_derivatives(*dae::table({0, 0.1, 0.3, 0.35, 1.0}, {0, 1.0, -0.5, 0.2, 0.7}), 0.99);
  const auto c = dae::cosine_ramp(1e-3, 600);
  CHECK(c->value(0) == 0.0);
  CHECK(c->rate(0) == 0.0);
  CHECK(c->value(3.14159265358979 / 600) == Approx(1e-3));
  CHECK(dae::ramp(0.5)->value(4.0) == 2.0);
  CHECK(dae::hold()->value(1.0) == 0.0);
}

TEST_CASE("Motions: a table is a clamped cubic spline through its points", "[dae][motion]")
{
  const std::vector<double> t{0, 0.2, 0.5, 0.6, 1.0}, g{0, 1.0, -0.5, 0.3, 0.8};
  const auto m = dae::table(t, g);
  for (std::size_t i = 0; i < t.size(); ++i) CHECK(m->value(t[i]) == Approx(g[i]).margin(1e-15));
  CHECK(std::abs(m->rate(0.0)) < 1e-12);
  CHECK(std::abs(m->rate(1.0 - 1e-12)) < 1e-9);
  CHECK(m->value(5.0) == 0.8);  // held after the last point
  // C²: both one-sided second derivatives agree at the inner knots.
  for (std::size_t i = 1; i + 1 < t.size(); ++i)
    CHECK(m->acceleration(t[i] - 1e-12) == Approx(m->acceleration(t[i] + 1e-12)).margin(1e-6));
  // A cubic with zero end slopes is reproduced exactly: g = 3τ² − 2τ³ on [0, 1].
  std::vector<double> tc, gc;
  for (int i = 0; i <= 4; ++i) {
    const double tau = i / 4.0;
    tc.push_back(tau);
    gc.push_back(3 * tau * tau - 2 * tau * tau * tau);
  }
  const auto cubic = dae::table(tc, gc);
  for (double tau : {0.1, 0.33, 0.5, 0.77, 0.95})
    CHECK(cubic->value(tau) == Approx(3 * tau * tau - 2 * tau * tau * tau).margin(1e-14));
  CHECK_THROWS_AS(dae::table({0.0}, {1.0}), Error);
  CHECK_THROWS_AS(dae::table({0.0, 0.0}, {1.0, 2.0}), Error);
  CHECK_THROWS_AS(dae::table({0.1, 0.2}, {1.0, 2.0}), Error);
}
