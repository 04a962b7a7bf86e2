#include "flexarm/control/controller.hpp"

#include <cmath>

#include <catch2/catch.hpp>

using flexarm::control::Controller;
using flexarm::control::Linearization;

namespace {

/// u = (a m₀² + b x₀, c m₁), ẋ₀ = m₀ − x₀: smooth, with known derivatives.
struct Polynomial final : Controller {
  double a = 3.0, b = -2.0, c = 0.5;
  std::vector<std::string> readings() const override { return {"p", "q"}; }
  std::vector<std::string> actuators() const override { return {"one", "two"}; }
  int n_states() const override { return 1; }
  void initial_states(Vector x) const override { x[0] = 0.25; }
  void command(double, const ConstVector& m, const ConstVector& x, Vector u) const override
  {
    u[0] = a * m[0] * m[0] + b * x[0];
    u[1] = c * m[1];
  }
  void state_rates(double, const ConstVector& m, const ConstVector& x, Vector x_dot) const override
  {
    x_dot[0] = m[0] - x[0];
  }
  std::string name() const override { return "polynomial"; }
};

}  // namespace

TEST_CASE("Linearization::resize sizes every block and zeroes it", "[control]")
{
  Linearization lin;
  lin.resize(2, 3, 4);
  CHECK(lin.command_by_reading.rows() == 2);
  CHECK(lin.command_by_reading.cols() == 3);
  CHECK(lin.command_by_state.cols() == 4);
  CHECK(lin.rate_by_reading.rows() == 4);
  CHECK(lin.rate_by_state.rows() == 4);
  CHECK(lin.command_by_reading.cwiseAbs().sum() == 0.0);
  CHECK(lin.work.m.size() == 3);
  CHECK(lin.work.u.size() == 2);
  CHECK(lin.work.g.size() == 4);
}

TEST_CASE("The default linearisation differentiates command and rates by forward differences", "[control]")
{
  const Polynomial p;
  Eigen::VectorXd m(2), x(1);
  m << 1.5, -0.7;
  x << 0.3;
  Linearization lin;
  lin.resize(2, 2, 1);
  p.linearize(0.0, m, x, lin);
  // Exact: ∂u₀/∂m₀ = 2a m₀, ∂u₀/∂x₀ = b, ∂u₁/∂m₁ = c, ∂ẋ/∂m₀ = 1, ∂ẋ/∂x = −1. The forward
  // difference with h = 1e-7·max(1, |m|) errs by a·h on the quadratic term (≈ 5e-7) and by
  // round-off ε/h ≈ 1e-9 elsewhere.
  INFO("du/dm = " << lin.command_by_reading << ", du/dx = " << lin.command_by_state.transpose());
  CHECK(lin.command_by_reading(0, 0) == Approx(2 * p.a * m[0]).margin(1e-6));
  CHECK(lin.command_by_reading(0, 1) == Approx(0.0).margin(1e-8));
  CHECK(lin.command_by_reading(1, 1) == Approx(p.c).margin(1e-8));
  CHECK(lin.command_by_state(0, 0) == Approx(p.b).margin(1e-8));
  CHECK(lin.rate_by_reading(0, 0) == Approx(1.0).margin(1e-8));
  CHECK(lin.rate_by_reading(0, 1) == Approx(0.0).margin(1e-8));
  CHECK(lin.rate_by_state(0, 0) == Approx(-1.0).margin(1e-8));
  // The inputs are left as they were (the workspace holds the perturbed copies).
  CHECK(m[0] == 1.5);
  CHECK(x[0] == 0.3);
}

TEST_CASE("Controller defaults: zero initial states and rates", "[control]")
{
  struct Constant final : Controller {
    std::vector<std::string> readings() const override { return {}; }
    std::vector<std::string> actuators() const override { return {"a"}; }
    void command(double, const ConstVector&, const ConstVector&, Vector u) const override { u[0] = 4.0; }
    std::string name() const override { return "constant"; }
  } k;
  CHECK(k.n_states() == 0);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 7.0), g = Eigen::VectorXd::Constant(3, 7.0);
  k.initial_states(x);
  k.state_rates(0.0, Eigen::VectorXd(0), x, g);
  CHECK(x.cwiseAbs().sum() == 0.0);
  CHECK(g.cwiseAbs().sum() == 0.0);
  const Polynomial p;
  Eigen::VectorXd x0(1);
  p.initial_states(x0);
  CHECK(x0[0] == 0.25);
}
