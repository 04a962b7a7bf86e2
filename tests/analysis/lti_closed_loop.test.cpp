#include "flexarm/analysis/lti_closed_loop.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "flexarm/analysis/closed_loop_modes.hpp"
#include "flexarm/analysis/closed_loop_spectrum.hpp"
#include "flexarm/analysis/propagator.hpp"
#include "flexarm/models/morita2002/closed_forms.hpp"
#include "../support/morita.hpp"
#include "../support/slider_contact.hpp"

using namespace flexarm;
using test_support::morita_scenario;

namespace {

/// The system's reading `name` of a closed-loop state.
double read(const models::BuiltModel& model, const std::string& name, const analysis::LtiClosedLoop::State& s)
{
  return analysis::read(model.system.reading(name).functional, s);
}

/// The closed loop at its equilibrium without disturbance.
analysis::LtiClosedLoop::State equilibrium_state(const analysis::LtiClosedLoop& loop)
{
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(loop.E.cols());
  return analysis::state(loop, analysis::equilibrium(loop, d), d);
}

}  // namespace

TEST_CASE("IDA runs agree with the exact solution of the semi-discrete closed loop", "[analysis][simulate]")
{
  // The integrator's own error, separated from the discretisation's: same N, exact in time.
  for (const char* sensor : {"consistent_reaction", "strain_gauge"}) {
    const auto sc =
        morita_scenario("pds_step.yaml", {"solver.method=ida", "discretization.modes=all", "discretization.elements=6",
                                          "solver.t_end=0.5", std::string("sensors.root_moment=") + sensor});
    const auto model = sc.spec->build();
    const analysis::LtiClosedLoop exact = analysis::linearize(model.system, *model.controller, model.instrument);
    const analysis::ModalResponse response = analysis::modal_response(exact);
    const auto tr = test_support::run(model, sc.simulation);
    const std::size_t t = tr.col("t"), theta = tr.col("theta"), force = tr.col("contact_force"),
                      filtered = tr.col("contact_force_filtered");
    double dtheta = 0, dforce = 0, dfiltered = 0;
    for (const auto& r : tr.rows) {
      const auto e = analysis::from_rest(exact, response, r[t]);
      dtheta = std::max(dtheta, std::abs(r[theta] - read(model, "theta", e)));
      dforce = std::max(dforce, std::abs(r[force] - read(model, "contact_force", e)));
      dfiltered = std::max(dfiltered, std::abs(r[filtered] - e.filtered));
    }
    INFO(sensor << ": max |theta - exact| = " << dtheta << " rad, max |f - exact| = " << dforce << " N, filtered "
                << dfiltered << " N");
    CHECK(dtheta < 1e-7);  // the config's rtol = 1e-6 on θ ~ 0.1 rad: a local tolerance of 1e-7
    CHECK(dforce < 1e-3);
    CHECK(dfiltered < 1e-4);
  }
}

TEST_CASE("Closed-loop spectrum: stable, and the equilibrium is the desired state", "[analysis]")
{
  for (double ks : {0.0, 5.0}) {
    const auto sc =
        morita_scenario("pds_step.yaml", {"discretization.modes=all", "discretization.modes=all",
                                          "discretization.elements=8", "controller.ks=" + std::to_string(ks)});
    const auto model = sc.spec->build();
    const analysis::LtiClosedLoop lti = analysis::linearize(model.system, *model.controller);
    double slowest = -1e300, radius = 0;
    double slowest_low = -1e300;  // among the modes below 100 rad/s
    for (const auto& l : analysis::eigensystem(lti).values) {
      slowest = std::max(slowest, l.real());
      radius = std::max(radius, std::abs(l));
      if (std::abs(l.imag()) < 100) slowest_low = std::max(slowest_low, l.real());
    }
    INFO("K_s = " << ks << ": largest real part " << slowest << " (spectral radius " << radius
                  << "), among |Im| < 100 rad/s: " << slowest_low);
    // No growing mode beyond the eigensolver's round-off (ε·|λ|max); the high modes barely
    // move the hub, so the hub damper hardly damps them.
    CHECK(slowest <= 1e-12 * radius);
    // The slow torsion-like mode: about 0.2 /s under PDS (DESIGN.md), four times slower under PD.
    CHECK(slowest_low < -0.05);
    const auto& morita = sc.model_as<models::morita2002::Morita2002>();
    const double theta_d = models::morita2002::desired_state(morita.arm, morita.desired_force).theta_d;
    CHECK(read(model, "contact_force", equilibrium_state(lti)) == Approx(2.0).epsilon(1e-8));
    CHECK(read(model, "theta", equilibrium_state(lti)) == Approx(theta_d).epsilon(1e-8));
  }
}

TEST_CASE("The force instrument never changes the mechanics' propagator, whatever its bandwidth", "[analysis]")
{
  // It reads the mechanics and never feeds them: the mechanical blocks of propagator() are those
  // without an instrument bit for bit (one exponential of both moved θ(0.2 s) from 0.088 to
  // 0.025 rad at 1e8 rad/s), and the instrument's rows are those of the eigen-decomposition.
  const auto sc = morita_scenario("pds_step.yaml", {"discretization.modes=all", "discretization.elements=4"});
  const auto model = sc.spec->build();
  const analysis::LtiClosedLoop bare = analysis::linearize(model.system, *model.controller);
  const double h = 1e-3;
  const auto reference = analysis::propagator(bare, h);
  const Eigen::Index n = bare.size();
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(model.system.n_actuators());
  Eigen::VectorXd input = Eigen::VectorXd::Zero(1 + d.size());
  input[0] = 1.0;
  for (double bandwidth : {200.0, 5000.0, 1e8, 1e300}) {
    const analysis::LtiClosedLoop loop =
        analysis::linearize(model.system, *model.controller, {"contact_force", bandwidth});
    const auto s = analysis::propagator(loop, h);
    INFO("bandwidth " << bandwidth);
    REQUIRE(loop.size() == n + 2);
    CHECK(s.phi.topLeftCorner(n, n) == reference.phi);
    CHECK(s.gamma.topRows(n) == reference.gamma);
    CHECK(s.phi.topRightCorner(n, 2).isZero(0.0));
    // Over 50 steps from rest, the filtered force against from_rest (an eigen-decomposition
    // with the instrument's own poles and eigenvectors): the same to 1e-10 of f_d = 2 N.
    Eigen::VectorXd z = analysis::rest(loop, d);
    const std::optional<analysis::ModalResponse> response =
        bandwidth < 1e100 ? std::optional(analysis::modal_response(loop)) : std::nullopt;
    double worst = 0.0;
    for (int k = 1; k <= 50; ++k) {
      z = s.phi * z + s.gamma * input;
      if (bandwidth < 1e100)  // the eigen-decomposition's basis is too ill-conditioned beyond
        worst = std::max(worst, std::abs(analysis::state(loop, z, d).filtered -
                                         analysis::from_rest(loop, *response, k * h).filtered));
      else  // ω = 1e300: the instrument follows the force exactly
        worst = std::max(worst, std::abs(analysis::state(loop, z, d).filtered -
                                         read(model, "contact_force", analysis::state(loop, z, d))));
    }
    CHECK(worst < 2e-10);
  }
}

TEST_CASE("Each closed-loop eigenvalue carries a round-off bound that covers its error", "[analysis]")
{
  // The slider pressing a spring-held plate: one coordinate, (M + m_w) s̈ + k_d ṡ + (k_p + k_w) s,
  // whose eigenvalues are known in closed form. Damped 1e9 times critically, the slow root
  // −k/c is a tiny eigenvalue of a matrix of norm c/m: its computed real part is off by far
  // more than ε|λ|, and its bound must say so.
  for (double kd : {40.0, 1e12}) {
    test_support::slider_contact::SliderContact spec;
    spec.kd = kd;
    const auto m = spec.build();
    const analysis::ClosedLoopSpectrum sp = analysis::closed_loop_spectrum(m.system, *m.controller);
    const double mass = spec.parameters.slider_mass + spec.parameters.plate_mass;
    const double k = spec.kp + spec.parameters.plate_stiffness;
    const double disc = kd * kd - 4.0 * mass * k;
    std::vector<std::complex<double>> exact;
    if (disc < 0.0) {
      exact.emplace_back(-kd / (2 * mass), std::sqrt(-disc) / (2 * mass));
    } else {  // without cancellation: the fast root and k/(mass · fast)
      const double fast = -(kd + std::sqrt(disc)) / (2 * mass);
      exact.emplace_back(fast, 0.0);
      exact.emplace_back(k / (mass * fast), 0.0);
    }
    REQUIRE(sp.eigenvalues.size() == exact.size());
    for (std::size_t i = 0; i < exact.size(); ++i) {
      std::size_t nearest = 0;
      for (std::size_t j = 0; j < sp.eigenvalues.size(); ++j)
        if (std::abs(sp.eigenvalues[j] - exact[i]) < std::abs(sp.eigenvalues[nearest] - exact[i])) nearest = j;
      const double error = std::abs(sp.eigenvalues[nearest] - exact[i]), bound = sp.errors[nearest];
      INFO("k_d = " << kd << ": eigenvalue " << sp.eigenvalues[nearest] << ", exact " << exact[i] << ", error " << error
                    << ", bound " << bound);
      CHECK(error <= bound);
      if (kd < 1e3) CHECK(bound <= 1e-13 * sp.largest);  // well-conditioned: a bound at round-off
    }
    CHECK(sp.abscissa_low <= sp.abscissa);
    CHECK(sp.abscissa <= sp.abscissa_high);
  }
}

TEST_CASE("The eigenvalues' round-off bounds are first-order perturbation bounds", "[analysis]")
{
  // A perturbation of A the size of the eigensolver's backward error, ε‖A‖_F, moves each
  // eigenvalue, as two solves see it, by at most its bound (first order, with the bound's
  // margin for the solves' own round-off): checked with a random one, on Morita's
  // arm undamped (bounds at round-off) and damped at α = 1e8 1/s (1e7 times critically: the
  // slow members of the overdamped pairs are ill-conditioned).
  for (const char* alpha : {"0", "1e8"}) {
    const auto sc = morita_scenario("pds_step.yaml", {"discretization.modes=all", "discretization.elements=4",
                                                      std::string("damping.rayleigh.alpha=") + alpha});
    const auto model = sc.spec->build();
    const analysis::LtiClosedLoop loop = analysis::linearize(model.system, *model.controller);
    const Eigen::MatrixXd A = analysis::system_matrix(loop);
    const analysis::Eigensystem modes = analysis::eigensystem(loop);
    const Eigen::VectorXcd& lambda = modes.values;
    const Eigen::VectorXd& bound = modes.errors;
    Eigen::MatrixXd R = Eigen::MatrixXd::Random(A.rows(), A.cols());
    R *= std::numeric_limits<double>::epsilon() * A.norm() / R.norm();
    const Eigen::VectorXcd moved = Eigen::EigenSolver<Eigen::MatrixXd>(A + R, false).eigenvalues();
    double worst = 0.0, largest = 0.0;
    for (Eigen::Index i = 0; i < lambda.size(); ++i) {
      double nearest = HUGE_VAL;
      for (Eigen::Index j = 0; j < moved.size(); ++j) nearest = std::min(nearest, std::abs(moved[j] - lambda[i]));
      worst = std::max(worst, nearest / bound[i]);
      largest = std::max(largest, bound[i] / std::abs(lambda[i]));
    }
    INFO("alpha = " << alpha << ": the largest move / bound " << worst << ", the largest bound / |lambda| " << largest);
    CHECK(worst <= 1.0);
    if (std::string(alpha) == "0") CHECK(largest < 1e-10);
    else CHECK(largest > 1e-8);  // the slow overdamped roots: not to round-off
  }
}

TEST_CASE("A reading's modal residues rebuild its response from rest, and the envelope bounds it",
          "[analysis][settling]")
{
  // f(t) = f(∞) + Σ r_k e^{λ_k t} against from_rest (the same decomposition's z(t) read through
  // the full state, λ recovered): equal to round-off. The envelope Σ|r_k| e^{re λ_k t} bounds
  // |f(t) − f(∞)| at every t, so the sampled response is inside the band from the estimate on.
  const auto sc = morita_scenario("pds_step.yaml", {"discretization.modes=all", "discretization.elements=6"});
  const auto model = sc.spec->build();
  const analysis::LtiClosedLoop loop = analysis::linearize(model.system, *model.controller, model.instrument);
  const analysis::ModalResponse response = analysis::modal_response(loop);
  const auto& force = model.system.reading("contact_force").functional;
  const Eigen::VectorXcd r = analysis::residues(loop, response, force);
  REQUIRE(r.size() == loop.size());
  const double final = analysis::read(force, equilibrium_state(loop));
  CHECK(final == Approx(2.0).epsilon(1e-8));
  for (double t : {0.0, 0.01, 0.3, 2.0}) {
    const std::complex<double> sum = (r.array() * (response.modes.values.array() * t).exp()).sum();
    INFO("t = " << t);
    CHECK(std::abs(sum.imag()) < 1e-10);
    CHECK(final + sum.real() == Approx(analysis::read(force, analysis::from_rest(loop, response, t))).margin(1e-9));
  }
  const analysis::ClosedLoopSpectrum spectrum =
      analysis::closed_loop_spectrum(model.system, *model.controller, model.instrument);
  REQUIRE(spectrum.amplitudes.size() == spectrum.eigenvalues.size());
  CHECK(spectrum.response == "contact_force");
  CHECK(spectrum.response_final == Approx(final).epsilon(1e-12));
  // The instrument's pair −ω(1 − i)/√2 is labelled and carries nothing of the raw force.
  std::size_t instrument = 0;
  for (std::size_t i = 0; i < spectrum.sources.size(); ++i)
    if (spectrum.sources[i] == "instrument") {
      ++instrument;
      CHECK(std::abs(spectrum.eigenvalues[i] -
                     model.instrument.bandwidth * std::complex<double>(-1, 1) / std::sqrt(2.0)) < 1e-9);
      CHECK(spectrum.amplitudes[i] == 0.0);
    }
  CHECK(instrument == 1);
  const analysis::SettlingEstimate settling = analysis::settling_estimate(spectrum, 0.02);
  REQUIRE(std::isfinite(settling.time));
  REQUIRE(!settling.dominant.empty());
  double shares = 0.0;
  for (const double s : settling.shares) shares += s;
  CHECK(shares <= 1.0 + 1e-12);
  CHECK(settling.shares.front() >= settling.shares.back());
  for (int k = 0; k <= 400; ++k) {
    const double t = settling.time * (1.0 + 0.01 * k);
    CHECK(std::abs(analysis::read(force, analysis::from_rest(loop, response, t)) - final) <=
          0.02 * final * (1.0 + 1e-9));
  }
  // The envelope is met: just before the estimate, its value is above the band (the bisection's end).
  double envelope = 0.0;
  for (std::size_t k = 0; k < spectrum.amplitudes.size(); ++k)
    envelope += spectrum.amplitudes[k] * std::exp(spectrum.eigenvalues[k].real() * settling.time * (1 - 1e-6));
  CHECK(envelope > 0.02 * final);
}

TEST_CASE("The closed loop as data: its state satisfies the DAE, rate() is A z + f(d), the equilibrium its zero",
          "[analysis][lti_closed_loop]")
{
  // The slider pressing its plate (tests/support/slider_contact.hpp) with the instrument, at a
  // state away from zero and a disturbance of 3 N on the slider.
  const test_support::slider_contact::SliderContact spec;
  const models::BuiltModel model = spec.build();
  const analysis::LtiClosedLoop loop = analysis::linearize(model.system, *model.controller, model.instrument);
  REQUIRE(loop.size() == 4);  // one coordinate survives s = y: (σ η, η̇) and the instrument's two
  const Eigen::VectorXd d = Eigen::VectorXd::Constant(1, 3.0);
  Eigen::VectorXd z(4);
  z << 0.02, -0.3, 7.0, 0.5;
  const analysis::LtiClosedLoop::State s = analysis::state(loop, z, d);
  const dae::MechanicalSystem& sys = model.system;
  // G q = 0, G v = 0, G v̇ = 0 and M v̇ + K q = B(u + d) + Gᵀλ, the DAE's rows.
  CHECK(std::abs(s.q[0] - s.q[1]) <= 1e-15 * s.q.norm());
  CHECK(std::abs(s.v[0] - s.v[1]) <= 1e-15 * s.v.norm());
  CHECK(std::abs(s.a[0] - s.a[1]) <= 1e-14 * s.a.norm());
  const Eigen::VectorXd balance = sys.M * s.a + sys.K * s.q - sys.B * (s.u + s.d) - sys.G.transpose() * s.lambda;
  const double forces = (sys.M * s.a).norm() + (sys.K * s.q).norm() + (sys.B * (s.u + s.d)).norm();
  INFO("the equations' residual " << balance.transpose() << " at forces of " << forces << " N");
  CHECK(balance.norm() <= 1e-13 * forces);
  // The law F = −k_p(s − s_d) − k_d ṡ + f_d, and the instrument's reading the state's.
  CHECK(s.u[0] == Approx(-spec.kp * (s.q[0] - spec.desired_force / spec.parameters.plate_stiffness) - spec.kd * s.v[0] +
                         spec.desired_force)
                      .epsilon(1e-13));
  CHECK(s.filtered == z[2]);
  // rate() and system_matrix()/forcing() are one system, and the equilibrium is its zero.
  const Eigen::VectorXd zdot = analysis::rate(loop, z, d);
  CHECK((zdot - (analysis::system_matrix(loop) * z + analysis::forcing(loop, d))).norm() <= 1e-13 * zdot.norm());
  const Eigen::VectorXd zinf = analysis::equilibrium(loop, d);
  CHECK(analysis::rate(loop, zinf, d).norm() <= 1e-13 * zdot.norm());
  // There, the statics in closed form: (k_w + k_p) s = k_w s_d + k_p s_d + d, f = k_w s.
  const double k_w = spec.parameters.plate_stiffness, s_inf = spec.desired_force / k_w + d[0] / (k_w + spec.kp);
  const analysis::LtiClosedLoop::State at_rest = analysis::state(loop, zinf, d);
  CHECK(at_rest.q[0] == Approx(s_inf).epsilon(1e-13));
  CHECK(analysis::read(sys.reading("contact_force").functional, at_rest) == Approx(k_w * s_inf).epsilon(1e-13));
  CHECK(at_rest.filtered == Approx(k_w * s_inf).epsilon(1e-13));
}
