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
#include "flexarm/models/morita2002/config.hpp"

namespace flexarm::config {

namespace {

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

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides,
               const ModelTable& models);

}  // namespace

const ModelTable& builtin_models()
{
  static const ModelTable table{{"morita2002", models::morita2002::config_parser()}};
  return table;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides, const ModelTable& models)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scenario(buffer.str(), path, overrides, models);
}

Scenario parse_scenario(const std::string& content, const std::string& path, const std::vector<std::string>& overrides,
                        const ModelTable& models)
{
  try {
    return parse(content, path, overrides, models);
  } catch (const ConfigError&) {
    throw;
  } catch (const YAML::Exception& e) {  // a shape of input that parse() does not check for
    const std::string where =
        e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) : "";
    throw ConfigError(path + where + ": invalid config: " + e.msg);
  }
}

namespace {

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides,
               const ModelTable& models)
{
  if (models.empty()) throw ConfigError(path + ": no model parsers are registered");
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
  // The model decides which other top-level sections exist: peek at it before the key check
  // (an unknown or malformed name is reported by the choice() below, after that check).
  // The model decides which other top-level sections exist, so it is read first.
  const std::string default_model = models.count("morita2002") ? "morita2002" : models.begin()->first;
  std::vector<std::string> names, present;
  for (const auto& entry : models) names.push_back(entry.first);
  for (const auto& kv : root) present.push_back(kv.first.as<std::string>());
  Scenario s;
  s.source = path;
  s.model = Section(reader, root, "", present).choice("model", default_model, names);
  const ModelParser& parser = models.at(s.model);
  std::vector<std::string> keys{"model"};
  keys.insert(keys.end(), parser.sections.begin(), parser.sections.end());
  for (const char* common : {"disturbance", "initial", "solver", "output"}) keys.push_back(common);
  const Section top(reader, root, "", keys);
  s.spec = parser.parse(top);

  const Section solver =
      top.section("solver", {"t_end", "method", "rtol", "atol", "algebraic_atol", "max_order", "max_steps", "max_step"});
  auto& sim = s.simulation;
  const std::string method = solver.choice("method", "auto", {"auto", "ida", "exact"});
  sim.method = method == "exact" ? Method::exact : method == "ida" ? Method::ida : Method::automatic;
  s.method_location = solver.path("method");
  if (overridden.count(s.method_location)) {
    s.method_location = "--set " + s.method_location;
  } else if (solver.has("method")) {
    const YAML::Mark mark = solver.node("method").Mark();
    s.method_location = path + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": " +
                        s.method_location;
  }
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

  const Section dist = top.section("disturbance", {"torque_pulses"});  // pulses on hub_torque
  if (dist.has("torque_pulses")) {
    const YAML::Node list = dist.node("torque_pulses");
    if (!list.IsSequence()) dist.fail("torque_pulses", "expected a list of {start, end, torque}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Section p(reader, list[i], dist.path("torque_pulses") + "[" + std::to_string(i) + "]",
                      {"start", "end", "torque"});
      if (!list[i].IsMap()) p.fail("", "expected {start, end, torque}");
      control::Pulse pulse;
      pulse.actuator = "hub_torque";
      pulse.start = p.real("start", std::nullopt, non_negative, ">= 0");
      pulse.end = p.real("end", std::nullopt);
      pulse.value = p.real("torque", std::nullopt);
      if (!(pulse.end > pulse.start)) p.fail("end", "must be greater than start");
      sim.disturbance.pulses.push_back(pulse);
    }
  }
  return s;
}

}  // namespace

}  // namespace flexarm::config
