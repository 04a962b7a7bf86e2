#include "flexarm/analysis/propagator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include <catch2/catch.hpp>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/control/no_control.hpp"
#include "../support/slider_contact.hpp"

using namespace flexarm;
namespace sc = test_support::slider_contact;

TEST_CASE("propagator: two steps are one step of their sum, and the equilibrium is a fixed point",
          "[analysis][propagator]")
{
  // The semigroup property e^{A(h₁+h₂)} = e^{Ah₂}e^{Ah₁} (Γ likewise) checks the augmented
  // matrix's input columns and, with the instrument, its rows built around the mechanics'
  // squaring; the slider pressing its plate under a constant disturbance d = 3 N.
  const sc::SliderContact spec;
  const models::BuiltModel model = spec.build();
  for (const double bandwidth : {0.0, 100.0, 1e5}) {
    const analysis::LtiClosedLoop loop =
        analysis::linearize(model.system, *model.controller, {"contact_force", bandwidth});
    const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 3.0);
    Eigen::VectorXd input(2);
    input << 1.0, d[0];
    const double h1 = 0.013, h2 = 0.029;
    const auto p1 = analysis::propagator(loop, h1), p2 = analysis::propagator(loop, h2),
               p12 = analysis::propagator(loop, h1 + h2);
    const Eigen::VectorXd z0 = analysis::rest(loop, d);
    const Eigen::VectorXd twice = p2.phi * (p1.phi * z0 + p1.gamma * input) + p2.gamma * input;
    const Eigen::VectorXd once = p12.phi * z0 + p12.gamma * input;
    INFO("bandwidth " << bandwidth << ": two steps " << twice.transpose() << ", one " << once.transpose());
    REQUIRE(once.size() == loop.size());
    // ‖e^{Ah}‖ ~ 1 on this lightly damped loop: agreement to a few ε of the state's scale.
    CHECK((twice - once).norm() <= 1e-13 * (1.0 + once.norm()));
    const Eigen::VectorXd zinf = analysis::equilibrium(loop, d);
    const Eigen::VectorXd stays = p12.phi * zinf + p12.gamma * input;
    CHECK((stays - zinf).norm() <= 1e-13 * zinf.norm());
  }
}

TEST_CASE("A sampled controller's one-period map from the data, against the zero-order hold in closed form",
          "[analysis][propagator]")
{
  // The recipe of analysis/lti_closed_loop.hpp: the plant under control::NoControl, so that d
  // is the applied force, and propagator(loop, T) the map of one period under a held force.
  // The slider on its plate is one mass m = M + m_w on the spring k_w: under a force F held
  // from (s, v), s(T) = F/k + (s − F/k) cos ωT + v/ω sin ωT, v(T) = −(s − F/k) ω sin ωT + v cos ωT.
  // A PD law sampled every T, F_k = f_d − k_p(s_k − s_d) − k_d v_k, closes both to a 2×2 map
  // whose eigenvalues must agree.
  const sc::SliderContact spec;
  const dae::MechanicalSystem system = sc::assemble(spec.parameters);
  const analysis::LtiClosedLoop plant = analysis::linearize(system, control::NoControl{});
  const double m = spec.parameters.slider_mass + spec.parameters.plate_mass, k = spec.parameters.plate_stiffness;
  const double omega = std::sqrt(k / m), T = 0.02, c = std::cos(omega * T), s = std::sin(omega * T);
  const double f_d = spec.desired_force, s_d = f_d / k;
  const analysis::Propagator period = analysis::propagator(plant, T);
  REQUIRE(plant.size() == 2);
  // The law's row in z: s and v are linear in z (no constant: q = 0, v = 0 at z = 0).
  const auto& read_s = system.reading("s").functional;
  const auto& read_v = system.reading("s_dot").functional;
  const Eigen::VectorXd no_force = Eigen::VectorXd::Zero(1);
  Eigen::RowVector2d s_row, v_row;
  for (Eigen::Index i = 0; i < 2; ++i) {
    const analysis::LtiClosedLoop::State unit = analysis::state(plant, Eigen::Vector2d::Unit(i), no_force);
    s_row[i] = analysis::read(read_s, unit);
    v_row[i] = analysis::read(read_v, unit);
  }
  Eigen::VectorXd z = analysis::rest(plant, no_force);
  double s_exact = 0.0, v_exact = 0.0, worst = 0.0;
  for (int step = 0; step < 200; ++step) {
    const double F = f_d - spec.kp * (s_row.dot(z) - s_d) - spec.kd * v_row.dot(z);
    Eigen::Vector2d input(1.0, F);
    z = period.phi * z + period.gamma * input;
    const double offset = s_exact - F / k;
    const double s_next = F / k + offset * c + v_exact / omega * s;
    v_exact = -offset * omega * s + v_exact * c;
    s_exact = s_next;
    worst = std::max(worst, std::abs(s_row.dot(z) - s_exact));
  }
  INFO("s after 200 periods: " << s_row.dot(z) << " from the data, " << s_exact << " in closed form; worst " << worst);
  CHECK(worst <= 1e-12 * s_d);
  CHECK(s_row.dot(z) == Approx(s_d).epsilon(1e-3));  // the sampled loop has settled on f_d/k_w
  // The closed one-period maps: Φ + Γ_d K in z, and the closed form's in (s, v).
  const Eigen::Matrix2d Phi_cl = period.phi - period.gamma.col(1) * (spec.kp * s_row + spec.kd * v_row);
  Eigen::Matrix2d exact_cl;
  exact_cl << c - (1.0 - c) * spec.kp / k, s / omega - (1.0 - c) * spec.kd / k,  //
      -omega * s - omega * s * spec.kp / k, c - omega * s * spec.kd / k;
  const auto eigenvalues = [](const Eigen::Matrix2d& A) {
    const double half = 0.5 * A.trace(), det = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
    const std::complex<double> root = std::sqrt(std::complex<double>(half * half - det));
    return std::array<std::complex<double>, 2>{half + root, half - root};
  };
  const auto mu = eigenvalues(Phi_cl), mu_exact = eigenvalues(exact_cl);
  for (int i = 0; i < 2; ++i) {
    INFO("z-plane eigenvalue " << mu[std::size_t(i)] << ", closed form " << mu_exact[std::size_t(i)]);
    CHECK(std::abs(mu[std::size_t(i)] - mu_exact[std::size_t(i)]) <= 1e-12);
    CHECK(std::abs(mu[std::size_t(i)]) < 1.0);  // stable at this period
  }
}
