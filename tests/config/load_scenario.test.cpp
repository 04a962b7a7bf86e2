#include "flexarm/config/load_scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"
#include "flexarm/models/morita2002/model.hpp"
#include "flexarm/resource_estimate.hpp"

using flexarm::ConfigError;
using flexarm::config::load_scenario;
using flexarm::models::morita2002::Morita2002;

namespace {
const std::string pds = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_step.yaml";
std::string bad_dir() { return std::string(FLEXARM_TEST_DIR) + "/config/bad/"; }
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
  const auto s = load_scenario(pds, {"discretization.modes=all", "discretization.modes=all",
                                     "discretization.elements=40", "solver.t_end=0.5", "solver.rtol=1e-6",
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
  CHECK(load_scenario(pulse, {"disturbance.torque_pulses[0].torque=3.5"}).simulation.disturbance.pulses[0].value ==
        3.5);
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
  CHECK_THROWS_WITH(load_scenario(alias, {"controller.kp=30", "tip_body.mass=-1"}),
                    Catch::Contains("--set tip_body.mass"));
}

TEST_CASE("Messages escape control characters and cut long values", "[config]")
{
  CHECK(flexarm::printable("a\nb\tc\x01\x7f") == "a\\nb\\tc\\x01\\x7f");
  CHECK(flexarm::printable("größe") == "größe");
  const std::string cut = flexarm::printable(std::string(1000, 'x'));
  CHECK(cut == std::string(200, 'x') + "… (1000 bytes)");
  // Bytes that are not UTF-8 (a Latin-1 name, a stray continuation, an overlong form, a
  // surrogate) and the C1 controls (U+009B is a terminal's CSI) are escaped byte by byte.
  CHECK(flexarm::printable("gr\xf6\xdf"
                           "e") == "gr\\xf6\\xdf"
                                   "e");
  CHECK(flexarm::printable("a\x80"
                           "b\xc0\xaf"
                           "c\xed\xa0\x80") == "a\\x80"
                                               "b\\xc0\\xaf"
                                               "c\\xed\\xa0\\x80");
  CHECK(flexarm::printable("\xc2\x9b"
                           "31m") == "\\xc2\\x9b"
                                     "31m");
  CHECK(flexarm::printable("\xf0\x9f\x98\x80 \xe2\x82\xac") == "\xf0\x9f\x98\x80 \xe2\x82\xac");
  // A cut falls before a character that would cross it, never inside one.
  CHECK(flexarm::printable(std::string(199, 'x') + "\xc3\xa4yz") == std::string(199, 'x') + "… (203 bytes)");
}

namespace {

std::string data_file(const std::string& name)
{
  std::ifstream in(std::string(FLEXARM_DATA_DIR) + "/" + name);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// `text` with its first line that starts with `start` replaced by `line` (empty: removed).
std::string replace_line(const std::string& text, const std::string& start, const std::string& line)
{
  const std::size_t at = text.rfind("\n" + start) + 1;
  REQUIRE(at > 0);
  const std::size_t end = text.find('\n', at);
  return text.substr(0, at) + line + (line.empty() ? "" : "\n") + text.substr(end + 1);
}

/// The 1-based line of `text` that starts with `start`.
int line_of(const std::string& text, const std::string& start)
{
  const std::size_t at = text.rfind("\n" + start) + 1;
  return 1 + int(std::count(text.begin(), text.begin() + long(at), '\n'));
}

using flexarm::config::parse_scenario;

}  // namespace

TEST_CASE("An empty or null value in a file is an error naming its line and key, never the default", "[config]")
{
  const std::string arm = data_file("arm/morita_pds_step.yaml");
  struct Case {
    std::string text, key;
  };
  const std::vector<Case> cases{
      {replace_line(arm, "  elements: 64", "  elements:"), "discretization.elements"},
      {replace_line(arm, "  modes: 16", "  modes: ~"), "discretization.modes"},
      {replace_line(arm, "  t_end: 5.0", "  t_end: 5.0\n  method:"), "solver.method"},
      {replace_line(arm, "  interval: 1.0e-3", "  interval:"), "output.interval"},
      {arm + "  file:\n", "output.file"},
      {arm + "  field:\n", "output.field"},
      {arm + "damping:\n  rayleigh: {beta: null}\n", "damping.rayleigh.beta"},
      {arm + "slider:\n", "slider"},
      {arm + "disturbance:\n  torque_pulses:\n", "disturbance.torque_pulses"},
      {arm + "disturbance:\n  torque_pulses: [{start: 1, end: 2, torque: 1}, ~]\n", "disturbance.torque_pulses[1]"},
      {replace_line(replace_line(replace_line(replace_line(replace_line(arm, "  mass: 1.34", ""), "  inertia_x", ""),
                                              "  com_offset", ""),
                                 "  contact_offset", ""),
                    "tip_body:", "tip_body:"),
       "tip_body"},
      {replace_line(arm, "model: arm", "model:"), "model"},
      {replace_line(replace_line(arm, "  type: pds", "  type: pd"), "  ks: 5", "  ks: ~"), "controller.ks"},
  };
  for (const auto& c : cases) {
    INFO(c.key);
    CHECK_THROWS_WITH(
        parse_scenario(c.text, "nul.yaml"),
        Catch::Matches("nul\\.yaml:[0-9]+:[0-9]+: " + std::regex_replace(c.key, std::regex("[.\\[\\]]"), "\\$&") +
                       ": no value \\(an empty or null value would silently mean the default.*"));
  }
  // The line is the key's own.
  const std::string nul = replace_line(arm, "  elements: 64", "  elements:");
  CHECK_THROWS_WITH(parse_scenario(nul, "nul.yaml"),
                    Catch::StartsWith("nul.yaml:" + std::to_string(line_of(nul, "  elements:")) + ":3: "));
  // A value given by --set: the same rule, naming the --set.
  CHECK_THROWS_WITH(load_scenario(pds, {"damping={rayleigh: {beta: ~}}"}),
                    Catch::Contains("--set damping") && Catch::Contains("rayleigh.beta: no value"));
}

TEST_CASE("A complex key is an error naming its line", "[config]")
{
  CHECK_THROWS_WITH(parse_scenario("model: morita2002\n? [a, b]\n: 1\n", "k.yaml"),
                    Catch::StartsWith("k.yaml:2:3: (top level): a key must be a plain name, not a list"));
  CHECK_THROWS_WITH(parse_scenario(data_file("morita2002/pds_step.yaml") + "  {x: 1}: 2\n", "k.yaml"),
                    Catch::Contains(": output: a key must be a plain name, not a mapping"));
}

TEST_CASE("A typo in a section that a --set creates is the --set's", "[config]")
{
  const std::string arm = std::string(FLEXARM_DATA_DIR) + "/arm/morita_pds_step.yaml";
  CHECK_THROWS_WITH(load_scenario(arm, {"output.feild.stations=3"}),
                    Catch::Contains("--set output.feild.stations: output.feild: unknown key (did you mean 'field'?)"));
  CHECK_THROWS_WITH(load_scenario(arm, {"Solver.t_end=1"}), Catch::Contains("--set Solver.t_end: Solver: unknown key"));
  // A key of the file stays the file's.
  CHECK_THROWS_WITH(load_scenario(bad_dir() + "unknown_key.yaml", {"discretization.modes=all"}),
                    Catch::Matches(".*unknown_key\\.yaml:[0-9]+:[0-9]+: discretization\\.elemnts: unknown key.*"));
}

TEST_CASE("Quantities derived from several keys are checked as if they were given directly", "[config]")
{
  const std::string arm_endo = std::string(FLEXARM_DATA_DIR) + "/arm/endo_step.yaml";
  const std::string endo = std::string(FLEXARM_DATA_DIR) + "/endo/step.yaml";
  // κGA of 1 x 1e200 x 1e200 was inf (root_shear 0 in every row); E I of 1e200² or 1e-200² an internal error.
  CHECK_THROWS_WITH(load_scenario(arm_endo, {"arm.shear_modulus=1e200", "arm.area=1e200"}),
                    Catch::Contains("--set arm.area: kappa G A (arm.shear_stiffness) = arm.shear_coefficient x "
                                    "arm.shear_modulus x arm.area = inf overflows"));
  for (const std::string& cfg : {arm_endo, endo}) {
    INFO(cfg);
    CHECK_THROWS_WITH(load_scenario(cfg, {"arm.youngs_modulus=1e200", "arm.second_moment_of_area=1e200"}),
                      Catch::Contains("--set arm.second_moment_of_area: EI") &&
                          Catch::Contains("= arm.youngs_modulus x arm.second_moment_of_area = inf overflows"));
    CHECK_THROWS_WITH(load_scenario(cfg, {"arm.youngs_modulus=1e-200", "arm.second_moment_of_area=1e-200"}),
                      Catch::Contains("underflows to 0"));
    CHECK_THROWS_WITH(load_scenario(cfg, {"arm.youngs_modulus=1e-160", "arm.second_moment_of_area=1e-160"}),
                      Catch::Contains("underflows (below 2.2e-308)"));
    CHECK_NOTHROW(load_scenario(cfg, {"arm.youngs_modulus=1e150", "arm.second_moment_of_area=1e150"}));
  }
  CHECK_THROWS_WITH(load_scenario(endo, {"arm.area=10", "controller.shear_modulus=1e308"}),
                    Catch::Contains("--set controller.shear_modulus: the controller's K = arm.shear_coefficient x "
                                    "controller.shear_modulus x arm.area = inf overflows"));
  // k_i = k̃_i / M.
  std::string tilde = data_file("endo/step.yaml");
  for (int i = 1; i <= 8; ++i) {
    const std::string k = "  k" + std::to_string(i) + ":";
    const std::size_t at = tilde.find("\n" + k) + 1;
    tilde.insert(at + k.size() - 1, "_tilde");
  }
  CHECK_NOTHROW(parse_scenario(tilde, "tilde.yaml"));
  CHECK_THROWS_WITH(parse_scenario(tilde, "tilde.yaml", {"slider.mass=1e-300", "controller.k3_tilde=1e300"}),
                    Catch::Contains("--set controller.k3_tilde: k3 = controller.k3_tilde / the slider's mass = inf "
                                    "overflows"));
}

TEST_CASE("Prescribed motions beyond the representable range are refused at the key that sets them", "[config]")
{
  const std::string cfg = std::string(FLEXARM_DATA_DIR) + "/arm/morita_prescribed_rotation.yaml";
  // Accepted by validate, then "the state is not finite" or "declared affine" at t = 0.
  CHECK_THROWS_WITH(
      load_scenario(cfg, {"motor.motion.amplitude=1e200"}),
      Catch::Contains("--set motor.motion.amplitude: the motion's peak value |g| = 1e+200 exceeds 1e+12"));
  CHECK_THROWS_WITH(load_scenario(cfg, {"motor.motion.omega=1e300"}),
                    Catch::Contains("--set motor.motion.omega: the motion's peak rate |dg/dt|, a w/2 = 5e+297"));
  CHECK_THROWS_WITH(
      load_scenario(cfg, {"motor.motion.omega=1e8"}),
      Catch::Contains("--set motor.motion.omega: the motion's peak acceleration |d2g/dt2|, a w^2/2 = 5e+13"));
  CHECK_THROWS_WITH(load_scenario(cfg, {"motor.motion={type: ramp, rate: 1e300}"}),
                    Catch::Contains("--set motor.motion: motor.motion.rate: the motion's peak rate"));
  CHECK_THROWS_WITH(load_scenario(cfg, {"motor.motion={type: table, times: [0, 1e-300], values: [0, 0.01]}"}),
                    Catch::Contains("motor.motion.times: the motion's peak value |g|, of the spline"));
  // 0.01 (3 s^2 - 2 s^3), s = t/h: peak acceleration 0.06/h^2 at the points.
  CHECK_NOTHROW(load_scenario(cfg, {"motor.motion={type: table, times: [0, 1e-6], values: [0, 0.01]}"}));
  CHECK_THROWS_WITH(load_scenario(cfg, {"motor.motion={type: table, times: [0, 1e-7], values: [0, 0.01]}"}),
                    Catch::Contains("motor.motion.times: the motion's peak acceleration |d2g/dt2|, of the spline") &&
                        Catch::Contains("= 6e+12 exceeds"));
  CHECK_THROWS_WITH(load_scenario(cfg, {"motor.motion={type: table, times: [0, 1], values: [0, 1e300]}"}),
                    Catch::Contains("motor.motion.values: the motion's peak value"));
  CHECK_NOTHROW(load_scenario(cfg, {"motor.motion.omega=1e6"}));  // a w^2/2 = 5e9
  CHECK_NOTHROW(load_scenario(cfg, {"motor.motion={type: sine, amplitude: 1e-3, omega: 1e7}"}));
}

TEST_CASE("A spline table of the documented 100000 points at full precision loads", "[config]")
{
  // times and values shared one 100000-value cap (a 60000-point table was "aliases?"), and
  // full-precision numbers hit the 4 MiB cap first.
  {
    const std::size_t n = 100000;
    std::string times, values;
    char number[40];
    for (std::size_t i = 0; i < n; ++i) {
      const double t = double(i) / double(n - 1) * 0.7071067811865476;
      std::snprintf(number, sizeof number, "%s%.17g", i ? ", " : "", t);
      times += number;
      std::snprintf(number, sizeof number, "%s%.17g", i ? ", " : "", 1e-3 * std::sin(t) * std::sin(t));
      values += number;
    }
    const std::string text = replace_line(
        data_file("arm/morita_prescribed_rotation.yaml"),
        "  motion:", "  motion:\n    type: table\n    times: [" + times + "]\n    values: [" + values + "]");
    INFO(n << " points, " << text.size() << " bytes");
    CHECK(text.size() > (std::size_t(4) << 20));
    CHECK_NOTHROW(parse_scenario(text, "table.yaml"));
  }
}

TEST_CASE("solver.rtol below what IDA can keep, and duplicate field stations, are refused", "[config]")
{
  CHECK_THROWS_WITH(load_scenario(pds, {"solver.rtol=1e-300"}),
                    Catch::Contains("--set solver.rtol: must be in [1e-14, 1)"));
  CHECK(load_scenario(pds, {"solver.rtol=1e-14"}).simulation.ida.rtol == 1e-14);
  CHECK_THROWS_WITH(load_scenario(pds, {"solver.atol=1e-320"}),
                    Catch::Contains("--set solver.atol: must be >= 2.2e-308"));
  const std::string endo = std::string(FLEXARM_DATA_DIR) + "/endo/step.yaml";
  CHECK_THROWS_WITH(load_scenario(endo, {"output.field.stations=[0.5, 0.5, 0.2]"}),
                    Catch::Contains("output.field.stations[1]: x = 0.5 m is given twice (also as item 0)"));
  CHECK(load_scenario(endo, {"output.field.stations=[0.5, 0.2]"}).field.stations == std::vector<double>{0.5, 0.2});
  CHECK_THROWS_WITH(load_scenario(endo, {"output.field.interval=10"}),
                    Catch::Contains("--set output.field.interval: must not exceed solver.t_end"));
}

TEST_CASE("The field output counts against output.max_rows", "[config]")
{
  const std::string endo = std::string(FLEXARM_DATA_DIR) + "/endo/step.yaml";
  CHECK(load_scenario(endo).field_rows == 21 * 501);  // 21 stations every 0.01 s to 5 s
  // Validated as "about 2.52e+03 MB of CSV"; the run would have written about 3.7 TB.
  CHECK_THROWS_WITH(
      load_scenario(endo, {"output.field.stations=10000", "output.field.interval=0.001", "solver.t_end=5000"}),
      Catch::Contains("--set output.field.interval: the field output gives 50000010000 rows"));
  CHECK_THROWS_WITH(load_scenario(endo, {"output.max_rows=15000"}),
                    Catch::Contains("the field output gives 10521 rows") &&
                        Catch::Contains("beside the trace's 5001 rows"));
  CHECK_NOTHROW(load_scenario(endo, {"output.max_rows=15522"}));
}

TEST_CASE("Torque pulses: on an arm without a motor refused at their key, after t_end a note", "[config]")
{
  const std::string text = data_file("arm/endo_step.yaml");
  // An arm with the slider only: no hub_torque.
  std::string slider_only = replace_line(replace_line(text, "motor:", ""), "  inertia: 0.5", "");
  slider_only = replace_line(slider_only, "  type: boundary", "  type: none");
  for (int i = 1; i <= 8; ++i) slider_only = replace_line(slider_only, "  k" + std::to_string(i) + ":", "");
  for (const char* line : {"contact:", "  desired_force:", "  desired_slider_position:", "sensors:", "  cancellation:"})
    slider_only = replace_line(slider_only, line, "");
  CHECK_NOTHROW(parse_scenario(slider_only, "slider.yaml"));
  CHECK_THROWS_WITH(
      parse_scenario(slider_only + "disturbance:\n  torque_pulses: [{start: 0, end: 1, torque: 1}]\n", "slider.yaml"),
      Catch::Matches("slider\\.yaml:[0-9]+:[0-9]+: disturbance\\.torque_pulses: torque pulses act on the "
                     "motor \\(hub_torque\\), and this arm has no motor \\(its actuators: slider_force\\).*"));
  const std::string pulse = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_disturbance.yaml";
  CHECK(load_scenario(pulse, {"solver.t_end=1.2"}).notes.empty());
  const auto early = load_scenario(pulse, {"solver.t_end=0.5"});
  REQUIRE(early.notes.size() == 1);
  CHECK_THAT(early.notes[0],
             Catch::Matches(".*pds_disturbance\\.yaml:[0-9]+:[0-9]+: disturbance\\.torque_pulses\\[0\\]\\.start: "
                            "starts at t = 1 s, at or after solver\\.t_end = 0\\.5 s: it does not act in "
                            "this run"));
}

TEST_CASE("Every shipped model's size is known from its config, as its build makes it", "[config]")
{
  for (const auto& entry : std::filesystem::recursive_directory_iterator(FLEXARM_DATA_DIR)) {
    // data/sweeps holds sweep files (flexsim sweep), not configs.
    if (entry.path().extension() != ".yaml" || entry.path().parent_path().filename() == "sweeps") continue;
    INFO(entry.path());
    const auto sc = load_scenario(entry.path().string());
    REQUIRE(sc.size);
    const auto model = sc.spec->build();
    const flexarm::models::ModelSize built = flexarm::size_of(model);
    CHECK(sc.size->coordinates == built.coordinates);
    CHECK(sc.size->constraints == built.constraints);
    CHECK(sc.size->actuators == built.actuators);
    CHECK(sc.size->filter_states == built.filter_states);
    CHECK(sc.size->controller_states == built.controller_states);
    CHECK(sc.size->exact_applies == built.exact_applies);
    const auto before = flexarm::estimate_run(*sc.size, sc.simulation),
               after = flexarm::estimate_run(model, sc.simulation);
    CHECK(before.method == after.method);
    CHECK(before.states == after.states);
    CHECK(before.memory_bytes == after.memory_bytes);
    CHECK(sc.build.seconds < flexarm::announced_seconds);
    CHECK(sc.notes.empty());
  }
}

TEST_CASE("A build or run too large is known from the config alone, before anything is assembled", "[config]")
{
  // N = 10^6 was refused only after the model was built (17 s and 3.5 GB), or ran out of memory.
  for (const char* name : {"morita2002/pds_step.yaml", "endo/step.yaml", "arm/morita_pds_step.yaml"}) {
    INFO(name);
    const auto start = std::chrono::steady_clock::now();
    const auto sc = load_scenario(std::string(FLEXARM_DATA_DIR) + "/" + name,
                                  {"discretization.elements=1000000", "discretization.modes=all"});
    REQUIRE(sc.size);
    CHECK(sc.size->fe_coordinates == (std::string(name).rfind("endo", 0) == 0 ? 2000002 : 4000001));
    CHECK(sc.build.memory_bytes > 2e9);
    CHECK_THROWS_WITH(flexarm::check_resources(*sc.size, sc.simulation),
                      Catch::Contains("the run (exact, ") && Catch::Contains("states) needs about"));
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 1.0);
  }
  // Exact propagation's set-up is O(n^3): 190 s at N = 400 (n = 3202) on a 2-core machine.
  const auto n400 = load_scenario(pds, {"discretization.elements=400", "discretization.modes=all"});
  const auto e400 = flexarm::estimate_run(*n400.size, n400.simulation);
  CHECK(e400.states == 3202);
  CHECK(e400.setup_seconds > 60.0);
  const auto n200 = load_scenario(pds, {"discretization.elements=200", "discretization.modes=all"});
  CHECK(e400.setup_seconds / flexarm::estimate_run(*n200.size, n200.simulation).setup_seconds ==
        Approx(std::pow(3202.0 / 1602.0, 3)));
  // The modal basis of 2000 modes of 80000 coordinates (validate took more than a minute).
  const auto big = load_scenario(pds, {"discretization.elements=20000", "discretization.modes=2000"});
  CHECK(big.build.seconds > 600.0);
  REQUIRE(big.notes.size() == 1);
  CHECK_THAT(big.notes[0], Catch::Contains("--set discretization.modes: building the model (80001 FE coordinates, the "
                                           "2000 lowest modes of its interior) is expected to take about"));
}

TEST_CASE("What drives the arm is bounded where its energies stay representable", "[config]")
{
  // desired_force = 1e300 was an internal error ("lyapunov is declared an energy but its value
  // is not"); 1e308 gave fe.s_d = 0 against the closed form's 0.1 (flexsim equilibrium).
  const std::string endo = std::string(FLEXARM_DATA_DIR) + "/endo/step.yaml";
  const std::string arm = std::string(FLEXARM_DATA_DIR) + "/arm/endo_step.yaml";
  CHECK_THROWS_WITH(load_scenario(pds, {"contact.desired_force=1e300"}),
                    Catch::Contains("--set contact.desired_force: must be within +-1e12"));
  for (const std::string& cfg : {endo, arm}) {
    CHECK_THROWS_WITH(load_scenario(cfg, {"contact.desired_force=-1e308"}), Catch::Contains("must be within +-1e12"));
    CHECK_THROWS_WITH(load_scenario(cfg, {"contact.desired_slider_position=1e300"}),
                      Catch::Contains("--set contact.desired_slider_position: must be within +-1e12"));
  }
  CHECK_NOTHROW(load_scenario(pds, {"contact.desired_force=-1e12"}));
  const std::string pulse = std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_disturbance.yaml";
  CHECK_THROWS_WITH(load_scenario(pulse, {"disturbance.torque_pulses[0].torque=1e300"}),
                    Catch::Contains("--set disturbance.torque_pulses[0].torque: must be within +-1e12"));
}
