#include "flexarm/config/load_scenario.hpp"

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"
#include "flexarm/models/morita2002/model.hpp"

using flexarm::ConfigError;
using flexarm::config::load_scenario;
using flexarm::models::morita2002::Morita2002;

namespace {
const std::string pds = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_step.yaml";
}

TEST_CASE("The shipped Morita configs load with the paper's parameters", "[config]")
{
  for (const char* name : {"pd_step", "pds_step", "pd_disturbance", "pds_disturbance"}) {
    const auto sc = load_scenario(std::string(FLEXARM_DATA_DIR) + "/morita2002/" + name + ".yaml");
    INFO(name);
    CHECK(sc.model == "morita2002");
    const auto& s = sc.model_as<Morita2002>();
    const auto preset = flexarm::models::morita2002::morita2002_arm();  // the library's copy of Section 5
    CHECK(s.arm.length == preset.length);
    CHECK(s.arm.mass_per_length == preset.mass_per_length);
    CHECK(s.arm.torsional_inertia_per_length == preset.torsional_inertia_per_length);
    CHECK(s.arm.torsional_stiffness == preset.torsional_stiffness);
    CHECK(s.arm.motor_inertia == preset.motor_inertia);
    CHECK(s.arm.tip.mass == preset.tip.mass);
    CHECK(s.arm.tip.inertia_x == preset.tip.inertia_x);
    CHECK(s.arm.tip.contact_offset == preset.tip.contact_offset);
    CHECK(s.arm.length == 0.85);
    CHECK(s.arm.bending_stiffness == 5.43);
    CHECK(s.arm.tip.com_offset == -0.05);
    CHECK(s.gains.kp == 20);
    CHECK(s.gains.kd == 10);
    CHECK(s.gains.ks == (std::string(name).rfind("pds", 0) == 0 ? 5.0 : 0.0));
    CHECK(sc.simulation.t_end == 5.0);
    const bool pulsed = std::string(name).find("disturbance") != std::string::npos;
    REQUIRE(sc.simulation.disturbance.pulses.size() == (pulsed ? 1u : 0u));
    if (pulsed) CHECK(sc.simulation.disturbance.pulses[0].actuator == "hub_torque");
  }
}

TEST_CASE("Dotted-path overrides (flexsim run --set) replace any value", "[config]")
{
  const auto s = load_scenario(pds, {"discretization.modes=all", "discretization.modes=all", "discretization.elements=40", "solver.t_end=0.5", "solver.rtol=1e-6",
                                     "solver.atol=1e-9", "output.interval=0.01", "initial.state=equilibrium"});
  CHECK(s.model_as<Morita2002>().discretization.elements == 40);
  CHECK(s.simulation.t_end == 0.5);
  CHECK(s.simulation.ida.rtol == 1e-6);
  CHECK(s.simulation.ida.atol == 1e-9);
  CHECK(s.simulation.output_interval == 0.01);
  CHECK(s.simulation.start_at_equilibrium);
  CHECK_THROWS_WITH(load_scenario(pds, {"solver.t_end=abc"}), Catch::Contains("--set solver.t_end: expected a number"));
  CHECK_THROWS_WITH(load_scenario(pds, {"arm.lenght=1"}), Catch::Contains("did you mean 'length'"));
  CHECK_THROWS_WITH(load_scenario(pds, {"nokey"}), Catch::Contains("expected key.path=value"));
  // List items are addressed by index; they can be edited, not added.
  const std::string pulse = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_disturbance.yaml";
  CHECK(load_scenario(pulse, {"disturbance.torque_pulses[0].torque=3.5"}).simulation.disturbance.pulses[0].value == 3.5);
  CHECK_THROWS_WITH(load_scenario(pulse, {"disturbance.torque_pulses[1].torque=1"}), Catch::Contains("has no item 1"));
  CHECK_THROWS_WITH(load_scenario(pulse, {"disturbance.torque_pulses[x].torque=1"}), Catch::Contains("name[index]"));
}

TEST_CASE("Errors name file, line, column and the dotted key", "[config]")
{
  const std::string bad = std::string(FLEXARM_TEST_DIR) + "/config/bad/";
  CHECK_THROWS_WITH(load_scenario(bad + "zero_mass.yaml"),
                    Catch::Matches(".*zero_mass\\.yaml:[0-9]+:[0-9]+: tip_body\\.mass: must be > 0.*"));
  CHECK_THROWS_WITH(load_scenario(bad + "unknown_key.yaml"), Catch::Contains("discretization.elemnts"));
  CHECK_THROWS_AS(load_scenario(bad + "binary.yaml"), ConfigError);
  CHECK_THROWS_AS(load_scenario("/nonexistent/config.yaml"), ConfigError);
}

TEST_CASE("Overrides through YAML aliases change the key they name only (copy-on-write)", "[config]")
{
  // kp: &gain 20, kd: *gain, and two pulses, the second an alias of the first.
  const std::string alias = std::string(FLEXARM_TEST_DIR) + "/config/alias.yaml";
  CHECK(load_scenario(alias).model_as<Morita2002>().gains.kd == 20.0);
  const auto s = load_scenario(alias, {"controller.kp=30", "disturbance.torque_pulses[1].torque=7"});
  CHECK(s.model_as<Morita2002>().gains.kp == 30.0);
  CHECK(s.model_as<Morita2002>().gains.kd == 20.0);  // the alias keeps the anchor's old value
  REQUIRE(s.simulation.disturbance.pulses.size() == 2);
  CHECK(s.simulation.disturbance.pulses[0].value == 2.0);
  CHECK(s.simulation.disturbance.pulses[1].value == 7.0);
  const auto t = load_scenario(alias, {"controller.kd=15"});
  CHECK(t.model_as<Morita2002>().gains.kp == 20.0);
  CHECK(t.model_as<Morita2002>().gains.kd == 15.0);
  CHECK_THROWS_WITH(load_scenario(alias, {"solver.t_end=1", "motor.inertia=0"}),
                    Catch::Contains("--set motor.inertia: must be > 0"));
  CHECK_THROWS_WITH(load_scenario(alias, {"controller.kp=30", "tip_body.mass=-1"}), Catch::Contains("--set tip_body.mass"));
}

TEST_CASE("Messages escape control characters and cut long values", "[config]")
{
  CHECK(flexarm::printable("a\nb\tc\x01\x7f") == "a\\nb\\tc\\x01\\x7f");
  CHECK(flexarm::printable("größe") == "größe");
  const std::string cut = flexarm::printable(std::string(1000, 'x'));
  CHECK(cut == std::string(200, 'x') + "… (1000 bytes)");
  // Bytes that are not UTF-8 (a Latin-1 name, a stray continuation, an overlong form, a
  // surrogate) and the C1 controls (U+009B is a terminal's CSI) are escaped byte by byte.
  CHECK(flexarm::printable("gr\xf6\xdf" "e") == "gr\\xf6\\xdf" "e");
  CHECK(flexarm::printable("a\x80" "b\xc0\xaf" "c\xed\xa0\x80") == "a\\x80" "b\\xc0\\xaf" "c\\xed\\xa0\\x80");
  CHECK(flexarm::printable("\xc2\x9b" "31m") == "\\xc2\\x9b" "31m");
  CHECK(flexarm::printable("\xf0\x9f\x98\x80 \xe2\x82\xac") == "\xf0\x9f\x98\x80 \xe2\x82\xac");
  // A cut falls before a character that would cross it, never inside one.
  CHECK(flexarm::printable(std::string(199, 'x') + "\xc3\xa4yz") == std::string(199, 'x') + "… (203 bytes)");
}
