// The continuum closed loop in the Laplace domain (models/arm/continuum.hpp) and its residue
// series (analysis/laplace_response.hpp, flexarm/reference.hpp): its poles with the hubs locked
// are the Wittrick–Williams frequencies, computed by independent code in the real frequency
// domain; its statics are the closed forms; the FE traces converge to it; its error estimate
// bounds the change to a finer series.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "flexarm/analysis/linear_closed_loop.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/control/no_control.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/endo/exact_spectrum.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/exact_spectrum.hpp"
#include "flexarm/reference.hpp"
#include "support/trace.hpp"

using namespace flexarm;
using models::arm::ContinuumClosedLoop;
using analysis::Complex;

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
  s.trace = reference(sc.spec->build(), sc.simulation, o,
                      [&](const ReferenceTrace&, const std::vector<double>& r) { s.rows.push_back(r); });
  return s;
}

const std::vector<double> check_times{0.1, 0.5, 1.0, 2.0, 5.0};

}  // namespace

TEST_CASE("continuum arm with its hubs locked: the poles are ±i times the Wittrick-Williams frequencies")
{
  SECTION("Morita's arm (Euler-Bernoulli bending, torsion, tip body), motor locked")
  {
    models::arm::ArmDescription arm =
        models::morita2002::describe(models::morita2002::morita2002_arm(), models::arm::BeamTheory::euler_bernoulli);
    arm.motor.drive.drive = models::arm::Drive::locked;
    const std::vector<double> exact = models::morita2002::exact_locked_motor_frequencies(models::morita2002::morita2002_arm(), 8);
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
    const models::arm::ArmDescription arm = models::endo::describe(models::endo::endo_arm(), locked, locked);
    const std::vector<double> exact = models::endo::exact_locked_hub_frequencies(models::endo::endo_arm(), 8);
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
  using Output = ContinuumClosedLoop::Output;
  SECTION("Morita PDS: f = f_d, theta = theta_d of (16)-(18)")
  {
    const models::BuiltModel m = shipped("morita2002/pds_step.yaml").spec->build();
    const ContinuumClosedLoop loop(m.continuum, m.controller.get(),
                                   {{Output::Kind::reading, "contact_force"}, {Output::Kind::reading, "theta"}});
    const Eigen::VectorXcd y = loop.transfer(0.0).col(ContinuumClosedLoop::setpoints);
    CHECK(std::abs(y[0] - 2.0) <= 1e-12 * 2.0);
    CHECK(std::abs(y[1] - m.equilibrium.front().closed_form) <= 1e-12 * std::abs(m.equilibrium.front().closed_form));
  }
  SECTION("Endo boundary control: f = 100 N, s = s_d")
  {
    const models::BuiltModel m = shipped("endo/step.yaml").spec->build();
    const ContinuumClosedLoop loop(m.continuum, m.controller.get(),
                                   {{Output::Kind::reading, "contact_force"}, {Output::Kind::reading, "s"}});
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
      CHECK(std::abs(fe.rows[k][fe.col("contact_force_filtered")] - ref.rows[k][ref.col("contact_force_filtered")]) <= 2e-4);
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
        CHECK(std::abs(coarse.rows[k][j] - fine.rows[k][j]) <= coarse.rows[k][n + j] + 1e-13 * std::abs(fine.rows[k][j]));
      }
    }
  }
}

TEST_CASE("reference: no continuum counterpart of mass-proportional damping")
{
  const config::Scenario sc = shipped("endo/prescribed_rotation.yaml", {"damping.rayleigh.alpha=1"});
  const models::BuiltModel m = sc.spec->build();
  CHECK_THROWS_AS(reference(m, sc.simulation, {}, [](const ReferenceTrace&, const std::vector<double>&) {}),
                  ConfigError);
}
