#include "flexarm/models/arm/continuum.hpp"

#include <cmath>
#include <complex>
#include <optional>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "flexarm/dae/motion.hpp"
#include "flexarm/error.hpp"
#include "flexarm/math_constants.hpp"
#include "flexarm/models/arm/discretization.hpp"

using namespace flexarm;
using models::arm::ArmDescription;
using models::arm::ContinuumArm;
using models::arm::ContinuumClosedLoop;
using models::arm::Drive;
using Complex = std::complex<double>;
using Complex = std::complex<double>;
using Output = ContinuumClosedLoop::Output;

namespace {

/// A uniform Euler–Bernoulli arm on a motor, slider absent, no tip body: l = 1 m, ρ = 1 kg/m,
/// EI = 1 N·m², so that a bending frequency is ω = x² for the root x of its characteristic
/// equation in βl.
ArmDescription plain_arm(Drive motor = Drive::locked)
{
  ArmDescription a;
  a.motor.present = true;
  a.motor.inertia = 0.1;
  a.motor.drive.drive = motor;
  a.beam.length = 1.0;
  a.beam.mass_per_length = 1.0;
  a.beam.bending_stiffness = 1.0;
  return a;
}

std::shared_ptr<const ContinuumArm> continuum(const ArmDescription& a, double beta = 0.0,
                                              std::optional<double> gauge = std::nullopt)
{
  auto c = std::make_shared<ContinuumArm>();
  c->arm = a;
  c->stiffness_damping = beta;
  c->gauge_position = gauge;
  return c;
}

/// The root of f in [a, b] (f(a), f(b) of opposite signs) by bisection to a relative 1e-14.
double bisect(const std::function<double(double)>& f, double a, double b)
{
  double fa = f(a);
  REQUIRE(fa * f(b) < 0.0);
  while (b - a > 1e-14 * b) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm < 0.0) == (fa < 0.0)) a = m, fa = fm;
    else b = m;
  }
  return 0.5 * (a + b);
}

/// The frequencies of the undamped arm where det 𝒜(iω) changes sign, near each `expected`
/// (±2 %): on the imaginary axis every row of 𝒜 is real without a law, so is its determinant.
std::vector<double> sign_changes(const ContinuumClosedLoop& loop, const std::vector<double>& expected)
{
  std::vector<double> found;
  for (double w : expected) {
    const int members = loop.members_for(1.1 * w);
    const auto f = [&](double x) {
      const Complex d = loop.determinant(Complex(0.0, x), members);
      CHECK(std::abs(d.imag()) <= 1e-9 * std::abs(d));
      return d.real();
    };
    found.push_back(bisect(f, 0.98 * w, 1.02 * w));
  }
  return found;
}

/// The first roots of a characteristic equation g(x) = 0, one per bracket, by bisection.
std::vector<double> roots(const std::function<double(double)>& g,
                          const std::vector<std::pair<double, double>>& brackets)
{
  std::vector<double> r;
  for (const auto& [a, b] : brackets) r.push_back(bisect(g, a, b));
  return r;
}

/// The first three roots of a clamped-pinned beam's tan x = tanh x, x = βl: as
/// cos x sinh x − sin x cosh x = 0, x = 3.9266, 7.0686, 10.2102.
std::vector<double> clamped_pinned_roots()
{
  return roots([](double v) { return std::cos(v) * std::sinh(v) - std::sin(v) * std::cosh(v); },
               {{3.5, 4.5}, {6.5, 7.5}, {9.8, 10.6}});
}

/// A PD law on the motor, τ = c₀ − k_p θ − k_d θ̇ (stateless and affine), or a variant the
/// continuum must refuse.
struct MotorLaw final : control::Controller {
  double c0 = 0.3, kp = 2.0, kd = 0.5;
  bool linear = true;
  int states = 0;
  std::string reads = "theta", commands = "hub_torque";
  std::vector<std::string> readings() const override { return {reads, "theta_dot"}; }
  std::vector<std::string> actuators() const override { return {commands}; }
  int n_states() const override { return states; }
  void command(double, const ConstVector& m, const ConstVector&, Vector u) const override
  {
    u[0] = c0 - kp * m[0] - kd * m[1];
  }
  void state_rates(double, const ConstVector&, const ConstVector&, Vector x_dot) const override { x_dot.setZero(); }
  void linearize(double, const ConstVector&, const ConstVector&, control::Linearization& lin) const override
  {
    lin.command_by_reading(0, 0) = -kp;
    lin.command_by_reading(0, 1) = -kd;
  }
  bool is_linear() const override { return linear; }
  std::string name() const override { return "motor PD"; }
};

}  // namespace

TEST_CASE("ContinuumClosedLoop: det A(iw) vanishes at the exact frequencies of the beam's boundary problems",
          "[models][arm][continuum]")
{
  SECTION("motor locked, tip pinned by the contact: clamped-pinned, tan x = tanh x")
  {
    const auto x = clamped_pinned_roots();
    CHECK(x[0] == Approx(3.9266).epsilon(1e-4));
    const ContinuumClosedLoop loop(continuum(plain_arm()), nullptr, {});
    const auto w = sign_changes(loop, {x[0] * x[0], x[1] * x[1], x[2] * x[2]});
    for (std::size_t k = 0; k < x.size(); ++k) CHECK(w[k] == Approx(x[k] * x[k]).epsilon(1e-10));
  }
  SECTION("motor free without inertia, no law: pinned-pinned, x = nπ")
  {
    ArmDescription a = plain_arm(Drive::actuated);
    a.motor.inertia = 0.0;  // J s²Θ = τ + M(0) with τ = 0: M(0) = 0
    const ContinuumClosedLoop loop(continuum(a), nullptr, {});
    const std::vector<double> expected{pi * pi, 4 * pi * pi, 9 * pi * pi};
    const auto w = sign_changes(loop, expected);
    for (std::size_t k = 0; k < 3; ++k) CHECK(w[k] == Approx(expected[k]).epsilon(1e-10));
  }
  SECTION("torsion, uncoupled (no tip offsets): a clamped-free shaft, ω = (n − ½)π c/l")
  {
    // GJ = 1, ρκ² = 4: c = √(GJ/ρκ²) = 1/2; ω = π/4, 3π/4, both below the first bending mode (15.4).
    ArmDescription a = plain_arm();
    a.torsion.present = true;
    a.torsion.stiffness = 1.0;
    a.torsion.inertia_per_length = 4.0;
    const ContinuumClosedLoop loop(continuum(a), nullptr, {});
    const std::vector<double> expected{0.25 * pi, 0.75 * pi};
    const auto w = sign_changes(loop, expected);
    for (std::size_t k = 0; k < 2; ++k) CHECK(w[k] == Approx(expected[k]).epsilon(1e-10));
  }
}

TEST_CASE("ContinuumClosedLoop: Kelvin-Voigt damping moves each pole to s^2 + b w^2 s + w^2 = 0",
          "[models][arm][continuum]")
{
  // EI(1 + βs) w'''' + ρs² w = 0 with the clamped-pinned conditions (none of which involve
  // the stiffness): s²/(1 + βs) = −ω_n², so s = (−βω_n² + i√(4ω_n² − β²ω_n⁴))/2.
  const double beta = 0.01;
  const ContinuumClosedLoop loop(continuum(plain_arm(), beta), nullptr, {});
  const auto x_n = clamped_pinned_roots();
  for (double x : {x_n[0], x_n[1]}) {
    const double w2 = x * x * x * x;
    const Complex expected(-0.5 * beta * w2, 0.5 * std::sqrt(4 * w2 - beta * beta * w2 * w2));
    // Secant on det from ±1e-3 around the prediction; the members fixed (det's zeros do not
    // depend on them, its value does).
    const int members = loop.members_for(std::abs(expected));
    Complex s0 = expected * 1.001, s1 = expected * 0.999;
    Complex f0 = loop.determinant(s0, members), f1 = loop.determinant(s1, members);
    for (int it = 0; it < 40 && std::abs(s1 - s0) > 1e-15 * std::abs(s1); ++it) {
      const Complex s2 = s1 - f1 * (s1 - s0) / (f1 - f0);
      s0 = s1;
      f0 = f1;
      s1 = s2;
      f1 = loop.determinant(s1, members);
      if (f1 == 0.0) break;
    }
    INFO("x = " << x << ": found " << s1 << ", expected " << expected);
    // x to 14 digits (bisection): the prediction to about 1e-13.
    CHECK(std::abs(s1 - expected) <= 1e-10 * std::abs(expected));
  }
}

TEST_CASE("ContinuumClosedLoop::determinant: the members change it by a real factor only", "[models][arm][continuum]")
{
  MotorLaw law;
  const ContinuumClosedLoop loop(continuum(plain_arm(Drive::actuated), 0.002), &law, {});
  for (const Complex s : {Complex(0.5, 7.0), Complex(-3.0, 40.0)}) {
    const Complex ratio = loop.determinant(s, 3) / loop.determinant(s, 8);
    INFO("s = " << s << ": ratio " << ratio);
    CHECK(std::abs(ratio.imag()) <= 1e-10 * std::abs(ratio));
  }
  // A beam cut into 2 members at |s| = 1e8 (each member's exponential e^{5000}) overflows.
  CHECK_THROWS_WITH(loop.determinant(Complex(1e8, 0.0), 2), Catch::Contains("overflows"));
}

TEST_CASE("ContinuumClosedLoop::transfer at s = 0: the statics of a clamped beam with its tip pinned",
          "[models][arm][continuum]")
{
  // Motor free (actuated, no law), unit hub torque disturbance τ. Hub: M(0) = −τ; the beam
  // carries Q = λ, M(x) = λ(l − x); so λ = −τ/l, f = −λ = τ/l. The tip stays on the surface:
  // u(l) = Θl + λl³/(3EI) (+ λl/κGA on a Timoshenko beam) = 0, so Θ = τ(l/(3EI) + 1/(lκGA)).
  // In the arm's own w (u = xθ + σw): root_moment = σM(0) = −στ, the gauge σM(r_g) =
  // −στ(l − r_g)/l, root_shear = σQ = −στ/l, w_tip = σ(u(l) − lΘ) = −σlΘ, and
  // rotation_tip = σ(ψ(l) − Θ) = σλl²/(2EI) (+0: the shear strain is no rotation).
  const double l = 0.8, EI = 3.0, rg = 0.3;
  const std::vector<Output> outputs{
      {Output::Kind::reading, "contact_force"}, {Output::Kind::reading, "theta"},
      {Output::Kind::reading, "root_moment"},   {Output::Kind::reading, "root_moment_gauge"},
      {Output::Kind::reading, "root_shear"},    {Output::Kind::reading, "w_tip"},
      {Output::Kind::reading, "rotation_tip"}};
  for (const auto deflection : {models::arm::Deflection::along_rotation, models::arm::Deflection::against_rotation}) {
    for (const bool timoshenko : {false, true}) {
      ArmDescription a = plain_arm(Drive::actuated);
      a.beam.length = l;
      a.beam.bending_stiffness = EI;
      a.deflection = deflection;
      double shear_compliance = 0.0;
      if (timoshenko) {
        a.beam.theory = models::arm::BeamTheory::timoshenko;
        a.beam.shear_stiffness = 40.0;
        a.beam.rotary_inertia_per_length = 0.01;
        shear_compliance = 1.0 / (l * a.beam.shear_stiffness);
      }
      const double sigma = a.sign(), tau = 1.0, lambda = -tau / l, theta = tau * (l / (3 * EI) + shear_compliance);
      const ContinuumClosedLoop loop(continuum(a, 0.0, rg), nullptr, outputs);
      const Eigen::VectorXcd y = loop.transfer(0.0).col(ContinuumClosedLoop::motor_disturbance);
      INFO((timoshenko ? "Timoshenko" : "Euler-Bernoulli") << ", sigma = " << sigma);
      const std::vector<double> expected{tau / l,
                                         theta,
                                         -sigma * tau,
                                         -sigma * tau * (l - rg) / l,
                                         sigma * lambda,
                                         -sigma * l * theta,
                                         sigma * lambda * l * l / (2 * EI)};
      for (Eigen::Index o = 0; o < y.size(); ++o) {
        INFO(outputs[std::size_t(o)].name);
        CHECK(y[o].real() == Approx(expected[std::size_t(o)]).epsilon(1e-12).margin(1e-14));
        CHECK(y[o].imag() == Approx(0.0).margin(1e-14));
      }
    }
  }
}

TEST_CASE("ContinuumClosedLoop: a linear law closes the loop; its setpoint is a step", "[models][arm][continuum]")
{
  // τ = c₀ − k_p θ − k_d θ̇ with the statics above (l = 1, EI = 1): θ = τ/3, so
  // θ = c₀/(3 + k_p), τ = 3θ, f = τ/l.
  MotorLaw law;
  const ContinuumClosedLoop loop(continuum(plain_arm(Drive::actuated)), &law,
                                 {{Output::Kind::reading, "theta"},
                                  {Output::Kind::command, "hub_torque"},
                                  {Output::Kind::reading, "contact_force"}});
  const Eigen::MatrixXcd G = loop.transfer(0.0);
  REQUIRE(G.rows() == 3);
  REQUIRE(G.cols() == ContinuumClosedLoop::n_channels);
  const double theta = law.c0 / (3.0 + law.kp);
  CHECK(G(0, ContinuumClosedLoop::setpoints).real() == Approx(theta).epsilon(1e-12));
  CHECK(G(1, ContinuumClosedLoop::setpoints).real() == Approx(3.0 * theta).epsilon(1e-12));
  CHECK(G(2, ContinuumClosedLoop::setpoints).real() == Approx(3.0 * theta).epsilon(1e-12));
  // A torque disturbance d adds to the command: the hub feels c₀ + d; τ (the command) = 3θ − d.
  const double per_d = 1.0 / (3.0 + law.kp);
  CHECK(G(0, ContinuumClosedLoop::motor_disturbance).real() == Approx(per_d).epsilon(1e-12));
  CHECK(G(1, ContinuumClosedLoop::motor_disturbance).real() == Approx(3.0 * per_d - 1.0).epsilon(1e-12));
  // No slider: its channels reach nothing.
  CHECK(G.col(ContinuumClosedLoop::slider_disturbance).norm() == 0.0);
}

namespace {

/// l = 0.5 m, ρ = 2 kg/m, EI = 8 N·m². At s = iω the Euler–Bernoulli field matrix has
/// eigenvalues ±k, ±ik, k = (ρω²/EI)^{1/4}: a member of length a keeps e^{A a} ≤ e^{3/2} when
/// k a ≤ 3/2, so ⌈k l/1.5⌉ members are what |s| = ω needs.
ArmDescription scaled_arm()
{
  ArmDescription a = plain_arm();
  a.beam.length = 0.5;
  a.beam.mass_per_length = 2.0;
  a.beam.bending_stiffness = 8.0;
  return a;
}

void check_members(const ContinuumClosedLoop& loop, double w)
{
  const double k = std::pow(2.0 * w * w / 8.0, 0.25);
  const int m = loop.members_for(w);
  INFO("omega = " << w << ": " << m << " members, k l = " << k * 0.5);
  CHECK(k * 0.5 / m <= 1.5 * (1 + 1e-12));
  CHECK(m <= int(k * 0.5 / 1.5) + 1);  // and no more than that needs
}

}  // namespace

TEST_CASE("ContinuumClosedLoop: members_for and frequency_scale", "[models][arm][continuum]")
{
  const ContinuumClosedLoop loop(continuum(scaled_arm()), nullptr, {});
  for (double w : {1e3, 1e4}) check_members(loop, w);
  CHECK(loop.members_for(0.0) >= 2);
  // The clamped-free beam's first frequency, 1.8751² √(EI/(ρl⁴)), to 1 %.
  CHECK(loop.frequency_scale() == Approx(1.87510407 * 1.87510407 * std::sqrt(8.0 / (2.0 * 0.0625))).epsilon(0.01));
}

// The field matrix's entries (1, 1/EI, ρω²) span 15 orders of magnitude at 1e7 rad/s: its
// eigenvalues taken unbalanced were |λ| = 1205, 8222, 81164 for k = 707, 1225, 2236.
TEST_CASE("ContinuumClosedLoop: members_for at high frequencies", "[models][arm][continuum]")
{
  const ContinuumClosedLoop loop(continuum(scaled_arm()), nullptr, {});
  for (double w : {1e5, 1e6, 3e6, 1e7, 1e8}) check_members(loop, w);
}

TEST_CASE("ContinuumClosedLoop: members_for follows torsion's and Timoshenko's wavenumbers", "[models][arm][continuum]")
{
  const auto check = [](const ContinuumClosedLoop& loop, double w, double k) {
    const int m = loop.members_for(w);
    INFO("omega = " << w << ": " << m << " members, k l = " << k * 0.5);
    CHECK(k * 0.5 / m <= 1.5 * (1 + 1e-9));
    CHECK(m <= int(k * 0.5 / 1.5) + 1);
  };
  // Torsion's wave e^{±iω√(ρκ²/GJ) x}, far shorter than bending's at high ω.
  ArmDescription twist = scaled_arm();
  twist.torsion = {true, 1.0, 1e-4};
  const ContinuumClosedLoop torsion(continuum(twist), nullptr, {});
  for (double w : {1e4, 1e6, 1e7}) check(torsion, w, std::max(w * 1e-2, std::pow(2.0 * w * w / 8.0, 0.25)));
  // Timoshenko: λ² = μ, (μ + aω²)(μ + bω²) = ρω²/EI with a = ρ/κGA, b = ρI/EI.
  ArmDescription thick = scaled_arm();
  thick.beam.theory = models::arm::BeamTheory::timoshenko;
  thick.beam.shear_stiffness = 1e5;
  thick.beam.rotary_inertia_per_length = 1e-3;
  const ContinuumClosedLoop timoshenko(continuum(thick), nullptr, {});
  const double a = 2.0 / 1e5, b = 1e-3 / 8.0;
  for (double w : {1e2, 1e4, 1e6, 1e7}) {
    const Complex p = (a + b) * w * w, q = a * b * w * w * w * w - 2.0 * w * w / 8.0;
    const Complex root = std::sqrt(p * p - 4.0 * q);
    const double k = std::sqrt(std::max(std::abs(0.5 * (-p + root)), std::abs(0.5 * (-p - root))));
    check(timoshenko, w, k);
  }
}

TEST_CASE("ContinuumClosedLoop: the readings it defines, and what it refuses", "[models][arm][continuum]")
{
  ArmDescription a = plain_arm(Drive::actuated);
  const ContinuumClosedLoop bare(continuum(a), nullptr, {});
  CHECK(bare.has_reading("theta"));
  CHECK(bare.has_reading("contact_force"));
  CHECK(bare.has_reading("root_moment_reaction"));
  CHECK_FALSE(bare.has_reading("s"));                    // no slider
  CHECK_FALSE(bare.has_reading("hub_torque_reaction"));  // an actuated motor has no drive multiplier
  CHECK_FALSE(bare.has_reading("phi_tip"));              // no torsion
  CHECK_FALSE(bare.has_reading("root_moment_gauge"));    // no gauge
  CHECK_FALSE(bare.has_reading("lyapunov"));
  a.motor.drive.drive = Drive::locked;
  a.torsion = {true, 1.0, 1.0};
  a.slider.present = true;
  a.slider.inertia = 1.0;
  const ContinuumClosedLoop full(continuum(a, 0.0, 0.5), nullptr, {});
  for (const char* r :
       {"hub_torque_reaction", "phi_tip", "torsion_moment", "root_moment_gauge", "s", "s_dot", "root_shear_reaction"})
    CHECK(full.has_reading(r));
  CHECK_FALSE(full.has_reading("slider_force_reaction"));  // the slider is actuated

  const auto motor_arm = continuum(plain_arm(Drive::actuated));
  CHECK_THROWS_WITH(ContinuumClosedLoop(nullptr, nullptr, {}), Catch::Contains("no arm"));
  ArmDescription t = plain_arm();
  t.beam.theory = models::arm::BeamTheory::timoshenko;
  CHECK_THROWS_AS(ContinuumClosedLoop(continuum(t), nullptr, {}), ConfigError);
  MotorLaw law;
  law.linear = false;
  CHECK_THROWS_WITH(ContinuumClosedLoop(motor_arm, &law, {}),
                    Catch::Contains("linear, stateless control law; motor PD"));
  law.linear = true;
  law.states = 1;
  CHECK_THROWS_AS(ContinuumClosedLoop(motor_arm, &law, {}), ConfigError);
  law.states = 0;
  law.reads = "phi_tip";
  CHECK_THROWS_WITH(ContinuumClosedLoop(motor_arm, &law, {}),
                    "the control law reads phi_tip, which the continuum arm does not define");
  law.reads = "theta";
  law.commands = "slider_force";
  CHECK_THROWS_WITH(ContinuumClosedLoop(motor_arm, &law, {}),
                    "the control law commands slider_force, which this arm does not have");
  CHECK_THROWS_WITH(ContinuumClosedLoop(motor_arm, nullptr, {{Output::Kind::reading, "s"}}),
                    "the continuum arm does not define the reading s");
  CHECK_THROWS_WITH(ContinuumClosedLoop(motor_arm, nullptr, {{Output::Kind::command, "slider_force"}}),
                    "the continuum arm has no actuator slider_force");
}

TEST_CASE("continuum_of: the FE arm's continuum, and why its closed loop may have none", "[models][arm][continuum]")
{
  models::arm::ArmDiscretization disc;
  disc.arm = plain_arm(Drive::prescribed);
  disc.arm.motor.drive.motion = dae::cosine_ramp(0.01, 5.0);
  disc.arm.motor.drive.location = "c.yaml:3:5: motor.motion";
  disc.dofs.motor = true;  // θ at index 0
  disc.options.damping.beta = 1e-3;
  disc.options.gauge_position = 0.25;
  const auto c = models::arm::continuum_of(disc, 0.0);
  REQUIRE(c);
  CHECK(c->closed_loop_unavailable().empty());
  CHECK(c->stiffness_damping() == 1e-3);
  CHECK(c->defines("root_moment_gauge"));
  CHECK(c->defines("hub_torque_reaction"));  // the prescribed drive's multiplier
  CHECK_FALSE(c->defines("s"));
  CHECK_FALSE(c->continuous("hub_torque_reaction"));
  CHECK(c->continuous("theta"));  // a prescribed hub moves: its coordinate is a state
  CHECK(c->describe_drives(false).find("motor") != std::string::npos);
  CHECK(c->guess_system(4).n_dofs() == disc.arm.motor.present + 4 * 2);
  // The named channels, in the columns of the transfer matrix.
  using Kind = analysis::ContinuumChannel::Kind;
  const auto channels = c->channels();
  REQUIRE(channels.size() == ContinuumClosedLoop::n_channels);
  CHECK(channels[ContinuumClosedLoop::setpoints].kind == Kind::setpoints);
  CHECK(channels[ContinuumClosedLoop::motor_disturbance].name == "hub_torque");
  CHECK(channels[ContinuumClosedLoop::slider_disturbance].name == "slider_force");
  CHECK(channels[ContinuumClosedLoop::motor_motion].kind == Kind::motion);
  CHECK(channels[ContinuumClosedLoop::motor_motion].motion == disc.arm.motor.drive.motion);
  CHECK(channels[ContinuumClosedLoop::motor_motion].location == "c.yaml:3:5: motor.motion");
  CHECK_FALSE(channels[ContinuumClosedLoop::slider_motion].motion);
  // The closed loop as a Laplace model: the prescribed motion's channel moves θ one to one at s = 0.
  const analysis::LaplaceModel loop = c->close(nullptr, {{Output::Kind::reading, "theta"}});
  CHECK(loop.transfer(0.0)(0, ContinuumClosedLoop::motor_motion).real() == Approx(1.0).epsilon(1e-12));
  // The natural frequencies by the FE system's index of θ: held, the clamped-pinned beam.
  const auto x = clamped_pinned_roots();
  const auto held = c->natural_frequencies({0}, 2);
  CHECK(held[0] == Approx(x[0] * x[0]).epsilon(1e-13));
  CHECK(c->natural_frequencies({}, 2) == held);  // the prescribed drive holds θ anyway

  const auto modal = models::arm::continuum_of(disc, 0.02);
  CHECK(modal->closed_loop_unavailable().find("damping.modal_ratio") != std::string::npos);
  CHECK(modal->natural_frequencies({0}, 2) == held);  // the undamped arm's
  disc.options.damping.alpha = 0.5;
  const auto mass = models::arm::continuum_of(disc, 0.0);
  CHECK(mass->closed_loop_unavailable().find("damping.rayleigh.alpha") != std::string::npos);
}
