#include "flexarm/dae/closed_loop_dae.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include "flexarm/analysis/statics.hpp"
#include "flexarm/assembly/morita_arm.hpp"
#include "flexarm/control/pds_controller.hpp"
#include "../support/morita.hpp"

using namespace flexarm;

namespace {

/// A controller with a state (integral of the angle error) and a smooth saturation, to
/// exercise the default finite-difference linearisation and the state rows.
struct SaturatedPid final : control::Controller {
  double theta_d = 0.09, feedforward = 1.7;
  int n_states() const override { return 1; }
  control::Command command(double, const control::Measurement& m, const ConstVector& x) const override
  {
    const double raw = -20 * (m.theta - theta_d) - 10 * m.theta_dot - 2 * x[0] -
                       0.5 * (m.root_moment - feedforward) + feedforward;
    return {8.0 * std::tanh(raw / 8.0)};
  }
  void state_rates(double, const control::Measurement& m, const ConstVector&, Vector x_dot) const override
  {
    x_dot[0] = m.theta - theta_d;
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
  const auto d = analysis::desired_state(arm, 2.0);
  const control::PdsController pds({20, 10, 5}, d.theta_d, d.root_moment_d);
  for (auto sensor : {assembly::RootMomentSensor::consistent_reaction, assembly::RootMomentSensor::strain_gauge}) {
    const auto disc = assembly::assemble_morita(arm, 3, {sensor, 0.1});
    check_jacobian(dae::ClosedLoopDae(disc.system, pds));
  }
  const SaturatedPid pid;
  const auto disc = assembly::assemble_morita(arm, 3);
  check_jacobian(dae::ClosedLoopDae(disc.system, pid));
  check_jacobian(dae::ClosedLoopDae(disc.system, pds, {control::Channel::contact_force, 50.0}));
}

TEST_CASE("Default finite-difference linearisation agrees with PDS's analytic one", "[control][pds]")
{
  const control::PdsController pds({20, 10, 5}, 0.09, 1.7);
  control::Measurement m;
  m.theta = 0.05;
  m.root_moment = 1.2;
  const Eigen::VectorXd x(0);
  const control::Linearization exact = pds.linearize(0.0, m, x);
  const control::Linearization fd = pds.control::Controller::linearize(0.0, m, x);
  CHECK((exact.command_by_measurement - fd.command_by_measurement).norm() < 1e-6);
}

TEST_CASE("Consistent initial state satisfies every residual row", "[dae][closed_loop_dae]")
{
  const auto arm = test_support::morita_arm();
  const auto d = analysis::desired_state(arm, 2.0);
  const control::PdsController pds({20, 10, 5}, d.theta_d, d.root_moment_d);
  const SaturatedPid pid;
  const auto disc = assembly::assemble_morita(arm, 8);
  for (const control::Controller* c : {static_cast<const control::Controller*>(&pds),
                                       static_cast<const control::Controller*>(&pid)}) {
    dae::ClosedLoopDae dae(disc.system, *c);
    dae.set_disturbance({2.0});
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
  const auto d = analysis::desired_state(arm, fd);
  for (auto sensor : {assembly::RootMomentSensor::consistent_reaction, assembly::RootMomentSensor::strain_gauge})
    for (double ks : {0.0, 5.0})
      for (int N : {1, 4, 16}) {
        const auto disc = assembly::assemble_morita(arm, N, {sensor, 0.0});
        const control::PdsController ctl({20, 10, ks}, d.theta_d, d.root_moment_d);
        const dae::ClosedLoopDae dae(disc.system, ctl);
        const Eigen::VectorXd y = dae.steady_state(0.0);
        const Eigen::VectorXd yp = Eigen::VectorXd::Zero(dae.size());
        const auto m = dae.measure(y, yp);
        INFO("N = " << N << ", K_s = " << ks << ", f = " << m.contact_force << ", theta = " << m.theta);
        CHECK(std::abs(m.contact_force - fd) <= 1e-9 * fd);
        CHECK(std::abs(m.theta - d.theta_d) <= 1e-9 * d.theta_d);
      }
}
