#include "flexarm/dae/closed_loop_dae.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"
#include "flexarm/models/morita2002/closed_forms.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/pds_controller.hpp"
#include "../support/morita.hpp"

using namespace flexarm;
using namespace flexarm::models::morita2002;

namespace {

/// A controller with a state (integral of the angle error) and a smooth saturation, to
/// exercise the default finite-difference linearisation and the state rows.
struct SaturatedPid final : control::Controller {
  double theta_d = 0.09, feedforward = 1.7;
  std::vector<std::string> readings() const override { return {"theta", "theta_dot", "root_moment_reaction"}; }
  std::vector<std::string> actuators() const override { return {"hub_torque"}; }
  int n_states() const override { return 1; }
  void command(double, const ConstVector& m, const ConstVector& x, Vector u) const override
  {
    const double raw = -20 * (m[0] - theta_d) - 10 * m[1] - 2 * x[0] - 0.5 * (m[2] - feedforward) + feedforward;
    u[0] = 8.0 * std::tanh(raw / 8.0);
  }
  void state_rates(double, const ConstVector& m, const ConstVector&, Vector x_dot) const override
  {
    x_dot[0] = m[0] - theta_d;
  }
  std::string name() const override { return "saturated PID"; }
};

Eigen::VectorXd random_vector(Eigen::Index n, unsigned seed)
{
  std::srand(seed);
  return Eigen::VectorXd::Random(n);
}

void check_jacobian(const dae::ClosedLoopDae& dae)
{
  const Eigen::Index n = dae.size();
  const Eigen::VectorXd y = 0.1 * random_vector(n, 1), yp = 0.1 * random_vector(n, 2);
  const auto& p = dae.jacobian_pattern();
  for (double cj : {1.0, 1e3}) {
    std::vector<double> values(p.nnz());
    dae.jacobian_values(0.3, cj, y, yp, values.data());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index j = 0; j < n; ++j)
      for (auto k = p.col_ptr[std::size_t(j)]; k < p.col_ptr[std::size_t(j) + 1]; ++k)
        J(p.row_index[std::size_t(k)], j) += values[std::size_t(k)];
    // Central differences along (e_j, c_j e_j): exact for the linear part up to round-off.
    Eigen::MatrixXd fd(n, n);
    Eigen::VectorXd rp(n), rm(n);
    const double h = 1e-6;
    for (Eigen::Index j = 0; j < n; ++j) {
      Eigen::VectorXd y1 = y, y2 = y, yp1 = yp, yp2 = yp;
      y1[j] += h;
      y2[j] -= h;
      yp1[j] += cj * h;
      yp2[j] -= cj * h;
      dae.residual(0.3, y1, yp1, rp);
      dae.residual(0.3, y2, yp2, rm);
      fd.col(j) = (rp - rm) / (2 * h);
    }
    INFO("c_j = " << cj << ", |J - FD| = " << (J - fd).norm() << ", |J| = " << J.norm());
    CHECK((J - fd).norm() <= 1e-6 * J.norm());
  }
}

}  // namespace

TEST_CASE("ClosedLoopDae Jacobian matches finite differences", "[dae][closed_loop_dae]")
{
  const auto arm = test_support::morita_arm();
  const auto d = desired_state(arm, 2.0);
  for (const char* sensor : {"root_moment_reaction", "root_moment_gauge"}) {
    const PdsController pds({20, 10, 5}, d.theta_d, d.root_moment_d, sensor);
    const auto disc = assemble_morita(arm, 3, {0.1});
    check_jacobian(dae::ClosedLoopDae(disc.system, pds));
  }
  const PdsController pds({20, 10, 5}, d.theta_d, d.root_moment_d);
  const SaturatedPid pid;
  const auto disc = assemble_morita(arm, 3);
  check_jacobian(dae::ClosedLoopDae(disc.system, pid));
  check_jacobian(dae::ClosedLoopDae(disc.system, pds, {"contact_force", 50.0}));
}

TEST_CASE("Binding a controller to a model by name", "[dae][closed_loop_dae]")
{
  const auto disc = assemble_morita(test_support::morita_arm(), 2);
  // A reading or an actuator the model does not declare is a ConfigError naming it (and
  // the readings the model does declare).
  const PdsController wrong_sensor({20, 10, 5}, 0.09, 1.7, "root_moment");
  CHECK_THROWS_WITH(dae::ClosedLoopDae(disc.system, wrong_sensor),
                    Catch::Contains("controller PDS") && Catch::Contains("no reading 'root_moment'") &&
                        Catch::Contains("root_moment_gauge, root_moment_reaction"));
  CHECK_THROWS_AS(dae::ClosedLoopDae(disc.system, wrong_sensor), ConfigError);
  struct SliderForce final : control::Controller {
    std::vector<std::string> readings() const override { return {"theta"}; }
    std::vector<std::string> actuators() const override { return {"slider_force"}; }
    void command(double, const ConstVector&, const ConstVector&, Vector u) const override { u[0] = 0.0; }
    std::string name() const override { return "slider"; }
  } slider;
  CHECK_THROWS_WITH(dae::ClosedLoopDae(disc.system, slider), Catch::Contains("no actuator 'slider_force'"));
  const PdsController pds({20, 10, 5}, 0.09, 1.7);
  CHECK_THROWS_WITH(dae::ClosedLoopDae(disc.system, pds, {"contact_force_typo", 50.0}),
                    Catch::Contains("no reading 'contact_force_typo'"));
  const dae::ClosedLoopDae ok(disc.system, pds);
  REQUIRE(ok.bound_readings().size() == 3);
  CHECK(disc.system.readings[std::size_t(ok.bound_readings()[2])].name == "root_moment_reaction");
  CHECK(ok.bound_actuators() == std::vector<Eigen::Index>{0});
}

TEST_CASE("Default finite-difference linearisation agrees with PDS's analytic one", "[control][pds]")
{
  const PdsController pds({20, 10, 5}, 0.09, 1.7);
  Eigen::VectorXd m(3);
  m << 0.05, 0.0, 1.2;  // θ, θ̇, M_root
  const Eigen::VectorXd x(0);
  control::Linearization exact, fd;
  exact.resize(1, 3, 0);
  fd.resize(1, 3, 0);
  pds.linearize(0.0, m, x, exact);
  pds.control::Controller::linearize(0.0, m, x, fd);
  INFO("analytic " << exact.command_by_reading << ", finite differences " << fd.command_by_reading);
  CHECK(exact.command_by_reading(0, 0) == -20.0);
  CHECK((exact.command_by_reading - fd.command_by_reading).norm() < 1e-6);
}

TEST_CASE("Consistent initial state satisfies every residual row", "[dae][closed_loop_dae]")
{
  const auto arm = test_support::morita_arm();
  const auto d = desired_state(arm, 2.0);
  const PdsController pds({20, 10, 5}, d.theta_d, d.root_moment_d);
  const SaturatedPid pid;
  const auto disc = assemble_morita(arm, 8);
  for (const control::Controller* c :
       {static_cast<const control::Controller*>(&pds), static_cast<const control::Controller*>(&pid)}) {
    dae::ClosedLoopDae dae(disc.system, *c);
    dae.set_disturbance(Eigen::VectorXd::Constant(1, 2.0));
    Eigen::VectorXd y(dae.size()), yp(dae.size()), r(dae.size());
    dae.initial_state(0.0, y, yp);
    dae.residual(0.0, y, yp, r);
    INFO(c->name() << ": |F(0, y0, y0')| = " << r.norm());
    CHECK(r.norm() < 1e-12 * (1 + yp.norm()));
    // Acceleration-level constraint too (the hidden constraint of index 3).
    CHECK(std::abs((disc.system.G * yp.segment(dae.layout().v(), dae.layout().n_q))[0]) < 1e-12);
  }
}

TEST_CASE("The closed loop's equilibrium is the desired state", "[dae][closed_loop_dae]")
{
  const auto arm = test_support::morita_arm();
  const double fd = 2.0;
  const auto d = desired_state(arm, fd);
  for (const char* sensor : {"root_moment_reaction", "root_moment_gauge"})
    for (double ks : {0.0, 5.0})
      for (int N : {1, 4, 16}) {
        const auto disc = assemble_morita(arm, N, {0.0});
        const PdsController ctl({20, 10, ks}, d.theta_d, d.root_moment_d, sensor);
        const dae::ClosedLoopDae dae(disc.system, ctl);
        const Eigen::VectorXd y = dae.steady_state(0.0);
        const Eigen::VectorXd yp = Eigen::VectorXd::Zero(dae.size());
        const double f = dae.read(disc.system.find_reading("contact_force"), y, yp);
        const double theta = dae.read(disc.system.find_reading("theta"), y, yp);
        INFO(sensor << ", N = " << N << ", K_s = " << ks << ", f = " << f << ", theta = " << theta);
        CHECK(std::abs(f - fd) <= 1e-9 * fd);
        CHECK(std::abs(theta - d.theta_d) <= 1e-9 * d.theta_d);
      }
}
