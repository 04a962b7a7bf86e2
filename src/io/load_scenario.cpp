#include "flexarm/config/load_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "flexarm/error.hpp"

namespace flexarm::config {

namespace {

class Reader {
 public:
  Reader(std::string file, std::set<std::string> overridden)
      : file_(std::move(file)), overridden_(std::move(overridden))
  {
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const
  {
    std::ostringstream os;
    if (overridden_.count(key)) {
      os << "--set " << key << ": " << what;
    } else {
      os << file_;
      if (node.IsDefined() && node.Mark().line >= 0)
        os << ':' << node.Mark().line + 1 << ':' << node.Mark().column + 1;
      os << ": " << (key.empty() ? "(top level)" : key) << ": " << what;
    }
    throw ConfigError(os.str());
  }

 private:
  std::string file_;
  std::set<std::string> overridden_;
};

std::size_t edit_distance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

std::string join(const std::string& prefix, const std::string& key)
{
  if (key.empty()) return prefix;
  return prefix.empty() ? key : prefix + "." + key;
}

/// A mapping whose keys are checked against a fixed list.
class Section {
 public:
  Section(const Reader& reader, YAML::Node node, std::string path, std::vector<std::string> keys)
      : reader_(reader), node_(present(node)), path_(std::move(path)), keys_(std::move(keys))
  {
    if (node_.IsNull()) return;
    if (!node_.IsMap()) reader_.fail(node_, path_, "expected a mapping of keys");
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(keys_.begin(), keys_.end(), key) != keys_.end()) continue;
      std::string hint;
      std::size_t best = 3;
      for (const auto& k : keys_) {
        const std::size_t d = edit_distance(key, k);
        if (d < best) {
          best = d;
          hint = k;
        }
      }
      std::string what = "unknown key";
      if (!hint.empty()) what += " (did you mean '" + hint + "'?)";
      else {
        what += "; allowed:";
        for (const auto& k : keys_) what += " " + k;
      }
      reader_.fail(kv.first, join(path_, key), what);
    }
  }

  /// An absent section reads as empty (a fresh null node): its keys take their defaults.
  /// yaml-cpp nodes for missing keys are "invalid" and throw on most calls.
  static YAML::Node present(const YAML::Node& n)
  {
    return n.IsDefined() && !n.IsNull() ? n : YAML::Node();
  }

  [[nodiscard]] bool has(const std::string& key) const
  {
    const YAML::Node n = node(key);
    return n.IsDefined() && !n.IsNull();
  }
  /// The value at `key` (a const lookup: never inserts into the tree).
  [[nodiscard]] YAML::Node node(const std::string& key) const
  {
    const YAML::Node& map = node_;
    return map.IsMap() ? map[key] : YAML::Node(YAML::NodeType::Undefined);
  }
  [[nodiscard]] std::string path(const std::string& key) const { return join(path_, key); }
  [[nodiscard]] Section section(const std::string& key, std::vector<std::string> keys) const
  {
    return Section(reader_, node(key), path(key), std::move(keys));
  }

  /// A finite real; `check` names the allowed range when it fails.
  double real(const std::string& key, std::optional<double> fallback,
              const std::function<bool(double)>& ok = nullptr, const char* range = "") const
  {
    if (!has(key)) {
      if (!fallback) reader_.fail(node_, path(key), "required key is missing");
      return *fallback;
    }
    const YAML::Node n = node(key);
    double v = 0.0;
    if (!n.IsScalar()) reader_.fail(n, path(key), "expected a number");
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      reader_.fail(n, path(key), "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) reader_.fail(n, path(key), "must be finite, got '" + n.Scalar() + "'");
    if (ok && !ok(v)) reader_.fail(n, path(key), std::string("must be ") + range + ", got " + n.Scalar());
    return v;
  }

  long integer(const std::string& key, long fallback, long min, long max) const
  {
    if (!has(key)) return fallback;
    const YAML::Node n = node(key);
    long v = 0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      v = n.as<long>();
    } catch (const YAML::Exception&) {
      reader_.fail(n, path(key), "expected an integer, got '" + (n.IsScalar() ? n.Scalar() : "a collection") + "'");
    }
    if (v < min || v > max)
      reader_.fail(n, path(key), "must be in [" + std::to_string(min) + ", " + std::to_string(max) +
                                     "], got " + std::to_string(v));
    return v;
  }

  bool boolean(const std::string& key, bool fallback) const
  {
    if (!has(key)) return fallback;
    const YAML::Node n = node(key);
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      reader_.fail(n, path(key), "expected true or false");
    }
  }

  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) const
  {
    if (!has(key)) return fallback;
    const YAML::Node n = node(key);
    if (!n.IsScalar()) reader_.fail(n, path(key), "expected a string");
    const std::string v = n.Scalar();
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string what = "unknown value '" + v + "'; allowed:";
      for (const auto& a : allowed) what += " " + a;
      reader_.fail(n, path(key), what);
    }
    return v;
  }

  std::string text(const std::string& key, const std::string& fallback) const
  {
    if (!has(key)) return fallback;
    const YAML::Node n = node(key);
    if (!n.IsScalar()) reader_.fail(n, path(key), "expected a string");
    return n.Scalar();
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const
  {
    reader_.fail(has(key) ? node(key) : node_, path(key), what);
  }

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> keys_;
};

const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };

/// Applies "a.b.c=value" to the tree; returns the dotted key.
std::string apply_override(YAML::Node& root, const std::string& assignment)
{
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError("--set " + assignment + ": empty component in key path");
    parts.push_back(p);
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": cannot parse value '" + value + "': " + e.msg);
  }
  // A component is "name" or "name[i]" (an existing item of a list, e.g. a torque pulse).
  // yaml-cpp's operator[] on non-const nodes creates keys, and assigning one Node to another
  // overwrites the first one's content: walk by pushing copies (handles) instead.
  auto split = [&](const std::string& part) -> std::pair<std::string, long> {
    const auto open = part.find('[');
    if (open == std::string::npos) return {part, -1};
    const auto close = part.find(']', open);
    long index = -1;
    try {
      if (close != part.size() - 1) throw std::invalid_argument(part);
      std::size_t used = 0;
      index = std::stol(part.substr(open + 1, close - open - 1), &used);
      if (used != close - open - 1 || index < 0) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw ConfigError("--set " + key + ": '" + part + "' is not name or name[index]");
    }
    return {part.substr(0, open), index};
  };
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto [name, index] = split(parts[i]);
    const bool last = i + 1 == parts.size();
    if (chain.back().IsDefined() && !chain.back().IsNull() && !chain.back().IsMap())
      throw ConfigError("--set " + key + ": the parent of '" + parts[i] + "' is not a section");
    if (index < 0) {
      if (last) chain.back()[name] = parsed;
      else chain.push_back(chain.back()[name]);
      continue;
    }
    chain.push_back(chain.back()[name]);
    if (!chain.back().IsSequence() || std::size_t(index) >= chain.back().size())
      throw ConfigError("--set " + key + ": '" + name + "' has no item " + std::to_string(index) +
                        " (lists can be edited, not extended, with --set)");
    if (last) chain.back()[std::size_t(index)] = parsed;
    else chain.push_back(chain.back()[std::size_t(index)]);
  }
  return key;
}

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides);

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scenario(buffer.str(), path, overrides);
}

Scenario parse_scenario(const std::string& content, const std::string& path, const std::vector<std::string>& overrides)
{
  try {
    return parse(content, path, overrides);
  } catch (const ConfigError&) {
    throw;
  } catch (const YAML::Exception& e) {  // a shape of input that parse() does not check for
    const std::string where =
        e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) : "";
    throw ConfigError(path + where + ": invalid config: " + e.msg);
  }
}

namespace {

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides)
{
  if (content.find('\0') != std::string::npos) throw ConfigError(path + ": not a text file (contains NUL bytes)");

  YAML::Node root;
  try {
    root = YAML::Load(content);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": malformed YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) {
    if (overrides.empty()) throw ConfigError(path + ": the config is empty");
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) throw ConfigError(path + ":1:1: (top level): expected a mapping of sections");

  std::set<std::string> overridden;
  for (const auto& o : overrides) overridden.insert(apply_override(root, o));

  const Reader reader(path, overridden);
  const Section top(reader, root, "",
                    {"model", "arm", "motor", "tip_body", "contact", "controller", "sensors",
                     "disturbance", "initial", "discretization", "solver", "output"});
  Scenario s;
  s.source = path;
  top.choice("model", "morita2002", {"morita2002"});

  const Section arm = top.section("arm", {"length", "mass_per_length", "torsional_inertia_per_length",
                                          "bending_stiffness", "torsional_stiffness"});
  if (!top.has("arm")) top.fail("arm", "required section is missing");
  s.arm.length = arm.real("length", std::nullopt, positive, "> 0");
  s.arm.mass_per_length = arm.real("mass_per_length", std::nullopt, positive, "> 0");
  s.arm.torsional_inertia_per_length = arm.real("torsional_inertia_per_length", std::nullopt, positive, "> 0");
  s.arm.bending_stiffness = arm.real("bending_stiffness", std::nullopt, positive, "> 0");
  s.arm.torsional_stiffness = arm.real("torsional_stiffness", std::nullopt, positive, "> 0");

  if (!top.has("motor")) top.fail("motor", "required section is missing");
  const Section motor = top.section("motor", {"inertia"});
  s.arm.motor_inertia = motor.real("inertia", std::nullopt, positive, "> 0");

  if (!top.has("tip_body")) top.fail("tip_body", "required section is missing");
  const Section tip = top.section("tip_body", {"mass", "inertia_x", "com_offset", "contact_offset"});
  s.arm.tip.mass = tip.real("mass", std::nullopt, positive, "> 0");
  s.arm.tip.inertia_x = tip.real("inertia_x", std::nullopt, non_negative, ">= 0");
  s.arm.tip.com_offset = tip.real("com_offset", std::nullopt);
  s.arm.tip.contact_offset = tip.real("contact_offset", std::nullopt);

  const Section contact = top.section("contact", {"desired_force"});
  s.desired_force = contact.real("desired_force", 2.0);

  if (!top.has("controller")) top.fail("controller", "required section is missing");
  const Section ctl = top.section("controller", {"type", "kp", "kd", "ks", "allow_unproven_gains"});
  const std::string type = ctl.choice("type", "", {"pd", "pds"});
  if (type.empty()) ctl.fail("type", "required key is missing (pd or pds)");
  s.controller = type == "pd" ? ControllerType::pd : ControllerType::pds;
  s.gains.kp = ctl.real("kp", std::nullopt);
  s.gains.kd = ctl.real("kd", std::nullopt);
  s.gains.ks = ctl.real("ks", s.controller == ControllerType::pd ? std::optional<double>(0.0) : std::nullopt);
  if (s.controller == ControllerType::pd && s.gains.ks != 0.0)
    ctl.fail("ks", "a pd controller has no strain feedback: remove ks or use type: pds");
  s.allow_unproven_gains = ctl.boolean("allow_unproven_gains", false);
  if (!s.allow_unproven_gains) {
    if (!(s.gains.kp > 0)) ctl.fail("kp", "must be > 0 for the Lyapunov proof (set allow_unproven_gains: true to run anyway)");
    if (!(s.gains.kd > 0)) ctl.fail("kd", "must be > 0 for the Lyapunov proof (set allow_unproven_gains: true to run anyway)");
    if (!(1.0 + s.gains.ks > 0))
      ctl.fail("ks", "must be > -1 (k2 = 1 + ks > 0) for the Lyapunov proof (set allow_unproven_gains: true to run anyway)");
  }

  const Section sensors = top.section("sensors", {"root_moment", "gauge_position", "force_filter_bandwidth"});
  s.sensors.root_moment = sensors.choice("root_moment", "consistent_reaction",
                                         {"consistent_reaction", "strain_gauge"}) == "strain_gauge"
                              ? assembly::RootMomentSensor::strain_gauge
                              : assembly::RootMomentSensor::consistent_reaction;
  s.sensors.gauge_position = sensors.real("gauge_position", 0.0);
  s.force_filter_bandwidth = sensors.real("force_filter_bandwidth", 200.0, positive, "> 0");
  if (s.sensors.gauge_position < 0 || s.sensors.gauge_position > s.arm.length)
    sensors.fail("gauge_position", "must lie on the arm, 0 <= r_g <= arm.length");

  const Section disc = top.section("discretization", {"elements", "torsion_element"});
  s.discretization.elements = int(disc.integer("elements", 16, 1, 1000000));
  s.discretization.torsion = disc.choice("torsion_element", "quadratic", {"quadratic", "linear"}) == "linear"
                                 ? assembly::TorsionElement::linear
                                 : assembly::TorsionElement::quadratic;

  const Section solver = top.section("solver", {"t_end", "rtol", "atol", "algebraic_atol", "max_order", "max_steps", "max_step"});
  auto& sim = s.simulation;
  sim.t_end = solver.real("t_end", 5.0, positive, "> 0");
  sim.ida.rtol = solver.real("rtol", 1e-6, [](double v) { return v > 0 && v < 1; }, "in (0, 1)");
  sim.ida.atol = solver.real("atol", 1e-8, positive, "> 0");
  sim.ida.algebraic_atol = solver.real("algebraic_atol", 1e-6, positive, "> 0");
  sim.ida.max_order = int(solver.integer("max_order", 5, 1, 5));
  sim.ida.max_steps = solver.integer("max_steps", 100000, 1, 1000000000);
  sim.ida.max_step = solver.real("max_step", 0.0, non_negative, ">= 0 (0: no limit)");

  const Section output = top.section("output", {"interval", "file"});
  sim.output_interval = output.real("interval", 1e-3, positive, "> 0");
  if (sim.output_interval > sim.t_end) output.fail("interval", "must not exceed solver.t_end");
  if (sim.t_end / sim.output_interval > 1e8) output.fail("interval", "gives more than 1e8 rows");
  s.output_file = output.text("file", std::filesystem::path(path).stem().string() + ".csv");

  const Section initial = top.section("initial", {"state"});
  sim.start_at_equilibrium = initial.choice("state", "rest", {"rest", "equilibrium"}) == "equilibrium";

  const Section dist = top.section("disturbance", {"torque_pulses"});
  if (dist.has("torque_pulses")) {
    const YAML::Node list = dist.node("torque_pulses");
    if (!list.IsSequence()) dist.fail("torque_pulses", "expected a list of {start, end, torque}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Section p(reader, list[i], dist.path("torque_pulses") + "[" + std::to_string(i) + "]",
                      {"start", "end", "torque"});
      if (!list[i].IsMap()) p.fail("", "expected {start, end, torque}");
      control::TorquePulse pulse;
      pulse.start = p.real("start", std::nullopt, non_negative, ">= 0");
      pulse.end = p.real("end", std::nullopt);
      pulse.torque = p.real("torque", std::nullopt);
      if (!(pulse.end > pulse.start)) p.fail("end", "must be greater than start");
      sim.disturbance.pulses.push_back(pulse);
    }
  }
  return s;
}

}  // namespace

}  // namespace flexarm::config
