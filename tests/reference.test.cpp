// The continuum closed loop in the Laplace domain (models/arm/continuum.hpp) and its residue
// series (analysis/laplace_response.hpp, analysis/reference.hpp): its poles with the hubs locked
// are the natural frequencies, computed by independent code in the real frequency domain (the
// papers' characteristic functions); its statics are the closed forms; the FE traces converge to it; its error estimate
// bounds the change to a finer series.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "flexarm/analysis/closed_loop_modes.hpp"
#include "flexarm/analysis/closed_loop_spectrum.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/control/no_control.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/endo/exact_spectrum.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/exact_spectrum.hpp"
#include "flexarm/analysis/reference.hpp"
#include "support/roots.hpp"
#include "support/trace.hpp"

using namespace flexarm;
using models::arm::ContinuumClosedLoop;
using analysis::Complex;
using analysis::ContinuumSearch;
using analysis::ReferenceOptions;
using analysis::ReferenceTrace;

namespace {

config::Scenario shipped(const std::string& name, const std::vector<std::string>& sets = {})
{
  return config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/" + name, sets);
}

analysis::LaplaceModel laplace(const ContinuumClosedLoop& loop)
{
  return {[&loop](Complex s) { return loop.transfer(s); },
          [&loop](Complex s, int members) { return loop.determinant(s, members); },
          [&loop](double s_abs) { return loop.members_for(s_abs); }};
}

/// The poles of an uncontrolled arm, FE eigenvalues (N = 32) as guesses, below `top`.
std::vector<Complex> uncontrolled_poles(const models::arm::ArmDescription& arm, double top)
{
  auto c = std::make_shared<models::arm::ContinuumArm>();
  c->arm = arm;
  const ContinuumClosedLoop loop(c, nullptr, {});
  models::arm::ArmDiscretizationOptions o;
  o.elements = 32;
  const control::NoControl none;
  const auto guesses = analysis::closed_loop_spectrum(models::arm::assemble_arm(arm, o).system, none).eigenvalues;
  return analysis::find_poles(laplace(loop), guesses, -1.0, 1.0, top).poles;
}

struct Series {
  ReferenceTrace trace;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t col(const std::string& name) const
  {
    for (std::size_t j = 0; j < trace.header.size(); ++j)
      if (trace.header[j] == name) return j;
    throw Error("no column " + name);
  }
};

Series reference_of(const config::Scenario& sc, double frequency)
{
  Series s;
  ReferenceOptions o;
  o.frequency = frequency;
  s.trace = analysis::reference(sc.spec->build(), sc.simulation, o,
                                [&](const ReferenceTrace&, const std::vector<double>& r) { s.rows.push_back(r); });
  return s;
}

const std::vector<double> check_times{0.1, 0.5, 1.0, 2.0, 5.0};

}  // namespace

TEST_CASE(
    "continuum arm with its hubs locked: the poles are ±i times the roots of the papers' characteristic functions")
{
  SECTION("Morita's arm (Euler-Bernoulli bending, torsion, tip body), motor locked")
  {
    models::arm::ArmDescription arm = models::morita2002::arm_description(models::morita2002::morita2002_arm(),
                                                                          models::arm::BeamTheory::euler_bernoulli);
    arm.motor.drive.drive = models::arm::Drive::locked;
    const std::vector<double> exact = test_support::characteristic_roots(
        [](double w) {
          return models::morita2002::locked_motor_characteristic(models::morita2002::morita2002_arm(), w);
        },
        8, 10.0);
    const std::vector<Complex> poles = uncontrolled_poles(arm, 0.5 * (exact[7] + exact[7] * 1.05));
    REQUIRE(poles.size() >= 8);
    for (std::size_t k = 0; k < 8; ++k) {
      CHECK(std::abs(poles[k].imag() - exact[k]) <= 1e-11 * exact[k]);
      CHECK(std::abs(poles[k].real()) <= 1e-9 * exact[k]);
    }
  }
  SECTION("Endo's arm (Timoshenko, point mass), slider and motor locked")
  {
    models::arm::HubDrive locked;
    locked.drive = models::arm::Drive::locked;
    const models::arm::ArmDescription arm = models::endo::arm_description(models::endo::endo_arm(), locked, locked);
    const std::vector<double> exact = test_support::characteristic_roots(
        [](double w) { return models::endo::locked_hub_characteristic(models::endo::endo_arm(), w); }, 8, 1000.0);
    const std::vector<Complex> poles = uncontrolled_poles(arm, 1.02 * exact[7]);
    REQUIRE(poles.size() == 8);
    for (std::size_t k = 0; k < 8; ++k) {
      CHECK(std::abs(poles[k].imag() - exact[k]) <= 1e-11 * exact[k]);
      CHECK(std::abs(poles[k].real()) <= 1e-9 * exact[k]);
    }
  }
}

TEST_CASE("continuum closed loop at s = 0: the papers' statics")
{
  using Output = analysis::ContinuumOutput;
  SECTION("Morita PDS: f = f_d, theta = theta_d of (16)-(18)")
  {
    const models::BuiltModel m = shipped("morita2002/pds_step.yaml").spec->build();
    const analysis::LaplaceModel loop = m.continuum->close(
        m.controller.get(), {{Output::Kind::reading, "contact_force"}, {Output::Kind::reading, "theta"}});
    const Eigen::VectorXcd y = loop.transfer(0.0).col(ContinuumClosedLoop::setpoints);
    CHECK(std::abs(y[0] - 2.0) <= 1e-12 * 2.0);
    CHECK(std::abs(y[1] - m.equilibrium.front().closed_form) <= 1e-12 * std::abs(m.equilibrium.front().closed_form));
  }
  SECTION("Endo boundary control: f = 100 N, s = s_d")
  {
    const models::BuiltModel m = shipped("endo/step.yaml").spec->build();
    const analysis::LaplaceModel loop = m.continuum->close(
        m.controller.get(), {{Output::Kind::reading, "contact_force"}, {Output::Kind::reading, "s"}});
    const Eigen::VectorXcd y = loop.transfer(0.0).col(ContinuumClosedLoop::setpoints);
    CHECK(std::abs(y[0] - 100.0) <= 1e-11 * 100.0);
    CHECK(std::abs(y[1] - 0.1) <= 1e-12);
  }
}

TEST_CASE("reference: the FE step responses agree with it, and its error estimate bounds a finer series'")
{
  SimulationOptions exact;
  exact.method = Method::exact;
  SECTION("Endo step: s and theta to 5e-10 at N = 64 (measured 2.3e-10), the filtered force to 2e-4 N")
  {
    const config::Scenario sc = shipped("endo/step.yaml", {"discretization.modes=all"});
    const Series ref = reference_of(sc, 6.0e4);
    const test_support::Trace fe = test_support::run(sc.spec->build(), sc.simulation);
    for (const double t : check_times) {
      const auto k = std::size_t(std::lround(t / 1e-3));
      INFO("t = " << t);
      CHECK(std::abs(fe.rows[k][fe.col("s")] - ref.rows[k][ref.col("s")]) <= 5e-10);
      CHECK(std::abs(fe.rows[k][fe.col("theta")] - ref.rows[k][ref.col("theta")]) <= 5e-10);
      CHECK(std::abs(fe.rows[k][fe.col("contact_force_filtered")] - ref.rows[k][ref.col("contact_force_filtered")]) <=
            2e-4);
    }
  }
  SECTION("Morita PDS step: theta and w_tip to 1e-9 at N = 64 (measured 3.1e-10)")
  {
    const config::Scenario sc = shipped("morita2002/pds_step.yaml", {"discretization.modes=all"});
    const Series ref = reference_of(sc, 8000.0);
    const test_support::Trace fe = test_support::run(sc.spec->build(), sc.simulation);
    for (const double t : check_times) {
      const auto k = std::size_t(std::lround(t / 1e-3));
      INFO("t = " << t);
      CHECK(std::abs(fe.rows[k][fe.col("theta")] - ref.rows[k][ref.col("theta")]) <= 1e-9);
      CHECK(std::abs(fe.rows[k][fe.col("w_tip")] - ref.rows[k][ref.col("w_tip")]) <= 1e-9);
    }
  }
  SECTION("Endo step, 6e4 against 2e5 rad/s: every column's change within the coarser one's estimate")
  {
    const config::Scenario sc = shipped("endo/step.yaml");
    const Series coarse = reference_of(sc, 6.0e4), fine = reference_of(sc, 2.0e5);
    REQUIRE(coarse.trace.header == fine.trace.header);
    const std::size_t n = coarse.trace.units.size();
    for (const double t : check_times) {
      const auto k = std::size_t(std::lround(t / 1e-3));
      for (std::size_t j = 1; j <= n; ++j) {
        INFO(coarse.trace.header[j] << " at t = " << t);
        CHECK(std::abs(coarse.rows[k][j] - fine.rows[k][j]) <=
              coarse.rows[k][n + j] + 1e-13 * std::abs(fine.rows[k][j]));
      }
    }
  }
}

TEST_CASE("reference: no continuum counterpart of mass-proportional damping")
{
  const config::Scenario sc = shipped("endo/prescribed_rotation.yaml", {"damping.rayleigh.alpha=1"});
  const models::BuiltModel m = sc.spec->build();
  CHECK_THROWS_AS(analysis::reference(m, sc.simulation, {}, [](const ReferenceTrace&, const std::vector<double>&) {}),
                  ConfigError);
}

// The series checks itself where the answer is known (docs/theory.md §12): these are the
// inputs for which it did not.
namespace {

ReferenceOptions small_search(double frequency)
{
  ReferenceOptions o;
  o.frequency = frequency;
  o.guess_elements = 16;  // a 16-element FE spectrum seeds the search: the lowest poles suffice here
  return o;
}

Series reference_with(const config::Scenario& sc, const ReferenceOptions& o)
{
  Series s;
  s.trace = analysis::reference(sc.spec->build(), sc.simulation, o,
                                [&](const ReferenceTrace&, const std::vector<double>& r) { s.rows.push_back(r); });
  return s;
}

}  // namespace

TEST_CASE("reference: an unstable loop's series has its growing poles and grows as the FE run does")
{
  // Morita's PDS law with K_s = -3 (or K_d = -10): the FE closed loop has a real pole at +1.619
  // (+45.5 and +19.1), right of the rectangle's old edge at re = 1; the series without it was
  // bounded and started at theta = 0.091 rad instead of the rest state.
  struct Case {
    std::string gain;
    double t_end, growth;
  };
  for (const Case& c : {Case{"controller.ks=-3", 1.0, 1.6189735}, Case{"controller.kd=-10", 0.2, 45.500405}}) {
    INFO(c.gain);
    const auto scenario = [&](int elements) {
      return shipped("morita2002/pds_step.yaml",
                     {"controller.allow_unproven_gains=true", c.gain, "solver.t_end=" + std::to_string(c.t_end),
                      "discretization.modes=all", "discretization.elements=" + std::to_string(elements)});
    };
    const config::Scenario sc = scenario(16);
    const Series ref = reference_with(sc, small_search(2000.0));
    CHECK(std::abs(ref.trace.abscissa - c.growth) <= 1e-5 * c.growth);
    const std::size_t theta = ref.col("theta"), err = ref.col("theta_error");
    CHECK(std::abs(ref.rows.front()[theta]) <= ref.rows.front()[err]);
    // The FE closed loop, solved exactly, grows the same way: θ(t_end) on 16 elements agrees to
    // its discretisation error, bounded by twice its change to 32 elements (Hermite elements
    // converge like h⁴).
    const auto fe_theta = [&](int elements) {
      const models::BuiltModel m = scenario(elements).spec->build();
      const analysis::LtiClosedLoop fe = analysis::linearize(m.system, *m.controller, m.instrument);
      return analysis::read(m.system.reading("theta").functional,
                            analysis::from_rest(fe, analysis::modal_response(fe), c.t_end));
    };
    const double a = fe_theta(16), a32 = fe_theta(32), b = ref.rows.back()[theta];
    INFO("theta(t_end): FE " << a << " (32 elements " << a32 << "), reference " << b);
    CHECK(std::abs(a - b) <= 2.0 * std::abs(a - a32) + ref.rows.back()[err]);
  }
}

TEST_CASE("spectrum --exact: the rectangle reaches right of every FE eigenvalue, the right half plane included")
{
  const config::Scenario sc =
      shipped("morita2002/pds_step.yaml", {"controller.allow_unproven_gains=true", "controller.ks=-3"});
  const ContinuumSearch s = analysis::continuum_search(sc.spec->build(), small_search(2000.0));
  CHECK(s.poles.re_max > 1.62);
  CHECK(std::any_of(s.poles.poles.begin(), s.poles.poles.end(),
                    [](Complex p) { return std::abs(p - 1.6189735) < 1e-5; }));
}

TEST_CASE(
    "reference with Kelvin-Voigt damping: the poles right of -0.8/beta are in the series, the rest in the estimate")
{
  // beta = 1e-2 s: the FE closed loop's real pole at -60 lay left of the old edge (-31.9): the
  // series started at theta = -0.035 rad with every error estimate 0. Now the t = 0 misfit is
  // within the estimate, and the FE run (16 elements) lies within it at every row checked.
  // The real poles: the FE closed loop's on 64 elements (flexsim spectrum), -60.0129867 and
  // -49.7350360 1/s.
  for (const auto& [beta, real_pole] :
       {std::pair{"damping.rayleigh.beta=1e-2", -60.0129867}, std::pair{"damping.rayleigh.beta=3e-3", -49.7350360}}) {
    INFO(beta);
    const config::Scenario sc =
        shipped("morita2002/pds_step.yaml",
                {beta, "solver.t_end=0.05", "discretization.modes=all", "discretization.elements=16"});
    const Series ref = reference_with(sc, small_search(0.0));
    CHECK(ref.trace.left_out > 0);
    const double p = real_pole;
    CHECK(std::any_of(ref.trace.poles.poles.begin(), ref.trace.poles.poles.end(),
                      [p](Complex q) { return q.imag() == 0.0 && std::abs(q.real() - p) <= 1e-6 * std::abs(p); }));
    const test_support::Trace fe = test_support::run(sc.spec->build(), sc.simulation);
    // (Later the estimate falls below the FE's own error, 1e-7 ... 1e-6 here.)
    for (const char* column : {"theta", "contact_force", "tau", "root_moment"})
      for (const double t : {0.0, 0.001, 0.01, 0.05}) {
        const auto k = std::size_t(std::lround(t / 1e-3));
        INFO(column << " at t = " << t);
        const double err = ref.rows[k][ref.col(std::string(column) + "_error")];
        CHECK(std::abs(fe.rows[k][fe.col(column)] - ref.rows[k][ref.col(column)]) <= err);
      }
  }
}

TEST_CASE("reference: a frequency whose last octave holds no pole, or beyond what the guesses resolve, is refused")
{
  const config::Scenario sc = shipped("morita2002/pds_step.yaml", {"solver.t_end=0.1"});
  const models::BuiltModel m = sc.spec->build();
  for (const double w : {1.0, 1e-300, 50.0, 1e6, 1e12}) {
    INFO("frequency " << w);
    ReferenceOptions o = small_search(w);
    o.frequency_source = "--frequency";
    bool observed = false;
    try {
      (void)analysis::reference(m, sc.simulation, o,
                                [&](const ReferenceTrace&, const std::vector<double>&) { observed = true; });
      FAIL("accepted");
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      CHECK(what.rfind("--frequency", 0) == 0);
      CHECK(what.find(w > 1e5 ? "give at most" : "give at least") != std::string::npos);
    }
    CHECK_FALSE(observed);
  }
}

TEST_CASE("ResidueSeries::onset: a pole left out of the series shows as its response's jump at the start")
{
  const models::BuiltModel m = shipped("morita2002/pds_step.yaml").spec->build();
  using Output = analysis::ContinuumOutput;
  const analysis::LaplaceModel lm = m.continuum->close(m.controller.get(), {{Output::Kind::reading, "theta"}});
  const analysis::LaplaceModel bare = m.continuum->close(m.controller.get(), {});
  const std::vector<analysis::LaplaceInput> step{{ContinuumClosedLoop::setpoints, 0.0, {0.0}, {1.0}}};
  const auto g = analysis::closed_loop_spectrum(m.continuum->guess_system(16), *m.controller).eigenvalues;
  analysis::PoleSet all = analysis::find_poles(bare, g, -100.0, 1.0, 2000.0);
  const analysis::ResidueSeries complete(lm, all, step, Eigen::VectorXd::Zero(1), {0.0}, 1.0);
  const auto full = complete.onset(0);
  CHECK(std::abs(full.value[0]) <= full.error[0]);
  // Without its slowest pole (the hub's, at -0.206 + 13.7i) θ starts 0.13 rad off rest.
  analysis::PoleSet partial = all;
  partial.poles.erase(std::find_if(partial.poles.begin(), partial.poles.end(),
                                   [](Complex p) { return std::abs(p.imag() - 13.6988691) < 1e-3; }));
  const analysis::ResidueSeries lacking(lm, partial, step, Eigen::VectorXd::Zero(1), {0.0}, 1.0);
  const auto off = lacking.onset(0);
  CHECK(std::abs(off.value[0]) > 1e3 * off.error[0]);
  // Its Laplace transform at a real σ shows the same: σ|Y − Ŷ| ≈ |c| σ/|σ − p|.
  CHECK(lacking.transform_gap(0, 1e4)[0] > 0.5 * std::abs(off.value[0]));
  CHECK(complete.transform_gap(0, 1e4)[0] < 1e-3 * std::abs(off.value[0]));
}

TEST_CASE("reference: a series that fails its own check is a SolverError before any row")
{
  // beta = 2e-2 s on Morita's arm: the Kelvin-Voigt creep poles near -1/beta, outside every
  // rectangle, carry the high modes' static deflections; the series starts 1.48 rad/s off the
  // rest state in theta_dot, 43 times its estimate.
  const config::Scenario sc = shipped(
      "morita2002/pds_step.yaml",
      {"damping.rayleigh.beta=2e-2", "solver.t_end=0.1", "discretization.modes=all", "discretization.elements=16"});
  bool observed = false;
  try {
    (void)analysis::reference(sc.spec->build(), sc.simulation, small_search(0.0),
                              [&](const ReferenceTrace&, const std::vector<double>&) { observed = true; });
    FAIL("accepted");
  } catch (const SolverError& e) {
    CHECK(std::string(e.what()).find("fails its own check: theta_dot") != std::string::npos);
  }
  CHECK_FALSE(observed);
}

TEST_CASE("reference: a short t_end gives the rows of a long one, where its wide clusters must be split")
{
  // At t_end = 0.01 s poles 5 rad/s apart make one cluster, and Endo's pair near -4 with the
  // pole at -4.28 + 0.70i cannot be isolated from the step's pole at 0 by one contour.
  const Series shorter = reference_of(shipped("endo/step.yaml", {"solver.t_end=0.01"}), 6000.0);
  const Series longer = reference_of(shipped("endo/step.yaml", {"solver.t_end=0.1"}), 6000.0);
  REQUIRE(shorter.rows.size() == 11);
  for (const std::string name : {"theta", "s", "contact_force", "root_moment"}) {
    const std::size_t j = shorter.col(name), je = shorter.col(name + "_error");
    for (std::size_t k = 0; k < shorter.rows.size(); ++k) {
      INFO(name << " at t = " << shorter.rows[k][0]);
      CHECK(std::abs(shorter.rows[k][j] - longer.rows[k][j]) <=
            shorter.rows[k][je] + longer.rows[k][je] + 1e-12 * std::abs(longer.rows[k][j]));
    }
  }
}
