// Sampled-data control: a sampled PD law on a mass on a spring against the closed-form
// discrete map (with no delay, a delay of one period and a fraction of one), both methods;
// Morita's arm under sampled PD converging to the continuous run as T → 0; actuator limits
// and sensors (saturation at every row, a rate limit, quantisation, the noise's seed).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "flexarm/analysis/sampled_spectrum.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/control/force_reference.hpp"
#include "flexarm/control/held_command.hpp"
#include "flexarm/control/reference_law.hpp"
#include "flexarm/control/sampled_controller.hpp"
#include "flexarm/scenario_runner.hpp"
#include "flexarm/simulate.hpp"
#include "support/morita.hpp"

using namespace flexarm;

namespace {

/// m ẍ + k x = u, x free; a second mass y held by the one constraint row (so the DAE has one).
struct Oscillator {
  double mass = 2.0;         ///< [kg]
  double stiffness = 50.0;   ///< [N/m]: ω = 5 rad/s
  double kp = 30.0, kd = 4;  ///< the sampled PD's gains, u = u₀ − kp x − kd ẋ
  double u0 = 10.0;          ///< [N]
  [[nodiscard]] double omega() const { return std::sqrt(stiffness / mass); }
};

dae::MechanicalSystem oscillator_system(const Oscillator& p)
{
  using dae::Part;
  dae::MechanicalSystem S;
  S.M.resize(2, 2);
  S.M.insert(0, 0) = p.mass;
  S.M.insert(1, 1) = 1.0;
  S.K.resize(2, 2);
  S.K.insert(0, 0) = p.stiffness;
  S.K.insert(1, 1) = 1.0;
  S.G.resize(1, 2);
  S.G.insert(0, 1) = 1.0;
  S.B = Eigen::MatrixXd::Zero(2, 1);
  S.B(0, 0) = 1.0;
  S.actuators = {{"push", "N"}};
  S.readings.push_back({"x", "m", dae::Functional{}.add(Part::q, 0, 1.0)});
  S.readings.push_back({"x_dot", "m/s", dae::Functional{}.add(Part::v, 0, 1.0)});
  return S;
}

/// u_k = u₀ − kp x_k − kd ẋ_k, written as a SampledController directly.
class SampledPd final : public control::SampledController {
 public:
  SampledPd(const Oscillator& p, double period) : p_(p), period_(period) {}
  std::vector<std::string> readings() const override { return {"x", "x_dot"}; }
  std::vector<std::string> actuators() const override { return {"push"}; }
  double sample_period() const override { return period_; }
  void command(double, const ConstVector& m, Vector, Vector u) const override
  {
    u[0] = p_.u0 - p_.kp * m[0] - p_.kd * m[1];
  }
  bool is_linear() const override { return true; }
  std::string name() const override { return "sampled PD"; }

 private:
  Oscillator p_;
  double period_;
};

/// The same law continuous, u = u₀ − kp x − kd ẋ, for control::SampledLaw and the period scan.
class ContinuousPd final : public control::Controller {
 public:
  explicit ContinuousPd(const Oscillator& p) : p_(p) {}
  std::vector<std::string> readings() const override { return {"x", "x_dot"}; }
  std::vector<std::string> actuators() const override { return {"push"}; }
  void command(double, const ConstVector& m, const ConstVector&, Vector u) const override
  {
    u[0] = p_.u0 - p_.kp * m[0] - p_.kd * m[1];
  }
  void linearize(double, const ConstVector&, const ConstVector&, control::Linearization& lin) const override
  {
    lin.command_by_reading << -p_.kp, -p_.kd;
  }
  bool is_linear() const override { return true; }
  std::string name() const override { return "PD"; }

 private:
  Oscillator p_;
};

/// The oscillator's exact map over h under a constant force u: (x, v) ← Φ(h)(x, v) + Γ(h) u.
struct Map {
  Eigen::Matrix2d phi;
  Eigen::Vector2d gamma;
};
Map oscillator_map(const Oscillator& p, double h)
{
  const double w = p.omega(), c = std::cos(w * h), s = std::sin(w * h);
  Map m;
  m.phi << c, s / w, -w * s, c;
  m.gamma << (1.0 - c) / p.stiffness, s / (p.mass * w);
  return m;
}

/// The rows (t, x, ẋ, push) of a sampled PD run on the oscillator, output every period.
std::vector<std::vector<double>> run_oscillator(const Oscillator& p, double period, double delay, Method method,
                                                int samples)
{
  const dae::MechanicalSystem S = oscillator_system(p);
  const SampledPd law(p, period);
  control::HeldCommand hold(law.actuators());
  dae::ClosedLoopDae dae(S, hold);
  SimulationOptions o;
  o.method = method;
  o.t_end = period * samples;
  o.output_interval = period;
  o.ida.rtol = 1e-11;
  o.ida.atol = 1e-14;
  o.sampling.delay = delay;
  const std::vector<trace::Column> columns{trace::reading_column(S, "x"), trace::reading_column(S, "x_dot"),
                                           trace::command_column(S, "push")};
  std::vector<std::vector<double>> rows;
  (void)simulate(
      dae, o, columns, [&](const std::vector<double>& row) { rows.push_back(row); }, {}, SampledControl{law, hold});
  return rows;
}

/// The same by the closed-form map: z_k = (x, ẋ)(t_k) (the state a sample reads), with the
/// command of sample k applied at t_k + delay (delay < 2T).
std::vector<Eigen::Vector2d> closed_form(const Oscillator& p, double period, double delay, int samples)
{
  std::vector<Eigen::Vector2d> z{Eigen::Vector2d::Zero()};
  double held = 0.0, pending = 0.0;  // the value held, the command on its way
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector2d& zk = z.back();
    const double u = p.u0 - p.kp * zk[0] - p.kd * zk[1];
    Eigen::Vector2d next;
    if (delay == 0.0) {
      const Map m = oscillator_map(p, period);
      next = m.phi * zk + m.gamma * u;
    } else if (delay < period) {  // the previous command until t_k + d, then u_k
      const Map a = oscillator_map(p, delay), b = oscillator_map(p, period - delay);
      next = b.phi * (a.phi * zk + a.gamma * held) + b.gamma * u;
      held = u;
    } else {  // delay in [T, 2T): u_{k−1} arrives at t_k + d − T
      const double e = delay - period;
      const Map a = oscillator_map(p, e), b = oscillator_map(p, period - e);
      next = b.phi * (a.phi * zk + a.gamma * held) + b.gamma * pending;
      held = pending;
      pending = u;
    }
    z.push_back(next);
  }
  return z;
}

double largest_difference(const std::vector<std::vector<double>>& rows, const std::vector<Eigen::Vector2d>& z)
{
  REQUIRE(rows.size() == z.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    worst = std::max({worst, std::abs(rows[k][1] - z[k][0]), std::abs(rows[k][2] - z[k][1]) / 5.0});
  return worst;
}

}  // namespace

TEST_CASE("A sampled PD law on a mass on a spring follows the closed-form discrete map", "[sampled]")
{
  const Oscillator p;
  const double period = 0.05;  // ωT = 0.25
  const int samples = 200;     // 10 s, where the loop has long settled
  for (const double delay : {0.0, 0.3 * period, period, 1.6 * period}) {
    const std::vector<Eigen::Vector2d> z = closed_form(p, period, delay, samples);
    const double scale = p.u0 / (p.stiffness + p.kp);  // the settled x
    INFO("delay = " << delay);
    CHECK(largest_difference(run_oscillator(p, period, delay, Method::exact, samples), z) < 1e-12 * scale);
    CHECK(largest_difference(run_oscillator(p, period, delay, Method::ida, samples), z) < 1e-7 * scale);
  }
}

TEST_CASE("A delay of one period is the law one sample late, written by hand", "[sampled]")
{
  // u_k = u₀ − kp x_{k−1} − kd ẋ_{k−1} applied at once equals the law applied a period late.
  const Oscillator p;
  const double period = 0.05;
  const auto late = run_oscillator(p, period, period, Method::exact, 100);
  std::vector<Eigen::Vector2d> z{Eigen::Vector2d::Zero()};
  double previous = 0.0;  // the command of the sample before (none before the first)
  for (int k = 0; k < 100; ++k) {
    const Map m = oscillator_map(p, period);
    const double u_k = p.u0 - p.kp * z.back()[0] - p.kd * z.back()[1];
    z.push_back(m.phi * z.back() + m.gamma * previous);
    previous = u_k;
  }
  CHECK(largest_difference(late, z) < 1e-12);
  // The rows show the command held before each sample: zero for the first two periods.
  CHECK(late[1][3] == 0.0);
  CHECK(late[2][3] == Approx(p.u0).epsilon(1e-14));
}

TEST_CASE("Morita's PD sampled at T tends to the continuous run, first order in T", "[sampled]")
{
  const auto base = test_support::morita_scenario("pd_step.yaml", {"solver.t_end=0.3", "output.interval=0.001"});
  const models::BuiltModel model = base.spec->build();
  auto theta_at_end = [&](double period) {
    SimulationOptions o = base.simulation;
    o.sampling.period = period;
    double theta = 0.0;
    (void)run_model(model, o, [&](const std::vector<double>& row) { theta = row[1]; });
    return theta;
  };
  const double continuous = theta_at_end(0.0);
  double previous_error = 0.0;
  for (const double period : {1e-3, 5e-4, 2.5e-4, 1.25e-4}) {
    const double error = std::abs(theta_at_end(period) - continuous);
    INFO("T = " << period << ": |theta(T) - theta| = " << error);
    if (previous_error > 0.0) CHECK(previous_error / error == Approx(2.0).margin(0.25));
    previous_error = error;
  }
}

TEST_CASE("A sampled run on IDA agrees with the exact path to its tolerance", "[sampled]")
{
  const auto sc = test_support::morita_scenario("pds_step.yaml",
                                                {"solver.t_end=0.2", "controller.sample_period=0.002",
                                                 "controller.delay=0.0007", "solver.rtol=1e-10", "solver.atol=1e-12"});
  const models::BuiltModel model = sc.spec->build();
  auto run = [&](Method m) {
    SimulationOptions o = sc.simulation;
    o.method = m;
    std::vector<std::vector<double>> rows;
    (void)run_model(model, o, [&](const std::vector<double>& row) { rows.push_back(row); });
    return rows;
  };
  const auto exact = run(Method::exact), ida = run(Method::ida);
  REQUIRE(exact.size() == ida.size());
  double theta = 0.0, tau = 0.0;
  for (std::size_t k = 0; k < exact.size(); ++k) {
    theta = std::max(theta, std::abs(exact[k][1] - ida[k][1]));
    tau = std::max(tau, std::abs(exact[k][3] - ida[k][3]));
  }
  CHECK(theta < 1e-9);  // θ ~ 0.1 rad (measured 2.5e-11)
  CHECK(tau < 1e-5);    // τ ~ 10 N·m, each command from a sample of the state (measured 2.6e-7)
}

TEST_CASE("Actuator limits hold every row's command; the seed reproduces the noise", "[sampled]")
{
  auto rows_of = [&](const std::vector<std::string>& set) {
    const auto sc = test_support::morita_scenario("pds_step.yaml", set);
    const models::BuiltModel model = sc.spec->build();
    std::vector<std::vector<double>> rows;
    (void)run_model(model, sc.simulation, [&](const std::vector<double>& row) { rows.push_back(row); });
    return rows;
  };
  const std::vector<std::string> sampled{"solver.t_end=0.5", "controller.sample_period=0.001"};
  SECTION("saturation, sampled and continuous")
  {
    for (const bool continuous : {false, true}) {
      std::vector<std::string> set{"solver.t_end=0.5", "actuators.hub_torque.limit.max=4",
                                   "actuators.hub_torque.limit.min=-3"};
      if (!continuous) set.emplace_back("controller.sample_period=0.001");
      const auto rows = rows_of(set);
      bool reached = false;
      for (const auto& r : rows) {
        CHECK(r[3] <= 4.0);
        CHECK(r[3] >= -3.0);
        reached = reached || r[3] == 4.0;
      }
      CHECK(reached);  // the step's first command is 12 N·m
    }
  }
  SECTION("rate limit: each command within rate · T of the one before")
  {
    std::vector<std::string> set = sampled;
    set.emplace_back("actuators.hub_torque.rate_limit=500");
    const auto rows = rows_of(set);
    double largest_step = 0.0;
    for (std::size_t k = 1; k < rows.size(); ++k)
      largest_step = std::max(largest_step, std::abs(rows[k][3] - rows[k - 1][3]));
    CHECK(largest_step <= 0.5 + 1e-12);
    CHECK(largest_step == Approx(0.5));
  }
  SECTION("noise: the same seed byte-identical, another seed different; quantised readings")
  {
    std::vector<std::string> set = sampled;
    set.emplace_back("sensors.root_moment_reaction.noise.sd=0.01");
    set.emplace_back("sensors.theta.quantization=0.0015339807878856412");  // 4096 counts per turn
    set.emplace_back("sensors.seed=7");
    const auto a = rows_of(set), b = rows_of(set);
    CHECK(a == b);
    set.back() = "sensors.seed=8";
    const auto c = rows_of(set);
    CHECK(a != c);
    REQUIRE(a.size() == c.size());
    double difference = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) difference = std::max(difference, std::abs(a[k][3] - c[k][3]));
    CHECK(difference > 1e-4);  // K_s σ = 0.01·K_s N·m per command
    CHECK(difference < 1.0);
  }
}

namespace {

/// The largest |z| of the oscillator under sampled PD, from the closed-form map: with no
/// delay the 2×2 Φ + ΓK, whose eigenvalues lie inside the unit circle iff |det| < 1 and
/// |tr| < 1 + det (Jury), so max(|det|, |tr| − det) is 1 on the boundary as |z| is; with a
/// delay of one period the 3×3 [Φ Γ; K 0] on (z_k, u_{k−1}), by Eigen's eigensolver.
double closed_form_boundary_measure(const Oscillator& p, double T, bool delayed)
{
  const Map m = oscillator_map(p, T);
  const Eigen::RowVector2d K(-p.kp, -p.kd);
  if (!delayed) {
    const Eigen::Matrix2d M = m.phi + m.gamma * K;
    return std::max(std::abs(M.determinant()), std::abs(M.trace()) - M.determinant());
  }
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M.topLeftCorner<2, 2>() = m.phi;
  M.topRightCorner<2, 1>() = m.gamma;
  M.bottomLeftCorner<1, 2>() = K;
  return M.eigenvalues().cwiseAbs().maxCoeff();
}

/// The first T (going up from `from`) at which the measure reaches 1, bisected to round-off.
double closed_form_boundary(const Oscillator& p, double from, bool delayed)
{
  double lo = from, hi = from;
  while (closed_form_boundary_measure(p, hi, delayed) < 1.0) {
    lo = hi;
    hi *= 1.01;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * lo; ++i) {
    const double mid = 0.5 * (lo + hi);
    (closed_form_boundary_measure(p, mid, delayed) < 1.0 ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEST_CASE("The sampled loop's multipliers and largest stable period match the closed form", "[sampled]")
{
  const Oscillator p;
  const dae::MechanicalSystem S = oscillator_system(p);
  const ContinuousPd law(p);
  const analysis::SampledPlant plant = analysis::sampled_plant(S, law.readings(), law.actuators());
  for (const bool delayed : {false, true}) {
    const double expected = closed_form_boundary(p, 1e-3, delayed);
    INFO((delayed ? "delay T" : "no delay") << ": closed form T* = " << expected);
    // The map's |z| at a period below it, and the scan's boundary (bisected to 1e-6 relative).
    const double T = 0.5 * expected;
    const analysis::SampledSpectrum s =
        analysis::sampled_spectrum(plant, control::SampledLaw(law, T), delayed ? T : 0.0);
    if (!delayed) {
      const Map m = oscillator_map(p, T);
      const Eigen::Matrix2d M = m.phi + m.gamma * Eigen::RowVector2d(-p.kp, -p.kd);
      CHECK(s.largest == Approx(M.eigenvalues().cwiseAbs().maxCoeff()).epsilon(1e-12));
    }
    CHECK(s.stable());
    // The delay is a time: scanning the period keeps it. For the one-period delay, scan with
    // the delay equal to each period by scanning the map directly.
    if (!delayed) {
      const analysis::PeriodScan scan =
          analysis::scan_sample_periods(plant, law, {0.1 * expected, 0.9 * expected, 1.5 * expected}, 0.0);
      REQUIRE(!std::isnan(scan.largest_stable));
      CHECK(scan.largest_stable == Approx(expected).epsilon(2e-6));
      CHECK(scan.at[1].stable());
      CHECK(!scan.at[2].stable());
    } else {
      const analysis::SampledSpectrum below =
          analysis::sampled_spectrum(plant, control::SampledLaw(law, 0.999 * expected), 0.999 * expected);
      const analysis::SampledSpectrum above =
          analysis::sampled_spectrum(plant, control::SampledLaw(law, 1.001 * expected), 1.001 * expected);
      CHECK(below.stable());
      CHECK(!above.stable());
      CHECK(below.largest == Approx(closed_form_boundary_measure(p, 0.999 * expected, true)).epsilon(1e-12));
    }
  }
}

TEST_CASE("Where the map says unstable, the sampled run grows at its rate", "[sampled]")
{
  // Above T*, the run's x moves away from its settled value as |z|^k does.
  const Oscillator p;
  const double T = 1.05 * closed_form_boundary(p, 1e-3, false);
  const auto rows = run_oscillator(p, T, 0.0, Method::exact, 400);
  const dae::MechanicalSystem S = oscillator_system(p);
  const ContinuousPd law(p);
  const analysis::SampledSpectrum s = analysis::sampled_spectrum(
      analysis::sampled_plant(S, law.readings(), law.actuators()), control::SampledLaw(law, T), 0.0);
  REQUIRE(!s.stable());
  const double settled = p.u0 / (p.stiffness + p.kp);
  auto envelope = [&](std::size_t from) {
    double e = 0.0;
    for (std::size_t k = from; k < from + 40; ++k) e = std::max(e, std::abs(rows[k][1] - settled));
    return e;
  };
  const double rate = std::log(envelope(340) / envelope(140)) / 200.0;
  CHECK(rate == Approx(std::log(s.largest)).epsilon(0.02));
}

TEST_CASE("A law tracking a reference is the law built for the reference's force at each time", "[sampled]")
{
  // The targets are linear in f_d, so the law aiming at f(t) is the nominal law plus
  // (f(t) − f₀) ∂u/∂f_d: against each model's law built for that force directly.
  struct Case {
    std::string config;
    double nominal, other;
  };
  for (const Case& c : {Case{"morita2002/pds_step.yaml", 2.0, 3.5}, Case{"endo/step.yaml", 100.0, 40.0},
                        Case{"arm/endo_step.yaml", 100.0, 160.0}, Case{"arm/morita_pds_step.yaml", 2.0, -1.0}}) {
    INFO(c.config);
    const std::string path = std::string(FLEXARM_DATA_DIR) + "/" + c.config;
    const auto at = [&](double f) {
      return config::load_scenario(path, {"contact.desired_force=" + std::to_string(f)}).spec->build();
    };
    const models::BuiltModel nominal = at(c.nominal), other = at(c.other);
    control::ForceReference ramp;
    ramp.kind = control::ForceReference::Kind::ramp;
    ramp.from = c.nominal;
    ramp.to = c.other;
    ramp.duration = 2.0;
    const control::ReferenceLaw tracking(*nominal.controller, ramp, c.nominal, nominal.command_by_desired_force);
    const Eigen::Index nm = Eigen::Index(tracking.readings().size()), nu = Eigen::Index(tracking.actuators().size());
    const Eigen::VectorXd m = Eigen::VectorXd::LinSpaced(nm, -0.3, 0.7), x(0);
    Eigen::VectorXd expected(nu), got(nu);
    other.controller->command(0.0, m, x, expected);
    tracking.command(2.5, m, x, got);  // past the ramp's end: f = other
    CHECK((got - expected).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff()));
    nominal.controller->command(0.0, m, x, expected);
    tracking.command(0.0, m, x, got);  // its start: f = nominal
    CHECK((got - expected).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("A ramp of the desired force settles on its end's force; sampled and continuous agree", "[sampled]")
{
  const std::vector<std::string> ramp{"contact.desired_force={ramp: {to: 3, duration: 1}}", "damping.modal_ratio=0.01",
                                      "solver.t_end=40", "output.interval=0.01"};
  auto final_force = [&](std::vector<std::string> set) {
    const auto sc = test_support::morita_scenario("pds_step.yaml", set);
    const models::BuiltModel model = sc.spec->build();
    std::vector<double> last;
    (void)run_model(model, sc.simulation, [&](const std::vector<double>& row) { last = row; });
    return last[5];  // contact_force
  };
  const double continuous = final_force(ramp);
  CHECK(continuous == Approx(3.0).margin(1e-4));  // the slowest pole, -0.2 1/s, leaves e^-8 of the step
  std::vector<std::string> sampled = ramp;
  sampled.emplace_back("controller.sample_period=1e-3");
  CHECK(final_force(sampled) == Approx(continuous).margin(1e-3));
}

TEST_CASE("A fractional delay's one-period map matches the hand-written one", "[sampled]")
{
  // delay e = 0.3 T: (z, u_{k−1}) → (Φ(T−e)(Φ(e) z + Γ(e) u_{k−1}) + Γ(T−e) K z, K z);
  // delay T + e = 1.6 T: (z, u_{k−2}, u_{k−1}) → (Φ(T−e)(Φ(e) z + Γ(e) u_{k−2}) + Γ(T−e) u_{k−1}, u_{k−1}, K z).
  const Oscillator p;
  const dae::MechanicalSystem S = oscillator_system(p);
  const ContinuousPd law(p);
  const analysis::SampledPlant plant = analysis::sampled_plant(S, law.readings(), law.actuators());
  const Eigen::RowVector2d K(-p.kp, -p.kd);
  for (const double T : {0.05, 0.12}) {
    const double e = 0.3 * T;
    const Map a = oscillator_map(p, e), b = oscillator_map(p, T - e);
    Eigen::Matrix3d one = Eigen::Matrix3d::Zero();
    one.topLeftCorner<2, 2>() = b.phi * a.phi + b.gamma * K;
    one.topRightCorner<2, 1>() = b.phi * a.gamma;
    one.bottomLeftCorner<1, 2>() = K;
    Eigen::Matrix4d two = Eigen::Matrix4d::Zero();
    two.topLeftCorner<2, 2>() = b.phi * a.phi;
    two.block<2, 1>(0, 2) = b.phi * a.gamma;
    two.block<2, 1>(0, 3) = b.gamma;
    two(2, 3) = 1.0;
    two.block<1, 2>(3, 0) = K;
    const double expected_one = one.eigenvalues().cwiseAbs().maxCoeff(),
                 expected_two = two.eigenvalues().cwiseAbs().maxCoeff();
    INFO("T = " << T);
    CHECK(analysis::sampled_spectrum(plant, control::SampledLaw(law, T), e).largest ==
          Approx(expected_one).epsilon(1e-12));
    CHECK(analysis::sampled_spectrum(plant, control::SampledLaw(law, T), T + e).largest ==
          Approx(expected_two).epsilon(1e-12));
  }
}

TEST_CASE("On Morita's arm the sampled run grows at the map's rate, a delay and the reaction reading included",
          "[sampled]")
{
  // Beyond the largest stable period (22.6 ms with 1 % modal damping), with a delay of 0.3 T:
  // the law reads the consistent reaction, which sees the command held (the map's R_u).
  const double T = 0.03;
  const auto sc = test_support::morita_scenario("pds_step.yaml",
                                                {"damping.modal_ratio=0.01", "controller.sample_period=0.03",
                                                 "controller.delay=0.009", "solver.t_end=12", "output.interval=0.03"});
  const models::BuiltModel model = sc.spec->build();
  const control::SampledLaw law(*model.controller, T);
  const analysis::SampledSpectrum s = analysis::sampled_spectrum(
      analysis::sampled_plant(model.system, law.readings(), law.actuators()), law, sc.simulation.sampling.delay);
  REQUIRE(s.unstable());
  std::vector<double> theta;
  (void)run_model(model, sc.simulation, [&](const std::vector<double>& row) { theta.push_back(row[1]); });
  // The growing mode dominates late: its envelope over two windows of 40 samples, 200 apart.
  const double settled = model.q_static[0];
  auto envelope = [&](std::size_t from) {
    double e = 0.0;
    for (std::size_t k = from; k < from + 40; ++k) e = std::max(e, std::abs(theta[k] - settled));
    return e;
  };
  const double rate = std::log(envelope(350) / envelope(150)) / (200.0 * T);
  CHECK(rate == Approx(std::log(s.largest) / T).epsilon(0.05));
}

TEST_CASE("A table of the desired force from a CSV file beside the config", "[sampled]")
{
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flexarm_table_test";
  std::filesystem::create_directories(dir);
  {
    std::ifstream in(std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_step.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string config = text.str();
    const std::string step = "desired_force: 2.0";
    std::string device = config;
    config.replace(config.find(step), step.size(), "desired_force: {table: force.csv}");
    device.replace(device.find(step), step.size(), "desired_force: {table: /dev/zero}");
    std::ofstream(dir / "table.yaml") << config;
    std::ofstream(dir / "device.yaml") << device;
    std::ofstream(dir / "force.csv") << "t,f\n0,0\n1,2\n# a comment\n3,2.5\n";
  }
  const auto sc = config::load_scenario((dir / "table.yaml").string());
  const control::ForceReference& r = sc.simulation.reference;
  REQUIRE(r.kind == control::ForceReference::Kind::table);
  CHECK(r.table.size() == 3);
  CHECK(r.at(-1.0) == 0.0);
  CHECK(r.at(0.5) == 1.0);
  CHECK(r.at(2.0) == 2.25);
  CHECK(r.at(10.0) == 2.5);
  CHECK(sc.spec->build().desired_force == 2.5);  // the statics are the table's last value's
  // A file that is not regular (a device) is refused, not read.
  CHECK_THROWS_WITH(config::load_scenario((dir / "device.yaml").string()),
                    Catch::Contains("contact.desired_force.table") && Catch::Contains("not a regular file"));
  std::filesystem::remove_all(dir);
}
