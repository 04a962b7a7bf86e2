// The residual and Jacobian run inside IDA's inner loop: they must not touch the heap.
#include <catch2/catch.hpp>

#include "flexarm/dae/closed_loop_dae.hpp"
#include "../support/morita.hpp"
#include "../support/slider_contact.hpp"

#ifdef FLEXARM_COUNTING_MALLOC
#include "../support/counting_malloc.hpp"
#endif

using namespace flexarm;

namespace {

/// A controller with a state and no analytic linearisation: the default finite differences run.
struct IntegralHub final : control::Controller {
  std::vector<std::string> readings() const override { return {"theta", "theta_dot", "root_moment_gauge"}; }
  std::vector<std::string> actuators() const override { return {"hub_torque"}; }
  int n_states() const override { return 1; }
  void command(double, const ConstVector& m, const ConstVector& x, Vector u) const override
  {
    u[0] = -20 * (m[0] - 0.09) - 10 * m[1] - 2 * x[0] - 0.5 * (m[2] - 1.7) + 1.7;
  }
  void state_rates(double, const ConstVector& m, const ConstVector&, Vector x_dot) const override
  {
    x_dot[0] = m[0] - 0.09;
  }
  std::string name() const override { return "integral"; }
};

void check_no_allocation(const dae::ClosedLoopDae& dae, const std::string& what)
{
  const Eigen::Index n = dae.size();
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(n, 0.01), yp = Eigen::VectorXd::Constant(n, -0.02);
  Eigen::VectorXd r(n);
  std::vector<double> values(dae.jacobian_pattern().nnz());
  dae.residual(0.1, y, yp, r);  // warm: nothing is lazily allocated later either
#ifdef FLEXARM_COUNTING_MALLOC
  const long in_residual = test_support::allocations_in([&] { dae.residual(0.1, y, yp, r); });
  const long in_jacobian = test_support::allocations_in([&] { dae.jacobian_values(0.1, 1e3, y, yp, values.data()); });
  // The counter works: a vector of n doubles is one allocation.
  const long in_vector = test_support::allocations_in([&] {
    Eigen::VectorXd v(n);
    v.setZero();
  });
  INFO(what << ": " << in_residual << " allocations in residual(), " << in_jacobian << " in jacobian_values()");
  CHECK(in_vector == 1);
  CHECK(in_residual == 0);
  CHECK(in_jacobian == 0);
#else
  WARN(what << ": allocation counting is not built in this configuration (sanitizers)");
  dae.jacobian_values(0.1, 1e3, y, yp, values.data());
#endif
}

}  // namespace

TEST_CASE("Residual and Jacobian calls allocate nothing", "[dae][allocation]")
{
  using namespace flexarm::models::morita2002;
  Morita2002 spec;
  spec.discretization.elements = 6;
  const auto morita = spec.build();
  check_no_allocation(dae::ClosedLoopDae(morita.system, *morita.controller, morita.instrument), "Morita PDS");
  const IntegralHub integral;
  check_no_allocation(dae::ClosedLoopDae(morita.system, integral, morita.instrument), "Morita, default linearisation");
  const auto slider = test_support::slider_contact::SliderContact().build();
  check_no_allocation(dae::ClosedLoopDae(slider.system, *slider.controller, slider.instrument), "slider model");
}
