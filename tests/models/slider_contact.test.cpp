// The second model (tests/support/slider_contact.hpp) end to end through the same config,
// simulate, trace, summary and analysis code as Morita's, against its closed-form response.
#include <cmath>

#include <catch2/catch.hpp>

#include "flexarm/analysis/closed_loop_modes.hpp"
#include "flexarm/analysis/modes.hpp"
#include "flexarm/error.hpp"
#include "../support/morita.hpp"
#include "../support/slider_contact.hpp"

using namespace flexarm;
using test_support::slider_contact::SliderContact;

namespace {

const char* config_text = R"(model: slider_contact
slider: {mass: 2.0}
plate: {mass: 0.5, stiffness: 800}
controller: {kp: 200, kd: 40}
contact: {desired_force: 10}
solver: {t_end: 1.0, method: ida, rtol: 1.0e-8, atol: 1.0e-10}
output: {interval: 0.01}
)";

config::ModelTable with_slider()
{
  config::ModelTable table = config::builtin_models();
  table.emplace("slider_contact", test_support::slider_contact::parser());
  return table;
}

using Exact = test_support::slider_contact::ClosedForm;

}  // namespace

TEST_CASE("A second model loads from YAML through its own parser", "[models][slider_contact]")
{
  const auto table = with_slider();
  const auto sc = config::parse_scenario(config_text, "slider.yaml", {}, table);
  CHECK(sc.model == "slider_contact");
  const auto& spec = sc.model_as<SliderContact>();
  CHECK(spec.parameters.plate_stiffness == 800.0);
  CHECK(sc.simulation.t_end == 1.0);
  CHECK_THROWS_AS(sc.model_as<models::morita2002::Morita2002>(), Error);
  // Its sections are checked like Morita's: unknown keys, missing keys, with file:line.
  CHECK_THROWS_WITH(config::parse_scenario(std::string(config_text) + "arm: {length: 1}\n", "slider.yaml", {}, table),
                    Catch::Contains("slider.yaml:8:1: arm: unknown key"));
  CHECK_THROWS_WITH(config::parse_scenario(config_text, "slider.yaml", {"plate.stiffness=-1"}, table),
                    Catch::Contains("--set plate.stiffness: must be > 0"));
  CHECK_THROWS_WITH(config::parse_scenario("model: slider_contact\nslider: {mass: 2}\n", "s.yaml", {}, table),
                    Catch::Contains("plate.mass: required key is missing"));
  // The built-in table does not know it.
  CHECK_THROWS_WITH(config::parse_scenario(config_text, "slider.yaml"),
                    Catch::Contains("model: unknown value 'slider_contact'; allowed: arm endo morita2002"));
}

TEST_CASE("The second model's signals, trace columns and statics", "[models][slider_contact]")
{
  const SliderContact spec;
  const auto m = spec.build();
  CHECK(trace::header(m.columns) == std::vector<std::string>{"t", "s", "s_dot", "contact_force", "plate_force",
                                                             "slider_force", "slider_force_disturbance",
                                                             "contact_force_filtered", "constraint_residual",
                                                             "velocity_residual", "plate_energy"});
  // Static state: the plate deflects by f_d/k_w and the slider pushes with f_d.
  for (const auto& row : m.equilibrium) {
    INFO(row.key);
    CHECK(row.fe == Approx(row.closed_form).epsilon(1e-14));
  }
  CHECK(m.q_static[1] == Approx(spec.desired_force / spec.parameters.plate_stiffness).epsilon(1e-14));
}

TEST_CASE("The second model runs end to end and matches its closed form", "[models][slider_contact]")
{
  const auto sc = config::parse_scenario(config_text, "slider.yaml", {}, with_slider());
  const auto& spec = sc.model_as<SliderContact>();
  const Exact exact(spec);
  const auto tr = test_support::run(spec.build(), sc.simulation);
  REQUIRE(tr.rows.size() == 101);
  const std::size_t t = tr.col("t"), s = tr.col("s"), f = tr.col("contact_force"), plate = tr.col("plate_force"),
                    res = tr.col("constraint_residual"), energy = tr.col("plate_energy");
  double ds = 0, df = 0, peak_force = 0;
  for (const auto& r : tr.rows) {
    ds = std::max(ds, std::abs(r[s] - exact.s(r[t])));
    df = std::max(df, std::abs(r[f] - exact.force(r[t])));
    peak_force = std::max(peak_force, exact.force(r[t]));
    // The tip stays on the plate: s − y = 0 to round-off, so the plate force is k_w s.
    CHECK(std::abs(r[res]) <= 1e-15);
    CHECK(r[plate] == Approx(exact.k_w * r[s]).epsilon(1e-10).margin(1e-12));
    CHECK(r[energy] == Approx(0.5 * r[plate] * r[plate] / exact.k_w).epsilon(1e-9).margin(1e-15));
  }
  INFO("max |s - exact| = " << ds << " m (s_d = " << exact.s_d << "), max |f - exact| = " << df << " N");
  // rtol 1e-8 over ~3 periods: the error stays near 1e-8 of the amplitude.
  CHECK(ds <= 1e-6 * exact.s_d);
  CHECK(df <= 1e-5 * spec.desired_force);
  // The summary finds contact_force by name in this model's trace too.
  const auto& sum = tr.summary;
  CHECK(sum.final_force == Approx(exact.force(1.0)).epsilon(1e-6));
  CHECK(sum.overshoot == Approx((peak_force - spec.desired_force) / spec.desired_force).epsilon(1e-5));
  CHECK(std::abs(sum.settling_time - 0.49) < 0.2);  // e^{−σt} reaches the 2 % band near t = ln 50/σ ≈ 0.49 s
  REQUIRE(sum.peaks.size() == 1);
  CHECK(sum.peaks[0].first == "plate_force");
  CHECK(!sum.has_lyapunov);
}

TEST_CASE("Disturbances drive the actuator they name", "[models][slider_contact]")
{
  const SliderContact spec;
  const auto m = spec.build();
  SimulationOptions options;
  options.t_end = 0.3;
  options.output_interval = 0.01;
  options.start_at_equilibrium = true;
  options.disturbance.pulses.push_back({"slider_force", 0.1, 0.2, 5.0});
  const auto tr = test_support::run(m, options);
  const std::size_t t = tr.col("t"), d = tr.col("slider_force_disturbance"), f = tr.col("contact_force");
  for (const auto& r : tr.rows) {
    INFO("t = " << r[t]);
    CHECK(r[d] == (r[t] > 0.1 + 1e-12 && r[t] <= 0.2 + 1e-12 ? 5.0 : 0.0));
  }
  CHECK(tr.rows.front()[f] == Approx(spec.desired_force).epsilon(1e-12));  // at equilibrium
  CHECK(std::abs(tr.rows[15][f] - spec.desired_force) > 0.1);              // pushed by the pulse
  options.disturbance.pulses[0].actuator = "hub_torque";
  CHECK_THROWS_WITH(test_support::run(m, options),
                    Catch::Contains("no actuator 'hub_torque'") && Catch::Contains("slider_force"));
}

TEST_CASE("Generic analyses on the second model: spectrum and exact response", "[models][slider_contact]")
{
  const SliderContact spec;
  const auto m = spec.build();
  const Exact exact(spec);
  const analysis::LtiClosedLoop lti = analysis::linearize(m.system, *m.controller);
  const analysis::ModalResponse response = analysis::modal_response(lti);
  // One coordinate survives the constraint: the pair −σ ± iω_d.
  REQUIRE(response.modes.values.size() == 2);
  for (const auto& l : response.modes.values) {
    INFO("eigenvalue " << l);
    CHECK(l.real() == Approx(-exact.sigma).epsilon(1e-12));
    CHECK(std::abs(l.imag()) == Approx(exact.omega_d).epsilon(1e-12));
  }
  for (double t : {0.0, 0.05, 0.3}) {
    const auto st = analysis::from_rest(lti, response, t);
    INFO("t = " << t);
    CHECK(analysis::read(m.system.reading("s").functional, st) == Approx(exact.s(t)).epsilon(1e-10).margin(1e-15));
    CHECK(analysis::read(m.system.reading("contact_force").functional, st) == Approx(exact.force(t)).epsilon(1e-10));
  }
  // Open loop, nothing locked: slider and plate move as one mass on the plate spring.
  const auto omega = analysis::constrained_modes(m.system, {}, 5);
  REQUIRE(omega.size() == 1);
  CHECK(omega[0] == Approx(std::sqrt(exact.k_w / (spec.parameters.slider_mass + exact.m_w))).epsilon(1e-13));
}
