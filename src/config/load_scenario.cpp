#include "flexarm/config/load_scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "flexarm/error.hpp"
#include "flexarm/models/arm/config.hpp"
#include "flexarm/models/endo/config.hpp"
#include "flexarm/models/morita2002/config.hpp"

namespace flexarm::config {

namespace {

/// Configs are a few kB; this bounds the memory yaml-cpp takes (about 90 times the text).
constexpr std::size_t max_config_bytes = std::size_t(4) << 20;
/// Bounds for the walk over the tree (aliases may nest a node in itself, or multiply it).
constexpr int max_depth = 64;
constexpr long max_nodes = 100000;  // a config has about 50; a long pulse list a few thousand

std::string line_of(const YAML::Mark& mark) { return std::to_string(mark.line + 1); }

std::string at(const std::string& file, const YAML::Mark& mark)
{
  return mark.line >= 0 ? file + ":" + line_of(mark) + ":" + std::to_string(mark.column + 1) : file;
}

std::string join_key(const std::string& prefix, const std::string& key)
{
  return prefix.empty() ? key : prefix + "." + key;
}

/// Throws ConfigError for a key given twice in one mapping, at any depth (yaml-cpp keeps
/// both and reads the first, so an edit appended to a config would be silently ignored).
void check_unique_keys(const YAML::Node& node, const std::string& file, const std::string& path, int depth,
                       long& visited)
{
  if (++visited > max_nodes) throw ConfigError(file + ": the config expands to more than 100000 values (aliases?)");
  if (depth > max_depth)
    throw ConfigError(at(file, node.Mark()) + ": " + printable(path) + ": nested deeper than " +
                      std::to_string(max_depth) + " levels (an alias inside itself?)");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_unique_keys(node[i], file, path + "[" + std::to_string(i) + "]", depth + 1, visited);
  } else if (node.IsMap()) {
    std::vector<std::pair<std::string, YAML::Mark>> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
      if (kv.first.IsScalar()) {
        for (const auto& [k, mark] : seen)
          if (k == key)
            throw ConfigError(at(file, kv.first.Mark()) + ": " + printable(join_key(path, key)) +
                              ": duplicate key (first given at line " + line_of(mark) +
                              "); give each key once");
        seen.emplace_back(key, kv.first.Mark());
      }
      check_unique_keys(kv.second, file, join_key(path, key), depth + 1, visited);
    }
  }
}

/// The one YAML document of `text`; a second one is an error naming both. yaml-cpp's LoadAll
/// can loop without end on malformed text after a first document (the fuzzer found 18 bytes
/// that took 15 GB and did not return), so the first document is loaded alone and a second
/// one is found in the text: a line starting with "---" or "..." after content, followed by
/// more content. (Only a top-level block scalar could hold such a line, and a config is a
/// mapping.)
YAML::Node load_one_document(const std::string& text, const std::string& source)
{
  YAML::Node doc = YAML::Load(text);
  std::stringstream in(text);
  long first = -1, marker = -1, i = 0;
  for (std::string l; std::getline(in, l); ++i) {
    const bool is_marker = (l.rfind("---", 0) == 0 || l.rfind("...", 0) == 0) &&
                           (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    const std::string rest = is_marker ? l.substr(3) : l;
    const auto c = rest.find_first_not_of(" \t\r");
    const bool content = c != std::string::npos && rest[c] != '#';
    if (is_marker && first >= 0 && marker < 0) marker = i;
    if (!content) continue;
    if (first < 0) first = i;
    else if (marker >= 0)
      throw ConfigError(source + ":" + std::to_string(marker + 1) + ": a second YAML document starts here (the first " +
                        "starts at line " + std::to_string(first + 1) + "); a config is one document: remove the " +
                        "'---' and what follows, or merge it into the first");
  }
  return doc;
}

/// Whether `node` occurs more than once in the tree under `root` (an anchor and its aliases).
bool shared(const YAML::Node& root, const YAML::Node& node)
{
  long count = 0, visited = 0;
  std::function<void(const YAML::Node&, int)> walk = [&](const YAML::Node& n, int depth) {
    if (count > 1 || depth > max_depth || ++visited > max_nodes) return;
    if (n.is(node)) ++count;
    if (n.IsMap()) {
      for (const auto& kv : n) walk(kv.second, depth + 1);
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) walk(n[i], depth + 1);
    }
  };
  walk(root, 0);
  return count > 1;
}

/// Applies "a.b.c=value" to the tree; returns the dotted key. Copy-on-write: a section or
/// list on the way that YAML aliases share with another place is copied first, so the edit
/// changes this key only.
std::string apply_override(YAML::Node& root, const std::string& assignment)
{
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + printable(assignment) + ": expected key.path=value");
  const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const std::string shown = printable(key);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError("--set " + shown + ": empty component in key path");
    parts.push_back(p);
  }
  if (key.back() == '.') throw ConfigError("--set " + shown + ": empty component in key path");
  YAML::Node parsed;
  try {
    parsed = load_one_document(value, "--set " + shown);
    long visited = 0;
    check_unique_keys(parsed, "--set " + shown, "", 0, visited);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + shown + ": cannot parse value '" + printable(value) + "': " + e.msg);
  }
  if (!parsed.IsDefined() || parsed.IsNull())
    throw ConfigError("--set " + shown + "=" + printable(value) + ": no value (an empty or null value would " +
                      "silently mean the default: leave the --set out for that)");
  // A component is "name" or "name[i]" (an existing item of a list, e.g. a torque pulse).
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
      throw ConfigError("--set " + shown + ": '" + printable(part) + "' is not name or name[index]");
    }
    return {part.substr(0, open), index};
  };
  // Where no alias shares a node on the way (the usual case), edit in place. yaml-cpp's
  // operator[] on non-const nodes creates keys, and assigning one Node to another overwrites
  // the first one's content (in every place an alias shares it): walk by pushing copies
  // (handles) instead.
  bool aliased = false;
  {
    std::vector<YAML::Node> path{root};  // handles, never assigned to (see below)
    for (std::size_t i = 0; i < parts.size() && !aliased && path.back().IsDefined() && path.back().IsMap(); ++i) {
      const auto [name, index] = split(parts[i]);
      const YAML::Node& map = path.back();
      path.push_back(map[name]);  // const: a missing key gives an undefined node
      if (index >= 0 && path.back().IsDefined() && path.back().IsSequence() && std::size_t(index) < path.back().size()) {
        aliased = shared(root, path.back());
        const YAML::Node& list = path.back();
        path.push_back(list[std::size_t(index)]);
      }
      aliased = aliased || (path.back().IsDefined() && shared(root, path.back()));
    }
  }
  if (!aliased) {
    std::vector<YAML::Node> chain{root};
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const auto [name, index] = split(parts[i]);
      const bool last = i + 1 == parts.size();
      if (chain.back().IsDefined() && !chain.back().IsNull() && !chain.back().IsMap())
        throw ConfigError("--set " + shown + ": the parent of '" + printable(parts[i]) + "' is not a section");
      if (index < 0) {
        if (last) chain.back()[name] = parsed;
        else chain.push_back(chain.back()[name]);
        continue;
      }
      chain.push_back(chain.back()[name]);
      if (!chain.back().IsSequence() || std::size_t(index) >= chain.back().size())
        throw ConfigError("--set " + shown + ": '" + printable(name) + "' has no item " + std::to_string(index) +
                          " (lists can be edited, not extended, with --set)");
      if (last) chain.back()[std::size_t(index)] = parsed;
      else chain.push_back(chain.back()[std::size_t(index)]);
    }
    return key;
  }
  // Copy-on-write: rebuild the maps and lists on the path (keys and untouched values are the
  // same nodes, with their marks), so the places the aliases share keep their values.
  std::function<YAML::Node(const YAML::Node&, std::size_t)> edit = [&](const YAML::Node& node,
                                                                        std::size_t i) -> YAML::Node {
    if (i == parts.size()) return parsed;
    // Plain variables, not a structured binding: lambdas may capture those only from C++20
    // (clang 14, which builds the fuzzer, refuses it).
    const auto name_and_index = split(parts[i]);
    const auto& name = name_and_index.first;
    const auto index = name_and_index.second;
    if (node.IsDefined() && !node.IsNull() && !node.IsMap())
      throw ConfigError("--set " + shown + ": the parent of '" + printable(parts[i]) + "' is not a section");
    auto changed = [&](const YAML::Node& child) -> YAML::Node {
      if (index < 0) return edit(child, i + 1);
      if (!child.IsDefined() || !child.IsSequence() || std::size_t(index) >= child.size())
        throw ConfigError("--set " + shown + ": '" + printable(name) + "' has no item " + std::to_string(index) +
                          " (lists can be edited, not extended, with --set)");
      YAML::Node list(YAML::NodeType::Sequence);
      for (std::size_t j = 0; j < child.size(); ++j)
        list.push_back(j == std::size_t(index) ? edit(child[j], i + 1) : child[j]);
      return list;
    };
    YAML::Node map(YAML::NodeType::Map);
    bool found = false;
    if (node.IsMap()) {
      for (const auto& kv : node) {
        const bool match = !found && kv.first.IsScalar() && kv.first.Scalar() == name;
        found = found || match;
        map.force_insert(kv.first, match ? changed(kv.second) : kv.second);
      }
    }
    if (!found) map.force_insert(name, changed(YAML::Node()));
    return map;
  };
  root = edit(root, 0);
  return key;
}

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides,
               const ModelTable& models);

}  // namespace

const ModelTable& builtin_models()
{
  static const ModelTable table{{"morita2002", models::morita2002::config_parser()},
                                {"endo", models::endo::config_parser()},
                                {"arm", models::arm::config_parser()}};
  return table;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides, const ModelTable& models)
{
  const std::string shown = printable(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ConfigError(shown + ": cannot open the config file: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) throw ConfigError(shown + ": is a directory, not a config file");
  std::string content;
  char chunk[65536];
  for (;;) {  // read(2), not a stream: a pipe (flexsim run <(...)) works, and errors have a reason
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError(shown + ": cannot read the config file: " + std::strerror(errno));
    if (n == 0) break;
    content.append(chunk, std::size_t(n));
    if (content.size() > max_config_bytes)
      throw ConfigError(shown + ": larger than " + std::to_string(max_config_bytes >> 20) +
                        " MiB; a config is a few kB (is this the right file?)");
  }
  return parse_scenario(content, path, overrides, models);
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
    throw ConfigError(printable(path) + where + ": invalid config: " + e.msg);
  }
}

namespace {

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides,
               const ModelTable& models)
{
  const std::string file = printable(path);
  if (models.empty()) throw ConfigError(file + ": no model parsers are registered");
  if (content.find('\0') != std::string::npos) throw ConfigError(file + ": not a text file (contains NUL bytes)");
  if (content.size() > max_config_bytes)
    throw ConfigError(file + ": larger than " + std::to_string(max_config_bytes >> 20) + " MiB; a config is a few kB");
  // yaml-cpp does not take a bare CR as a line break: such a file would read as one line
  // (a comment, if it starts with one: "empty").
  for (std::size_t i = content.find('\r'); i != std::string::npos; i = content.find('\r', i + 1))
    if (i + 1 == content.size() || content[i + 1] != '\n')
      throw ConfigError(file + ":" + std::to_string(std::count(content.begin(), content.begin() + long(i), '\n') + 1) +
                        ": a line ends with a bare CR (classic Mac line endings); convert the file to LF (or CRLF) "
                        "line endings");

  YAML::Node root;
  try {
    root = load_one_document(content, file);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": malformed YAML: " + e.msg);
  }
  long visited = 0;
  check_unique_keys(root, file, "", 0, visited);
  if (!root.IsDefined() || root.IsNull()) {
    if (overrides.empty()) {
      const bool blank = content.find_first_not_of(" \t\r\n") == std::string::npos;
      throw ConfigError(file + (blank ? ": the config is empty" : ": the config has no settings (only comments)"));
    }
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) throw ConfigError(file + ":1:1: (top level): expected a mapping of sections");

  std::set<std::string> overridden;
  for (const auto& o : overrides) overridden.insert(apply_override(root, o));

  const Reader reader(file, overridden);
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
  s.method_location = solver.has("method") ? reader.location(solver.node("method"), solver.path("method"))
                                            : solver.path("method");
  sim.t_end = solver.real("t_end", 5.0, positive, "> 0");
  sim.ida.rtol = solver.real("rtol", 1e-6, [](double v) { return v > 0 && v < 1; }, "in (0, 1)");
  sim.ida.atol = solver.real("atol", 1e-8, positive, "> 0");
  sim.ida.algebraic_atol = solver.real("algebraic_atol", 1e-6, positive, "> 0");
  sim.ida.max_order = int(solver.integer("max_order", 5, 1, 5));
  sim.ida.max_steps = solver.integer("max_steps", 100000, 1, 1000000000);
  sim.ida.max_step = solver.real("max_step", 0.0, non_negative, ">= 0 (0: no limit)");

  const Section output = top.section("output", {"interval", "file", "max_rows", "field"});
  sim.output_interval = output.real("interval", 1e-3, positive, "> 0");
  if (sim.output_interval > sim.t_end) output.fail("interval", "must not exceed solver.t_end");
  s.max_rows = output.integer("max_rows", s.max_rows, 1, 1000000000000L);
  const long rows = output_rows(sim.t_end, sim.output_interval);
  if (rows > s.max_rows) {
    char what[200];
    std::snprintf(what, sizeof what, "gives %ld rows to t_end = %g s (about %.3g GB of CSV), more than output.max_rows = %ld",
                  rows, sim.t_end, double(rows) * 400e-9, s.max_rows);
    output.fail("interval", std::string(what) + "; raise output.interval, or output.max_rows if the disk holds it");
  }
  s.output_file = output.text("file", std::filesystem::path(path).stem().string() + ".csv");
  if (output.has("file")) {
    if (s.output_file.empty()) output.fail("file", "is empty; name the trace file");
    s.output_location = reader.location(output.node("file"), output.path("file"));
  } else {
    s.output_location = "the default trace name (<config stem>.csv)";
  }
  if (output.has("field")) {
    const Section field = output.section("field", {"stations", "interval", "file"});
    FieldOutput& f = s.field;
    f.enabled = true;
    if (!field.has("stations")) field.fail("stations", "required key is missing (a count n >= 2, or a list of x in m)");
    const YAML::Node stations = field.node("stations");
    f.stations_location = reader.location(stations, field.path("stations"));
    if (stations.IsSequence()) {
      if (stations.size() == 0 || stations.size() > 10000) field.fail("stations", "give 1 to 10000 positions x [m]");
      for (std::size_t i = 0; i < stations.size(); ++i) {
        const std::string where = field.path("stations") + "[" + std::to_string(i) + "]";
        double x = 0.0;
        if (!stations[i].IsScalar()) reader.fail(stations[i], where, "expected a number (a position x in m)");
        try {
          x = stations[i].as<double>();
        } catch (const YAML::Exception&) {
          reader.fail(stations[i], where, "expected a number, got '" + printable(stations[i].Scalar()) + "'");
        }
        if (!std::isfinite(x)) reader.fail(stations[i], where, "must be finite");
        f.stations.push_back(x);
      }
    } else {
      f.station_count = int(field.integer("stations", 0, 2, 10000));
    }
    const double interval = field.real("interval", sim.output_interval, positive, "> 0");
    const double ratio = interval / sim.output_interval;
    f.stride = long(std::llround(ratio));
    if (f.stride < 1 || std::abs(ratio - double(f.stride)) > 1e-9 * ratio)
    {
      char what[160];
      std::snprintf(what, sizeof what, "must be a whole multiple of output.interval (%g s): field rows fall on trace rows",
                    sim.output_interval);
      field.fail("interval", what);
    }
    if (field.has("file")) {
      f.file = field.text("file", "");
      if (f.file.empty()) field.fail("file", "is empty; name the field file");
      f.file_location = reader.location(field.node("file"), field.path("file"));
    } else {
      f.file_location = "the default field name (<trace stem>_field.csv)";
    }
  }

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
      pulse.location = reader.location(list[i], dist.path("torque_pulses") + "[" + std::to_string(i) + "]");
      pulse.start = p.real("start", std::nullopt, non_negative, ">= 0");
      pulse.end = p.real("end", std::nullopt);
      pulse.value = p.real("torque", std::nullopt);
      if (!(pulse.end > pulse.start)) p.fail("end", "must be greater than start");
      sim.disturbance.pulses.push_back(pulse);
    }
    // Every jump is a restart of the integrator; IDA cannot take steps much shorter than
    // 1e-10 of t (measured: an interval of 1e-11 s at t = 0.5 s fails). Jumps within rounding
    // of each other (time_tolerance) are one; others must lie resolvably far apart.
    const double dt = sim.output_interval;
    const auto resolvable = [dt](double t) { return std::max(1e-6 * dt, 1e-8 * std::abs(t)); };
    std::vector<double> jumps{0.0};
    for (double b : sim.disturbance.breakpoints())
      if (b < sim.t_end) jumps.push_back(b);
    jumps.push_back(sim.t_end);
    for (std::size_t j = 1; j < jumps.size(); ++j) {
      const double a = jumps[j - 1], b = jumps[j], gap = b - a;
      if (gap <= time_tolerance(b, dt) || gap >= resolvable(b)) continue;
      std::size_t which = 0;  // a pulse with this jump, for the message's line
      for (std::size_t i = 0; i < sim.disturbance.pulses.size(); ++i)
        if (sim.disturbance.pulses[i].start == b || sim.disturbance.pulses[i].end == b) which = i;
      char what[400];
      std::snprintf(what, sizeof what,
                    "the input jumps at t = %.17g s and %.17g s, only %.3g s apart: the integrator cannot resolve "
                    "intervals shorter than %.3g s (1e-6 of output.interval, or 1e-8 of t) between jumps, "
                    "solver.t_end and 0; make the times equal or move them apart",
                    a, b, gap, resolvable(b));
      const Section p(reader, list[which], dist.path("torque_pulses") + "[" + std::to_string(which) + "]",
                      {"start", "end", "torque"});
      p.fail(sim.disturbance.pulses[which].end == b ? "end" : "start", what);
    }
  }
  return s;
}

}  // namespace

}  // namespace flexarm::config
