#include "flexarm/config/section.hpp"

#include <cfloat>
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"

using flexarm::ConfigError;
using flexarm::config::positive;
using flexarm::config::Reader;
using flexarm::config::Section;

namespace {

/// A config text parsed as a file "cfg.yaml" would be; messages point into it (line:column
/// count from 1, as yaml-cpp's marks from 0 plus one).
struct Config {
  YAML::Node root;
  Reader reader;
  explicit Config(const std::string& text, std::map<std::string, std::string> overridden = {})
      : root(YAML::Load(text)), reader("cfg.yaml", std::move(overridden))
  {
  }
  /// The top-level section `name` with the allowed `keys`.
  [[nodiscard]] Section section(const std::string& name, std::vector<std::string> keys) const
  {
    const YAML::Node& top = root;  // a const lookup: never inserts
    return Section(reader, top[name], name, std::move(keys));
  }
};

const std::vector<std::string> arm_keys{"length", "mass", "elements", "theory", "torsion", "label"};

/// The message of the ConfigError that `f` throws ("" if it throws none).
template <class F>
std::string message_of(F&& f)
{
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Section: an unknown key names its line, column and path, with a hint or the allowed keys",
          "[config][section]")
{
  // "lenght" is one swap from "length"; "colour" is 3 or more edits from every allowed key.
  const Config c("arm:\n  mass: 1\n  lenght: 0.5\n");
  CHECK(message_of([&] { (void)c.section("arm", arm_keys); }) ==
        "cfg.yaml:3:3: arm.lenght: unknown key (did you mean 'length'?)");
  const Config far("arm:\n    colour: red\n");
  CHECK(message_of([&] { (void)far.section("arm", arm_keys); }) ==
        "cfg.yaml:2:5: arm.colour: unknown key; allowed: length mass elements theory torsion label");
  const Config scalar("arm: 3\n");
  CHECK(message_of([&] { (void)scalar.section("arm", arm_keys); }) == "cfg.yaml:1:6: arm: expected a mapping of keys");
  // A key with a control character is shown escaped, on one line.
  const Config odd("arm:\n  \"le\\x01ngth\": 1\n");
  CHECK(message_of([&] { (void)odd.section("arm", arm_keys); }) ==
        "cfg.yaml:2:3: arm.le\\x01ngth: unknown key (did you mean 'length'?)");
}

TEST_CASE("Section: an absent section reads as empty, its keys take their defaults", "[config][section]")
{
  const Config c("other: 1\n");
  const Section arm = c.section("arm", arm_keys);
  CHECK_FALSE(arm.has("length"));
  CHECK(arm.real("length", 2.5) == 2.5);
  CHECK(arm.integer("elements", 16, 1, 100) == 16);
  CHECK(arm.boolean("torsion", true));
  CHECK(arm.choice("theory", "timoshenko", {"euler_bernoulli", "timoshenko"}) == "timoshenko");
  CHECK(arm.text("label", "none") == "none");
  // A required key: the section has no place in the file, so the message has no line.
  CHECK(message_of([&] { (void)arm.real("length", std::nullopt); }) == "cfg.yaml: arm.length: required key is missing");
  CHECK(Section::present(c.root["nothing"]).IsNull());
  // A key written with no value (~) is absent too.
  const Config empty("arm:\n  length: ~\n");
  CHECK_FALSE(empty.section("arm", arm_keys).has("length"));
  CHECK(empty.section("arm", arm_keys).real("length", 1.0) == 1.0);
}

TEST_CASE("Section: node() and has() never insert into the tree", "[config][section]")
{
  const Config c("arm:\n  length: 0.5\n");
  const Section arm = c.section("arm", arm_keys);
  CHECK_FALSE(arm.has("mass"));
  CHECK_FALSE(arm.node("mass").IsDefined());
  (void)arm.real("mass", 1.0);
  const YAML::Node& top = c.root;
  CHECK(top["arm"].size() == 1);  // still only "length"
  CHECK(arm.node("length").as<double>() == 0.5);
  CHECK(arm.path("mass") == "arm.mass");
  CHECK(arm.path("") == "arm");
}

TEST_CASE("Section::real: finite numbers in range, else an error naming the key and the text", "[config][section]")
{
  const Config c("arm:\n  length: 0.5\n  mass: abc\n  elements: .inf\n  theory: -2\n  torsion: [1, 2]\n");
  const Section arm(c.reader, c.root["arm"], "arm", arm_keys);
  CHECK(arm.real("length", std::nullopt, positive, "> 0") == 0.5);
  CHECK(message_of([&] { (void)arm.real("mass", 1.0); }) == "cfg.yaml:3:9: arm.mass: expected a number, got 'abc'");
  CHECK(message_of([&] { (void)arm.real("elements", 1.0); }) ==
        "cfg.yaml:4:13: arm.elements: must be finite, got '.inf'");
  CHECK(message_of([&] { (void)arm.real("theory", 1.0, positive, "> 0"); }) ==
        "cfg.yaml:5:11: arm.theory: must be > 0, got -2");
  CHECK(message_of([&] { (void)arm.real("torsion", 1.0); }) == "cfg.yaml:6:12: arm.torsion: expected a number");
  // The drive range of config/section.hpp: ±1e12 allowed, beyond refused.
  const Config drive("c:\n  f: 1e12\n  g: -1.0000001e12\n");
  const Section s(drive.reader, drive.root["c"], "c", {"f", "g"});
  CHECK(s.real("f", 0.0, flexarm::config::drive, flexarm::config::drive_range) == 1e12);
  CHECK(message_of([&] {
          (void)s.real("g", 0.0, flexarm::config::drive, flexarm::config::drive_range);
        }).find("c.g: must be within +-1e12") != std::string::npos);
}

TEST_CASE("Section::integer: decimal digits only, no leading zero, within [min, max]", "[config][section]")
{
  const Config c("n:\n  a: 12\n  b: +7\n  c: -3\n  d: 020\n  e: 0x10\n  f: 11\n  g: 99999999999999999999\n"
                 "  h: 1.5\n  i: -007\n  j: [1]\n  k: 0\n");
  const Section n(c.reader, c.root["n"], "n", {"a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k"});
  CHECK(n.integer("a", 0, 1, 100) == 12);
  CHECK(n.integer("b", 0, 1, 100) == 7);
  CHECK(n.integer("c", 0, -10, 10) == -3);
  CHECK(n.integer("k", 5, 0, 10) == 0);
  CHECK(n.integer("absent", 5, 0, 10) == 5);
  // 020 would be octal 16 in YAML 1.1: refused, with the decimal spelling.
  CHECK(message_of([&] { (void)n.integer("d", 0, 0, 100); }) ==
        "cfg.yaml:5:6: n.d: '020': integers are decimal and a leading zero is not allowed (YAML 1.1 reads it as "
        "octal): write 20");
  CHECK(message_of([&] { (void)n.integer("i", 0, -100, 100); }).find("write -7") != std::string::npos);
  CHECK(message_of([&] { (void)n.integer("e", 0, 0, 100); }) == "cfg.yaml:6:6: n.e: expected an integer, got '0x10'");
  CHECK(message_of([&] { (void)n.integer("h", 0, 0, 100); }) == "cfg.yaml:9:6: n.h: expected an integer, got '1.5'");
  CHECK(message_of([&] { (void)n.integer("f", 0, 1, 10); }) == "cfg.yaml:7:6: n.f: must be in [1, 10], got 11");
  // Beyond long's range (strtol's ERANGE): the same range message, not a wrapped value.
  CHECK(message_of([&] { (void)n.integer("g", 0, 1, 10); }) ==
        "cfg.yaml:8:6: n.g: must be in [1, 10], got 99999999999999999999");
  CHECK(message_of([&] { (void)n.integer("j", 0, 1, 10); }) ==
        "cfg.yaml:11:6: n.j: expected an integer, got a collection");
}

TEST_CASE("Section::boolean, choice and text: the type and the allowed values", "[config][section]")
{
  const Config c("o:\n  on: true\n  off: false\n  bad: maybe\n  list: [true]\n  kind: timoshenko\n"
                 "  other: beam\n  name: arm one\n  map: {a: 1}\n");
  const Section o(c.reader, c.root["o"], "o", {"on", "off", "bad", "list", "kind", "other", "name", "map"});
  CHECK(o.boolean("on", false));
  CHECK_FALSE(o.boolean("off", true));
  CHECK(message_of([&] { (void)o.boolean("bad", false); }) == "cfg.yaml:4:8: o.bad: expected true or false");
  CHECK(message_of([&] { (void)o.boolean("list", false); }) == "cfg.yaml:5:9: o.list: expected true or false");
  const std::vector<std::string> theories{"euler_bernoulli", "timoshenko"};
  CHECK(o.choice("kind", "euler_bernoulli", theories) == "timoshenko");
  CHECK(message_of([&] { (void)o.choice("other", "euler_bernoulli", theories); }) ==
        "cfg.yaml:7:10: o.other: unknown value 'beam'; allowed: euler_bernoulli timoshenko");
  CHECK(message_of([&] { (void)o.choice("map", "euler_bernoulli", theories); }) ==
        "cfg.yaml:9:8: o.map: expected a string");
  CHECK(o.text("name", "") == "arm one");
  CHECK(message_of([&] { (void)o.text("list", ""); }) == "cfg.yaml:5:9: o.list: expected a string");
}

TEST_CASE("Section: nested sections carry the dotted path; fail() points at the key or the section",
          "[config][section]")
{
  const Config c("arm:\n  tip:\n    mass: 2\n    masss: 3\n");
  const Section arm(c.reader, c.root["arm"], "arm", {"tip"});
  CHECK(message_of([&] {
          (void)arm.section("tip", {"mass", "inertia"});
        }) == "cfg.yaml:4:5: arm.tip.masss: unknown key (did you mean 'mass'?)");
  const Section tip = arm.section("tip", {"mass", "masss"});
  CHECK(tip.real("mass", std::nullopt) == 2.0);
  CHECK(message_of([&] { tip.fail("mass", "too heavy"); }) == "cfg.yaml:3:11: arm.tip.mass: too heavy");
  // An absent key: the section's own place.
  CHECK(message_of([&] { tip.fail("inertia", "needs torsion"); }) == "cfg.yaml:3:5: arm.tip.inertia: needs torsion");
  // The top level has an empty path.
  CHECK(message_of([&] { c.reader.fail(c.root, "", "empty config"); }) == "cfg.yaml:1:1: (top level): empty config");
}

TEST_CASE("Reader: a key an override supplied is blamed on the --set", "[config][section]")
{
  // --set arm.length=-1 (the file had arm), and --set tip={masss: 1} (the file had no tip).
  const Config c("arm:\n  length: -1\n  tip:\n    masss: 1\n", {{"arm.length", "arm.length"}, {"arm.tip", "arm.tip"}});
  const Section arm(c.reader, c.root["arm"], "arm", {"length", "tip"});
  CHECK(message_of([&] { (void)arm.real("length", std::nullopt, positive, "> 0"); }) ==
        "--set arm.length: must be > 0, got -1");
  CHECK(message_of([&] { (void)arm.section("tip", {"mass"}); }) ==
        "--set arm.tip: arm.tip.masss: unknown key (did you mean 'mass'?)");
  CHECK(c.reader.location(c.root["arm"], "arm") == "cfg.yaml:2:3: arm");
  CHECK(c.reader.location(c.root["arm"]["length"], "arm.length") == "--set arm.length");
}

TEST_CASE("Section::derived and product: finite, normal numbers, as if given directly", "[config][section]")
{
  const Config c("arm:\n  e: 2e11\n  i: 3e-10\n  big: 1e200\n  small: 1e-200\n  zero: 0\n");
  const Section arm(c.reader, c.root["arm"], "arm", {"e", "i", "big", "small", "zero"});
  // EI = 2e11 · 3e-10 = 60, exactly as the product of the doubles.
  CHECK(arm.product({"e", "i"}, "EI") == 2e11 * 3e-10);
  CHECK(arm.derived("e", 60.0, "EI") == 60.0);
  // 1e200 · 1e200 overflows; 1e-200 · 1e-200 underflows to 0; DBL_MIN/4 is subnormal.
  CHECK(
      message_of([&] {
        (void)arm.product({"big", "big"}, "EI");
      }) ==
      "cfg.yaml:4:8: arm.big: EI = arm.big x arm.big = inf overflows: it must be finite, as if it were given directly");
  CHECK(message_of([&] {
          (void)arm.product({"small", "small"}, "EI");
        }) ==
        "cfg.yaml:5:10: arm.small: EI = arm.small x arm.small = 0 underflows to 0: it must be a normal number, as if "
        "it were given directly");
  CHECK(message_of([&] { (void)arm.derived("e", DBL_MIN / 4, "x"); }).find("underflows (below 2.2e-308)") !=
        std::string::npos);
  CHECK(message_of([&] { (void)arm.derived("e", -INFINITY, "x"); }).find("overflows") != std::string::npos);
  // Every factor required and > 0.
  CHECK(message_of([&] {
          (void)arm.product({"e", "absent"}, "EI");
        }) == "cfg.yaml:2:3: arm.absent: required key is missing (a factor of EI)");
  CHECK(message_of([&] { (void)arm.product({"zero", "e"}, "EI"); }) == "cfg.yaml:6:9: arm.zero: must be > 0, got 0");
}
