// A contact that opens: a point mass on a spring against a rigid and a compliant wall (closed
// forms: impact times, restitution, capture, contact duration), a stiff arm under a constant
// torque (the rigid-body impact time and static force), and Morita's arm on both methods.
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/control/no_control.hpp"
#include "flexarm/math_constants.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/simulate.hpp"

using namespace flexarm;
using dae::ContactEventKind;
using dae::ContactMode;

namespace {

/// m ẍ + k x = F + λ, x toward the wall at x = 0 (G = [1, 0], gap −x), F a constant push from
/// the actuator "push" (a disturbance over the whole run); beside it a second oscillator y of
/// its own (1 kg, 1e4 N/m, at rest) that nothing couples to x, so that the closed contact's
/// loop keeps a coordinate.
struct MassOnSpring {
  double mass = 1.0;       ///< m [kg]
  double stiffness = 100;  ///< k [N/m]: ω = 10 rad/s
  double push = 1.0;       ///< F [N]: the spring's rest x_eq = F/k = 0.01 m lies beyond the wall
};

dae::MechanicalSystem mass_on_spring(const MassOnSpring& p)
{
  using dae::Part;
  dae::MechanicalSystem S;
  S.M.resize(2, 2);
  S.M.insert(0, 0) = p.mass;
  S.M.insert(1, 1) = 1.0;
  S.K.resize(2, 2);
  if (p.stiffness != 0.0) S.K.insert(0, 0) = p.stiffness;
  S.K.insert(1, 1) = 1e4;
  S.G.resize(1, 2);
  S.G.insert(0, 0) = 1.0;
  S.B = Eigen::MatrixXd::Zero(2, 1);
  S.B(0, 0) = 1.0;
  S.actuators = {{"push", "N"}};
  S.readings.push_back({"x", "m", dae::Functional{}.add(Part::q, 0, 1.0)});
  S.readings.push_back({"x_dot", "m/s", dae::Functional{}.add(Part::v, 0, 1.0)});
  S.readings.push_back({"contact_force", "N", dae::Functional{}.add(Part::multiplier, 0, -1.0)});
  S.contact_row = 0;
  S.approach_coordinate = 0;
  return S;
}

struct Drop {
  std::vector<dae::ContactEvent> events;
  std::vector<std::vector<double>> rows;  ///< t, x, x_dot, contact_force
  SimulationResult result;
};

Drop drop(const MassOnSpring& p, Method method, const dae::ContactLaw& law, double gap, double t_end,
          double approach_velocity = 0.0)
{
  const dae::MechanicalSystem S = mass_on_spring(p);
  const control::NoControl none;
  dae::ClosedLoopDae dae(S, none, {}, law);
  SimulationOptions o;
  o.method = method;
  o.t_end = t_end;
  o.output_interval = 1e-3;
  o.ida.rtol = 1e-10;
  o.ida.atol = 1e-13;
  o.contact = law;
  o.initial_gap = gap;
  o.approach_velocity = approach_velocity;
  if (p.push != 0.0) o.disturbance.pulses.push_back({"push", 0.0, 10.0 * t_end, p.push});
  const std::vector<trace::Column> columns{trace::reading_column(S, "x"), trace::reading_column(S, "x_dot"),
                                           trace::reading_column(S, "contact_force")};
  Drop out;
  out.result = simulate(
      dae, o, columns, [&](const std::vector<double>& row) { out.rows.push_back(row); },
      [&](const dae::ContactEvent& e) { out.events.push_back(e); });
  return out;
}

/// y'' = −ω² y from (y0, ẏ0): the first time > 0 at which y is y0 again (with −ẏ0).
double return_time(double y0, double v0, double omega)
{
  const double phase = std::atan2(-v0 / omega, y0);  // y = R cos(ωt + phase)
  double t = -2.0 * phase / omega;
  while (t <= 0.0) t += 2.0 * pi / omega;
  return t;
}

dae::ContactLaw rigid(double e, double capture = dae::default_capture_velocity)
{
  dae::ContactLaw law;
  law.unilateral = true;
  law.restitution = e;
  law.capture_velocity = capture;
  return law;
}

}  // namespace

TEST_CASE("A mass on a spring bounces on a rigid wall at the closed form's times and speeds", "[contact]")
{
  const MassOnSpring p;
  const double omega = std::sqrt(p.stiffness / p.mass), xeq = p.push / p.stiffness, g0 = 0.01, e = 0.5;
  for (const Method method : {Method::exact, Method::ida}) {
    const Drop d = drop(p, method, rigid(e), g0, 1.5);
    INFO("method " << method_name(d.result.method));
    REQUIRE(d.result.method == method);
    // From rest at x = −g0: x − x_eq = −(x_eq + g0) cos ωt reaches 0 at cos ωt₁ = x_eq/(x_eq + g0).
    double t = std::acos(xeq / (xeq + g0)) / omega, v = (xeq + g0) * omega * std::sin(omega * t);
    // Bounces while e v exceeds the capture velocity: v_n = eⁿ⁻¹v₁, the last one captured.
    // Exact propagation lands on each impact to round-off (measured: 2.5e-15 relative at the
    // worst); IDA (rtol 1e-10) to 1e-9.
    const double tolerance = method == Method::exact ? 1e-13 : 1e-6;
    std::size_t n = 0;
    for (; n < d.events.size(); ++n) {
      const dae::ContactEvent& ev = d.events[n];
      const bool captured = e * v <= dae::default_capture_velocity;
      INFO("event " << n << " at t = " << ev.t << " (closed form " << t << "), v = " << ev.velocity_before);
      CHECK(ev.kind == (captured ? ContactEventKind::capture : ContactEventKind::impact));
      CHECK(ev.t == Approx(t).epsilon(tolerance));
      CHECK(ev.velocity_before == Approx(v).epsilon(method == Method::exact ? 1e-12 : 1e-5));
      // The kinetic energy after the jump is e² of that before (Newton's law), or 0 at a capture.
      const double ratio = captured ? 0.0 : e * e;
      CHECK(ev.velocity_after * ev.velocity_after ==
            Approx(ratio * ev.velocity_before * ev.velocity_before).margin(1e-20));
      CHECK(ev.impulse == Approx(p.mass * (ev.velocity_before - ev.velocity_after)).epsilon(1e-9));
      if (captured) break;
      t += return_time(-xeq, -e * v, omega);  // the flight from x = 0 back to it, at e v
      v *= e;
    }
    CHECK(n == 7);  // 0.1732 m/s halved seven times is below 2 mm/s: the eighth impact is captured
    REQUIRE(d.events.size() == 8);
    CHECK(d.events.back().mode_after == ContactMode::closed);
    // Then it rests on the wall, pushing with F; no row pulls or penetrates.
    CHECK(d.rows.back()[3] == Approx(p.push).epsilon(1e-9));
    for (const auto& row : d.rows) {
      CHECK(row[1] <= 1e-12);
      CHECK(row[3] >= -1e-9);
    }
  }
}

TEST_CASE("With e = 1 the bouncing mass keeps its energy; with e = 0 it stays at the first impact", "[contact]")
{
  const MassOnSpring p;
  for (const Method method : {Method::exact, Method::ida}) {
    INFO("method " << method_name(method));
    const Drop d = drop(p, method, rigid(1.0), 0.01, 1.0);
    // E = ½mv² + ½kx² − Fx, the same in every row (the wall does no work at e = 1).
    auto energy = [&](const std::vector<double>& r) {
      return 0.5 * p.mass * r[2] * r[2] + 0.5 * p.stiffness * r[1] * r[1] - p.push * r[1];
    };
    const double E0 = energy(d.rows.front());
    double worst = 0.0;
    for (const auto& row : d.rows) worst = std::max(worst, std::abs(energy(row) - E0));
    // Exact: round-off (the switches sit on the gap's root to round-off); IDA: its tolerances.
    const double allowed = (method == Method::exact ? 1e-12 : 1e-8) * std::abs(E0);
    CHECK(worst <= allowed);
    // Every impact: the same speed in and out, and 2π/(3ω) between them (x = 0 is where
    // x − x_eq = −(x_eq + g0)/2: the phase 2π/3, left at 4π/3).
    REQUIRE(d.events.size() >= 4);
    for (std::size_t n = 1; n < d.events.size(); ++n) {
      CHECK(d.events[n].kind == ContactEventKind::impact);
      CHECK(d.events[n].t - d.events[n - 1].t == Approx(2.0 * pi / 3.0 / 10.0).epsilon(1e-6));
      CHECK(d.events[n].velocity_before == Approx(d.events[0].velocity_before).epsilon(1e-6));
    }
    const Drop inelastic = drop(p, method, rigid(0.0), 0.01, 0.5);
    REQUIRE(inelastic.events.size() == 1);
    CHECK(inelastic.events[0].kind == ContactEventKind::impact);
    CHECK(inelastic.events[0].velocity_after == Approx(0.0).margin(1e-12));
    CHECK(inelastic.rows.back()[3] == Approx(p.push).epsilon(1e-9));
  }
}

TEST_CASE("A compliant wall holds the mass for the closed form's contact time", "[contact]")
{
  dae::ContactLaw law;
  law.unilateral = true;
  law.surface.stiffness = 1e4;  // k_s [N/m]
  SECTION("a free mass at 0.1 m/s: contact for π/√(k_s/m), out at the speed it came in (IDA: a free mass "
          "has a rigid mode, no modal expansion)")
  {
    const MassOnSpring free{1.0, 0.0, 0.0};
    const Drop d = drop(free, Method::automatic, law, 1e-3, 0.1, 0.1);
    CHECK(d.result.method == Method::ida);
    REQUIRE(d.events.size() == 2);
    CHECK(d.events[0].kind == ContactEventKind::close);
    CHECK(d.events[0].t == Approx(1e-3 / 0.1).epsilon(1e-7));
    CHECK(d.events[1].kind == ContactEventKind::release);
    CHECK(d.events[1].t - d.events[0].t == Approx(pi / 100.0).epsilon(1e-6));
    CHECK(d.rows.back()[2] == Approx(-0.1).epsilon(1e-6));
  }
  SECTION("the mass on its spring, on both methods: in contact it oscillates about F/(k + k_s)")
  {
    const MassOnSpring p;
    const double omega = std::sqrt(p.stiffness / p.mass), xeq = p.push / p.stiffness, g0 = 0.01;
    const double t1 = std::acos(xeq / (xeq + g0)) / omega, v1 = (xeq + g0) * omega * std::sin(omega * t1);
    const double wc = std::sqrt((p.stiffness + law.surface.stiffness) / p.mass),
                 xc = p.push / (p.stiffness + law.surface.stiffness);
    const double duration = return_time(-xc, v1, wc), depth = xc + std::hypot(xc, v1 / wc);
    for (const Method method : {Method::exact, Method::ida}) {
      INFO("method " << method_name(method));
      const Drop d = drop(p, method, law, g0, 0.2);
      REQUIRE(d.events.size() >= 2);
      CHECK(d.events[0].kind == ContactEventKind::close);
      CHECK(d.events[0].t == Approx(t1).epsilon(1e-8));
      CHECK(d.events[1].kind == ContactEventKind::release);
      CHECK(d.events[1].t - d.events[0].t == Approx(duration).epsilon(method == Method::exact ? 1e-9 : 1e-6));
      double deepest = 0.0;
      for (const auto& row : d.rows) deepest = std::max(deepest, row[1]);
      CHECK(deepest <= depth * (1.0 + 1e-12));
      CHECK(deepest >= 0.9 * depth);  // rows are 1 ms apart in a 30 ms contact
    }
  }
}

TEST_CASE("A stiff arm under a constant torque hits at the rigid body's time and settles at tau/l", "[contact]")
{
  // Morita's arm with EI and GJ 1e4 times larger, no torsion at the tip (no offsets), damped,
  // no controller: a torque pulse over the whole run turns it from 5 mm away onto the surface.
  const double l = 0.85, rho = 0.307, Jm = 0.137, m = 1.34, tau = 0.2, g0 = 5e-3;
  const std::string text = R"(model: arm
arm: {length: 0.85, mass_per_length: 0.307, bending_stiffness: 5.43e4}
motor: {inertia: 0.137}
tip_body: {mass: 1.34}
controller: {type: none}
discretization: {elements: 8, modes: 4}
damping: {rayleigh: {beta: 1.0e-4}}
contact: {type: unilateral}
initial: {gap: 5.0e-3}
disturbance: {torque_pulses: [{start: 0, end: 100, torque: 0.2}]}
solver: {t_end: 3.0, rtol: 1.0e-8, atol: 1.0e-12}
output: {interval: 1.0e-3}
)";
  const config::Scenario sc = config::parse_scenario(text, "stiff_arm.yaml");
  models::BuiltModel model = sc.spec->build();
  add_contact_columns(model, sc.simulation.contact);
  std::vector<dae::ContactEvent> events;
  std::vector<double> last;
  const trace::RunSummary s = run_model(
      model, sc.simulation, [&](const std::vector<double>& row) { last = row; }, FieldSink{},
      [&](const dae::ContactEvent& e) { events.push_back(e); });
  const double J = Jm + rho * l * l * l / 3.0 + m * l * l;
  REQUIRE(!events.empty());
  CHECK(events[0].kind == ContactEventKind::impact);
  // The rigid body: θ = −g0/l + τt²/(2J) reaches 0 at √(2 g0 J/(τ l)); the beam bends by
  // (τ/J)·(its inertia)·l³/(3EI) ~ 1e-7 of g0.
  CHECK(events[0].t == Approx(std::sqrt(2.0 * g0 * J / (tau * l))).epsilon(1e-4));
  CHECK(s.final_force == Approx(tau / l).epsilon(1e-6));
  CHECK(s.contact.unilateral);
  CHECK(!s.contact.open_at_end);
  CHECK(s.min_force >= -1e-9);
}

TEST_CASE("Morita's PDS step on a unilateral contact: IDA and exact find the same switches", "[contact]")
{
  const std::string config = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_step.yaml";
  auto run = [&](const std::string& method) {
    const config::Scenario sc =
        config::load_scenario(config, {"contact.type=unilateral", "solver.t_end=0.1", "solver.method=" + method,
                                       "solver.rtol=1e-9", "solver.atol=1e-12"});
    models::BuiltModel model = sc.spec->build();
    add_contact_columns(model, sc.simulation.contact);
    std::vector<dae::ContactEvent> events;
    double min_force = 1e300, min_gap = 1e300;
    const auto header = trace::header(model.columns);
    const std::size_t f = std::size_t(std::find(header.begin(), header.end(), "contact_force") - header.begin()),
                      g = std::size_t(std::find(header.begin(), header.end(), "gap") - header.begin());
    (void)run_model(
        model, sc.simulation,
        [&](const std::vector<double>& row) {
          min_force = std::min(min_force, row[f]);
          min_gap = std::min(min_gap, row[g]);
        },
        FieldSink{}, [&](const dae::ContactEvent& e) { events.push_back(e); });
    CHECK(min_force >= -1e-9);
    CHECK(min_gap >= -1e-12);
    return events;
  };
  const auto exact = run("exact"), ida = run("ida");
  REQUIRE(exact.size() == ida.size());
  REQUIRE(exact.size() >= 4);
  CHECK(exact[0].kind == ContactEventKind::release);  // the bilateral run pulls from t ≈ 1 ms
  for (std::size_t k = 0; k < exact.size(); ++k) {
    INFO("event " << k << ": exact t = " << exact[k].t << ", IDA t = " << ida[k].t);
    CHECK(exact[k].kind == ida[k].kind);
    CHECK(exact[k].t == Approx(ida[k].t).epsilon(1e-5));
  }
}

TEST_CASE("A bilateral contact cannot start open, and a unilateral one needs a contact row", "[contact]")
{
  const MassOnSpring p;
  CHECK_THROWS_AS(drop(p, Method::ida, dae::ContactLaw{}, 0.01, 0.1), ConfigError);
  dae::MechanicalSystem S = mass_on_spring(p);
  S.contact_row = -1;
  const control::NoControl none;
  CHECK_THROWS_AS(dae::ClosedLoopDae(S, none, {}, rigid(0.0)), ConfigError);
}

TEST_CASE("The approach's switch times converge with N (exact) and with rtol (IDA, toward exact)", "[contact]")
{
  // data/morita2002/pds_approach.yaml to just past the first release: the first impact
  // (t ≈ 0.1167 s) and the release that follows it about 1.86 ms later.
  const std::string config = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_approach.yaml";
  auto switches = [&](const std::vector<std::string>& sets) {
    std::vector<std::string> all{"solver.t_end=0.125"};
    all.insert(all.end(), sets.begin(), sets.end());
    const config::Scenario sc = config::load_scenario(config, all);
    models::BuiltModel model = sc.spec->build();
    add_contact_columns(model, sc.simulation.contact);
    std::vector<dae::ContactEvent> events;
    (void)run_model(
        model, sc.simulation, [](const std::vector<double>&) {}, FieldSink{},
        [&](const dae::ContactEvent& e) { events.push_back(e); });
    REQUIRE(events.size() >= 2);
    CHECK(events[0].kind == ContactEventKind::impact);
    CHECK(events[1].kind == ContactEventKind::release);
    return std::pair{events[0].t, events[1].t};
  };
  // Exact, modal arm of 16 modes on N elements: the release's delay after the impact.
  std::vector<double> delay;
  for (const char* n : {"16", "32", "64", "128"}) {
    const auto [impact, release] = switches({"solver.method=exact", std::string("discretization.elements=") + n});
    delay.push_back(release - impact);
  }
  INFO("release delays at N = 16, 32, 64, 128: " << delay[0] << ", " << delay[1] << ", " << delay[2] << ", "
                                                 << delay[3]);
  CHECK(std::abs(delay[1] - delay[3]) < std::abs(delay[0] - delay[3]));
  CHECK(std::abs(delay[2] - delay[3]) < std::abs(delay[1] - delay[3]));
  CHECK(std::abs(delay[2] - delay[3]) < 1e-3 * delay[3]);
  // IDA at N = 64 against exact: the difference in both times falls with rtol, then levels off
  // (measured: 4.1e-8 s at 1e-5, 5.5e-9 s at 1e-7 and at 1e-9: IDA converges, in rtol and in
  // its algebraic tolerance, to a release 5.5e-9 s after exact propagation's).
  const auto [impact, release] = switches({"solver.method=exact"});
  std::vector<double> errors;
  for (const char* rtol : {"1e-5", "1e-7", "1e-9"}) {
    const auto [i, r] = switches({"solver.method=ida", std::string("solver.rtol=") + rtol, "solver.atol=1e-12"});
    errors.push_back(std::max(std::abs(i - impact), std::abs(r - release)));
    INFO("rtol " << rtol << ": impact " << i << " (exact " << impact << "), release " << r << " (exact " << release
                 << ")");
  }
  CHECK(errors[1] < 0.5 * errors[0]);
  CHECK(errors[2] < 2.0 * errors[1]);
  CHECK(errors[2] < 1e-7);
}
