// The Endo model as the pipeline builds it: statics against eq. (3), the closed loop under
// the boundary controller (4)-(5), its independence of M and J, the E x 1.05 steady state.
#include "flexarm/models/endo/model.hpp"

#include <cmath>
#include <iostream>

#include <catch2/catch.hpp>

#include "../../support/trace.hpp"
#include "flexarm/analysis/closed_loop_modes.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/endo/closed_forms.hpp"
#include "flexarm/models/morita2002/model.hpp"

using namespace flexarm;
using namespace flexarm::models::endo;
using test_support::max_difference;
using test_support::Trace;

namespace {

/// The paper's gains k_i: k₁K = k₅EI = 1, k₂K = k₆EI = 0.2, k₃ = k₇ = 16, k₄ = k₈ = 8.
BoundaryGains paper_gains(const EndoArm& a)
{
  const double K = a.shear_stiffness(), EI = a.bending_stiffness();
  return {1 / K, 0.2 / K, 16, 8, 1 / EI, 0.2 / EI, 16, 8};
}

Endo paper_spec(int elements, int modes = 0)
{
  Endo spec;
  spec.gains = paper_gains(spec.arm);
  spec.discretization.elements = elements;
  spec.discretization.modes = modes;
  return spec;
}

Trace run(const Endo& spec, double t_end, Method method = Method::exact)
{
  SimulationOptions options;
  options.method = method;
  options.t_end = t_end;
  options.output_interval = 1e-3;
  return test_support::run(spec.build(), options);
}

config::Scenario shipped(const std::string& name, const std::vector<std::string>& sets = {})
{
  return config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/endo/" + name, sets);
}

/// Static nodal errors of the FE solve against eq. (3) (slider held at s_d), max over nodes,
/// relative to max |w_d| and max |φ_d|.
struct StaticError {
  double w = 0.0, phi = 0.0, theta = 0.0;
};

StaticError static_error(int elements, models::TimoshenkoVariant element)
{
  const EndoArm arm = endo_arm();
  EndoDiscretizationOptions o;
  o.elements = elements;
  o.element = element;
  const models::arm::ArmDiscretization disc = assemble_endo(arm, o);
  const double lambda_d = -100.0, s_d = 0.1;
  const analysis::StaticSolution fe =
      analysis::static_solve(disc.system, Eigen::VectorXd::Constant(1, lambda_d), {0, 1}, {{disc.dofs.s(), s_d}});
  const DesiredState d = desired_state(arm, lambda_d, s_d);
  StaticError e;
  for (int i = 1; i <= elements; ++i) {
    const double x = disc.dofs.node_position(i);
    e.w = std::max(e.w, std::abs(fe.q[disc.dofs.w(i)] - d.w(x)) / std::abs(d.w_tip_d));
    e.phi = std::max(e.phi, std::abs(fe.q[disc.dofs.slope(i)] - d.phi(x)) / std::abs(d.rotation_tip_d));
  }
  e.theta = std::abs(fe.q[disc.dofs.theta()] - d.theta_d) / std::abs(d.theta_d);
  return e;
}

}  // namespace

TEST_CASE("endo: the exact-stiffness element's statics equal eq. (3) at every node, for any N", "[models][endo]")
{
  for (int N : {1, 2, 3, 5, 16, 64}) {
    const StaticError e = static_error(N, models::TimoshenkoVariant::exact);
    INFO("N = " << N << ": w " << e.w << ", phi " << e.phi << ", theta " << e.theta);
    CHECK(e.w <= 1e-11);
    CHECK(e.phi <= 1e-11);
    CHECK(e.theta <= 1e-12);
  }
}

TEST_CASE("endo: the linear element's static rotations are exact at the nodes, its deflections O(h^2)",
          "[models][endo]")
{
  // One-point shear integration: no locking. Under end loads the element's nodal rotations
  // come out exact (its curvature is the element mean of the linear exact one), while the
  // deflection misses the bending part's O(h²) (docs/models.md states the errors).
  double previous = 0.0;
  for (int N : {4, 8, 16, 32, 64}) {
    const StaticError e = static_error(N, models::TimoshenkoVariant::linear);
    std::cout << "endo linear element statics, N = " << N << ": max nodal error w " << e.w << ", phi " << e.phi
              << ", theta " << e.theta << " (relative)\n";
    CHECK(e.phi <= 1e-12);
    if (previous > 0.0) CHECK(previous / e.w == Approx(4.0).epsilon(0.02));
    previous = e.w;
  }
  CHECK(previous < 1e-4);
}

TEST_CASE("endo: with gains given as k_i the closed loop does not depend on M and J", "[models][endo]")
{
  // The exact propagation's own round-off floor: the same arm with M changed by 1e-12. The
  // raw contact force of this stiff, nearly undamped arm is a small difference of positions
  // (a 1e-11 m slip in lθ + s is 2e-5 N), so the floor is ~1e-7 of the force, not ε. IDA at
  // rtol 1e-10 shows the same: M against 8M differ by 5e-5 N there.
  Endo a = paper_spec(8);
  Endo noise = a, b = a;
  noise.arm.slider_mass *= 1.0 + 1e-12;
  b.arm.slider_mass = 40.0;   // × 8
  b.arm.motor_inertia = 3.5;  // × 7
  const Trace ta = run(a, 1.0), tn = run(noise, 1.0), tb = run(b, 1.0);
  for (const char* column : {"contact_force", "s", "theta", "root_shear", "root_moment", "w_tip"}) {
    const double scale = std::abs(ta.rows.back()[ta.col(column)]);
    const double floor = max_difference(ta, tn, column), change = max_difference(ta, tb, column);
    INFO(column << ": max |(M, J) - (8M, 7J)| = " << change << ", round-off floor " << floor << ", scale " << scale);
    CHECK(floor <= 1e-6 * scale);
    // 1e-9: what 1000 products with e^{Ah} (‖Ah‖ up to 275 here) accumulate in the state.
    CHECK(change <= 10 * floor + 1e-9 * scale);
  }
  // The hub commands do scale with M and J (F_s = M(...) − load): the check is not vacuous.
  CHECK(max_difference(ta, tb, "F_s") > 1.0);
}

TEST_CASE("endo: the step's closed loop settles at eq. (3) and is exponentially stable", "[models][endo]")
{
  const auto sc = shipped("step.yaml");
  const models::BuiltModel m = sc.spec->build();
  const analysis::LtiClosedLoop loop = analysis::linearize(m.system, *m.controller, m.instrument);
  const Eigen::VectorXd no_d = Eigen::VectorXd::Zero(m.system.n_actuators());
  const analysis::LtiClosedLoop::State eq = analysis::state(loop, analysis::equilibrium(loop, no_d), no_d);
  const DesiredState d = desired_state(endo_arm(), -100.0, 0.1);
  CHECK(analysis::read(m.system.reading("contact_force").functional, eq) == Approx(100.0).epsilon(1e-8));
  CHECK(analysis::read(m.system.reading("s").functional, eq) == Approx(0.1).epsilon(1e-10));
  CHECK(analysis::read(m.system.reading("theta").functional, eq) == Approx(d.theta_d).epsilon(1e-10));
  const Eigen::VectorXcd eigenvalues = analysis::eigensystem(loop).values;
  double abscissa = -1e300;
  for (const auto& e : eigenvalues) abscissa = std::max(abscissa, e.real());
  std::cout << "endo step: closed-loop spectral abscissa " << abscissa << " 1/s (" << eigenvalues.size()
            << " eigenvalues)\n";
  CHECK(abscissa < 0.0);

  const Trace tr = test_support::run(m, sc.simulation);
  const auto& last = tr.rows.back();
  CHECK(last[tr.col("s")] == Approx(0.1).epsilon(1e-6));
  CHECK(last[tr.col("theta")] == Approx(d.theta_d).epsilon(1e-6));
  CHECK(std::abs(last[tr.col("contact_force_filtered")] - 100.0) < 1e-3);
  std::cout << "endo step: force error decay rate " << tr.summary.decay_rate
            << " 1/s (fit over t = " << tr.summary.decay_from << "-" << tr.summary.decay_to << " s)\n";
  // The hub loops' poles: −4 (double, k₃ = 16, k₄ = 8) and −4.28 ± 0.70i.
  CHECK(tr.summary.decay_rate > 3.0);
  CHECK(tr.summary.decay_rate < 5.0);
}

TEST_CASE("endo: a controller computing with E x 1.05 settles at lambda_d / 1.05", "[models][endo]")
{
  // Static analysis (docs/models.md): at rest F = τ = 0 and Kw'(0) = λ, EIφ'(0) = λl in the
  // plant, so k̃₁(1.05λ − λ_d) = k̃₃(s − s_d), k̃₅l(1.05λ − λ_d) = k̃₇(θ − θ_d'), with
  // lθ + s = −λc and lθ_d' + s_d = −λ_d c/1.05: hence λ = λ_d/1.05 whatever the gains.
  const auto sc = shipped("step_E105.yaml");
  const models::BuiltModel m = sc.spec->build();
  const analysis::LtiClosedLoop loop = analysis::linearize(m.system, *m.controller, m.instrument);
  const Eigen::VectorXd no_d = Eigen::VectorXd::Zero(m.system.n_actuators());
  const double f = analysis::read(m.system.reading("contact_force").functional,
                                  analysis::state(loop, analysis::equilibrium(loop, no_d), no_d));
  std::cout << "endo E x 1.05: steady contact force " << f << " N, error " << f - 100.0 << " N\n";
  CHECK(f == Approx(100.0 / 1.05).epsilon(1e-9));
  const Trace tr = test_support::run(m, sc.simulation);
  CHECK(tr.rows.back()[tr.col("contact_force_filtered")] == Approx(100.0 / 1.05).epsilon(1e-5));
}

TEST_CASE("endo: IDA and exact propagation agree, full and modal arm", "[models][endo]")
{
  for (int modes : {0, 6}) {
    const Endo spec = paper_spec(8, modes);
    const Trace exact = run(spec, 0.05), ida = run(spec, 0.05, Method::ida);
    INFO("modes " << modes);
    CHECK(max_difference(exact, ida, "s") < 1e-9);
    CHECK(max_difference(exact, ida, "theta") < 1e-9);
    CHECK(max_difference(exact, ida, "contact_force_filtered") < 1e-3);
  }
}

TEST_CASE("endo: gains as k_i or k~_i, condition (16), and a reading the model lacks", "[models][endo][config]")
{
  const std::string base = R"(model: endo
arm: {length: 1.0, mass_per_length: 2.54, rotary_inertia_per_length: 2.83e-2, youngs_modulus: 69.0e9,
      shear_modulus: 2.57e10, area: 9.39e-4, second_moment_of_area: 1.05e-5, shear_coefficient: 0.89}
slider: {mass: 2.0}
motor: {inertia: 0.25}
tip_body: {mass: 0.5}
)";
  auto gains_of = [&](const std::string& controller) {
    const auto sc = config::parse_scenario(base + controller, "endo.yaml");
    return dynamic_cast<const Endo&>(*sc.spec).gains;
  };
  const BoundaryGains plain =
      gains_of("controller: {type: boundary, k1: 1, k2: 0.2, k3: 16, k4: 8, k5: 1, k6: 0.2, k7: 16, k8: 8}");
  const BoundaryGains tilde =
      gains_of("controller: {type: boundary, k1_tilde: 2, k2_tilde: 0.4, k3_tilde: 32, k4_tilde: 16, k5_tilde: 0.25, "
               "k6_tilde: 0.05, k7_tilde: 4, k8_tilde: 2}");
  for (std::size_t i = 0; i < 8; ++i) CHECK(tilde[i] == Approx(plain[i]));

  // k₁k₄ = 0.5 < k₂k₃ = 16: refused, then allowed on request.
  const std::string bad = "controller: {type: boundary, k1: 1, k2: 1, k3: 16, k4: 0.5, k5: 1, k6: 0.2, k7: 16, k8: 8";
  CHECK_THROWS_WITH(config::parse_scenario(base + bad + "}", "endo.yaml"),
                    Catch::Contains("endo.yaml:") && Catch::Contains("controller.k4") &&
                        Catch::Contains("condition (16)") && Catch::Contains("k1 k4 > k2 k3"));
  CHECK_NOTHROW(config::parse_scenario(base + bad + ", allow_unproven_gains: true}", "endo.yaml"));
  CHECK_THROWS_WITH(config::parse_scenario(base + "controller: {type: boundary, k1: 1, k2_tilde: 1}", "endo.yaml"),
                    Catch::Contains("not both"));

  // The boundary controller on Morita's arm: its readings are not there.
  const models::BuiltModel morita = models::morita2002::Morita2002{}.build();
  const BoundaryController controller(paper_gains(endo_arm()), {}, models::LoadSensor::consistent_reaction);
  CHECK_THROWS_AS(dae::ClosedLoopDae(morita.system, controller), ConfigError);
  CHECK_THROWS_WITH(dae::ClosedLoopDae(morita.system, controller), Catch::Contains("'s'"));
}

TEST_CASE("endo: a prescribed hub rotation is followed exactly, and slowly it gives the static contact force",
          "[models][endo][prescribed]")
{
  // Slider locked, tip on the surface, θ(t) = a(1 − cos ωt)/2. The constraint lθ + w(l) = 0
  // bends the beam; at ω far below the first mode (5804 rad/s) the force is the static one,
  // f = −λ = lθ/c with c = l(1/K + l²/(3EI)) (eq. (3)), and the motor holds τ = l f. The
  // tip does not move; the beam's inertia adds ρl²θ̈-sized terms (~0.02 N).
  Endo spec = paper_spec(16, 8);
  spec.boundary_control = false;
  spec.discretization.slider.drive = Drive::locked;
  spec.discretization.motor.drive = Drive::prescribed;
  const double a = 1e-3, omega = 6.0;
  spec.discretization.motor.motion = dae::cosine_ramp(a, omega);
  const EndoArm& arm = spec.arm;
  const double l = arm.length, c = l * (1 / arm.shear_stiffness() + l * l / (3 * arm.bending_stiffness()));
  // auto: exact (the cosine ramp has a linear generator, carried as three more states).
  const Trace exact = run(spec, 1.0, Method::automatic), ida = run(spec, 1.0, Method::ida);
  CHECK(exact.summary.method == "exact");
  for (const Trace* tr : {&exact, &ida}) {
    double worst_theta = 0.0, worst_s = 0.0, worst_force = 0.0, worst_torque = 0.0;
    for (const auto& row : tr->rows) {
      const double t = row[0], theta = 0.5 * a * (1 - std::cos(omega * t)), f = l * theta / c;
      worst_theta = std::max(worst_theta, std::abs(row[tr->col("theta")] - theta));
      worst_s = std::max(worst_s, std::abs(row[tr->col("s")]));
      worst_force = std::max(worst_force, std::abs(row[tr->col("contact_force")] - f));
      worst_torque = std::max(worst_torque, std::abs(row[tr->col("hub_torque_reaction")] - l * f));
    }
    std::cout << "endo prescribed slow rotation (" << tr->summary.method << "): max |theta - prescribed| "
              << worst_theta << " rad, |s| " << worst_s << " m, |f - l theta/c| " << worst_force << " N (peak "
              << l * a / c << " N), |tau - l f| " << worst_torque << " N m\n";
    INFO(tr->summary.method);
    // Exact: θ to the exponential's round-off (1.4e-11 rad measured), f within the beam's
    // inertia of the static force; IDA: θ to 1e-18 (a constraint row), f to its tolerances
    // (atol 1e-8 m at a 2e6 N/m tip stiffness is 0.02 N; the ringing it lets through, 0.13 N).
    CHECK(worst_theta <= (tr == &exact ? 1e-10 : 1e-15));
    CHECK(worst_s <= 1e-15);
    CHECK(worst_force <= (tr == &exact ? 0.02 : 0.2));
    CHECK(worst_torque <= 0.05);
  }
  CHECK(max_difference(exact, ida, "contact_force") <= 0.2);
}
