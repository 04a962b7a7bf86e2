#include "flexarm/config/load_scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <map>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "flexarm/config/arm_keys.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/arm/config.hpp"
#include "flexarm/models/endo/config.hpp"
#include "flexarm/models/morita2002/config.hpp"
#include "flexarm/resource_estimate.hpp"

namespace flexarm::config {

namespace {

/// Configs are a few kB, a full spline table (2 x 100000 numbers at 17 digits) about 5 MB.
constexpr std::size_t max_config_bytes = std::size_t(8) << 20;
/// Bounds for the walk over the tree (aliases may nest a node in itself, or multiply it).
constexpr int max_depth = 64;
constexpr long max_nodes = 250000;  // a config has about 50; a spline table up to 2 x 100000
/// The smallest solver.rtol: about 45 units of round-off (see its check).
constexpr double min_rtol = 1e-14;
/// yaml-cpp takes about 200 bytes a value (90 times the text of "0,0,0,…"): the values are
/// counted in the text before it is parsed, by the separators each needs (a comma, a line
/// break, an opening bracket or brace), so that its memory is bounded by max_nodes, not by
/// the size of the text.
long separators(const std::string& text)
{
  return long(
      std::count_if(text.begin(), text.end(), [](char c) { return c == ',' || c == '\n' || c == '[' || c == '{'; }));
}

[[noreturn]] void too_many_values(const std::string& file)
{
  throw ConfigError(file + ": the config holds more than " + std::to_string(max_nodes) + " values (counting each " +
                    "use of an alias); a config is a few hundred, a spline table at most 2 x 100000");
}

std::string line_of(const YAML::Mark& mark) { return std::to_string(mark.line + 1); }

std::string at(const std::string& file, const YAML::Mark& mark)
{
  return mark.line >= 0 ? file + ":" + line_of(mark) + ":" + std::to_string(mark.column + 1) : file;
}

std::string join_key(const std::string& prefix, const std::string& key)
{
  return prefix.empty() ? key : prefix + "." + key;
}

/// The checks every node of a config gets, at any depth (in the file and in a --set value):
/// a key is a plain name, given once in its mapping (yaml-cpp keeps both and reads the first,
/// so an edit appended to a config would be silently ignored), and every value is given (an
/// empty or null value would silently mean the default, or "absent", for every key).
void check_tree(const YAML::Node& node, const std::string& file, const std::string& path, int depth, long& visited)
{
  if (++visited > max_nodes) too_many_values(file);
  if (depth > max_depth)
    throw ConfigError(at(file, node.Mark()) + ": " + printable(path) + ": nested deeper than " +
                      std::to_string(max_depth) + " levels (an alias inside itself?)");
  const auto no_value = [&](const YAML::Mark& mark, const std::string& where) {
    throw ConfigError(at(file, mark) + ": " + printable(where.empty() ? "(top level)" : where) +
                      ": no value (an empty or null value would silently mean the default: give a value, or remove "
                      "the key to mean its default)");
  };
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item = path + "[" + std::to_string(i) + "]";
      if (node[i].IsNull()) no_value(node[i].Mark().line >= 0 ? node[i].Mark() : node.Mark(), item);
      check_tree(node[i], file, item, depth + 1, visited);
    }
  } else if (node.IsMap()) {
    std::vector<std::pair<std::string, YAML::Mark>> seen;
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())
        throw ConfigError(at(file, kv.first.Mark()) + ": " + printable(path.empty() ? "(top level)" : path) +
                          ": a key must be a plain name, not " +
                          (kv.first.IsNull()  ? "empty"
                           : kv.first.IsMap() ? "a mapping"
                                              : "a list"));
      const std::string key = kv.first.Scalar();
      for (const auto& [k, mark] : seen)
        if (k == key)
          throw ConfigError(at(file, kv.first.Mark()) + ": " + printable(join_key(path, key)) +
                            ": duplicate key (first given at line " + line_of(mark) + "); give each key once");
      seen.emplace_back(key, kv.first.Mark());
      if (kv.second.IsNull()) no_value(kv.first.Mark(), join_key(path, key));
      check_tree(kv.second, file, join_key(path, key), depth + 1, visited);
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

/// What an override names: its dotted key, and the first section on its way that the config
/// did not have (empty if none): the override creates it, so a misspelt name there is its own.
struct Override {
  std::string key, created;
};

/// One component of an override's key path: "name" or "name[i]" (an existing item of a list,
/// e.g. a torque pulse).
struct Component {
  std::string text;  ///< as given
  std::string name;
  long index = -1;  ///< -1: none
};

/// An override's key path and the value it sets.
struct Assignment {
  std::string key, shown;  ///< the dotted key, and as messages print it
  std::vector<Component> parts;
  YAML::Node value;
};

Component split_component(const std::string& part, const std::string& shown)
{
  const auto open = part.find('[');
  if (open == std::string::npos) return {part, part, -1};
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
  return {part, part.substr(0, open), index};
}

/// "a.b[1].c=value", checked: the components named, the value one checked YAML document.
Assignment parse_assignment(const std::string& assignment)
{
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set " + printable(assignment) + ": expected key.path=value");
  Assignment a;
  a.key = assignment.substr(0, eq);
  a.shown = printable(a.key);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(a.key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw ConfigError("--set " + a.shown + ": empty component in key path");
    parts.push_back(p);
  }
  if (a.key.back() == '.') throw ConfigError("--set " + a.shown + ": empty component in key path");
  try {
    a.value = load_one_document(value, "--set " + a.shown);
    long visited = 0;
    check_tree(a.value, "--set " + a.shown, "", 0, visited);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + a.shown + ": cannot parse value '" + printable(value) + "': " + e.msg);
  }
  if (!a.value.IsDefined() || a.value.IsNull())
    throw ConfigError("--set " + a.shown + "=" + printable(value) + ": no value (an empty or null value would " +
                      "silently mean the default: leave the --set out for that)");
  for (const auto& p : parts) a.parts.push_back(split_component(p, a.shown));
  return a;
}

/// The nodes on the assignment's path that the tree has, root first, by const lookups (yaml-cpp's
/// operator[] on non-const nodes creates keys, and assigning one Node to another overwrites the
/// first one's content in every place an alias shares it: the walk pushes handles instead);
/// `created` is the first section on the way that the tree lacks (empty: none).
std::vector<YAML::Node> existing_path(const YAML::Node& root, const Assignment& a, std::string& created)
{
  std::vector<YAML::Node> chain{root};
  std::string path;
  for (const auto& [text, name, index] : a.parts) {
    path = join_key(path, name);
    const YAML::Node& map = chain.back();
    if (!map.IsMap() || !map[name].IsDefined()) {
      created = path;
      break;
    }
    chain.push_back(map[name]);
    if (index >= 0 && chain.back().IsSequence() && std::size_t(index) < chain.back().size()) {
      const YAML::Node& list = chain.back();
      chain.push_back(list[std::size_t(index)]);
    }
    path += index >= 0 ? "[" + std::to_string(index) + "]" : "";
  }
  return chain;
}

[[noreturn]] void no_item(const Assignment& a, const std::string& name, long index)
{
  throw ConfigError("--set " + a.shown + ": '" + printable(name) + "' has no item " + std::to_string(index) +
                    " (lists can be edited, not extended, with --set)");
}

void check_parent(const Assignment& a, const YAML::Node& node, std::size_t i)
{
  if (node.IsDefined() && !node.IsNull() && !node.IsMap())
    throw ConfigError("--set " + a.shown + ": the parent of '" + printable(a.parts[i].text) + "' is not a section");
}

/// The edit where no alias shares a node on the path (the usual case): in place, so every
/// section keeps its mark (its file:line:column in later messages).
void edit_in_place(YAML::Node& root, const Assignment& a)
{
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const auto& [text, name, index] = a.parts[i];
    const bool last = i + 1 == a.parts.size();
    check_parent(a, chain.back(), i);
    if (index < 0) {
      if (last) chain.back()[name] = a.value;
      else chain.push_back(chain.back()[name]);
      continue;
    }
    chain.push_back(chain.back()[name]);
    if (!chain.back().IsSequence() || std::size_t(index) >= chain.back().size()) no_item(a, name, index);
    if (last) chain.back()[std::size_t(index)] = a.value;
    else chain.push_back(chain.back()[std::size_t(index)]);
  }
}

/// The edit where an alias shares a node on the path: the maps and lists on the path are
/// rebuilt (keys and untouched values stay the same nodes, with their marks), so the places
/// the aliases share keep their values. (yaml-cpp cannot give a copied node a mark, so the
/// rebuilt sections lose theirs: that is why the usual case edits in place.)
YAML::Node edit_copy_on_write(const YAML::Node& node, const Assignment& a, std::size_t i)
{
  if (i == a.parts.size()) return a.value;
  // Plain references, not a structured binding: lambdas may capture those only from C++20.
  const std::string& name = a.parts[i].name;
  const long index = a.parts[i].index;
  check_parent(a, node, i);
  auto changed = [&](const YAML::Node& child) -> YAML::Node {
    if (index < 0) return edit_copy_on_write(child, a, i + 1);
    if (!child.IsDefined() || !child.IsSequence() || std::size_t(index) >= child.size()) no_item(a, name, index);
    YAML::Node list(YAML::NodeType::Sequence);
    for (std::size_t j = 0; j < child.size(); ++j)
      list.push_back(j == std::size_t(index) ? edit_copy_on_write(child[j], a, i + 1) : child[j]);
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
}

/// Applies "a.b.c=value" to the tree, changing this key only.
Override apply_override(YAML::Node& root, const std::string& assignment)
{
  const Assignment a = parse_assignment(assignment);
  Override result{a.key, ""};
  const std::vector<YAML::Node> path = existing_path(root, a, result.created);
  const bool aliased =
      std::any_of(path.begin() + 1, path.end(), [&](const YAML::Node& node) { return shared(root, node); });
  if (aliased) root = edit_copy_on_write(root, a, 0);
  else edit_in_place(root, a);
  return result;
}

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides,
               const ModelTable& models);

/// "file:line:column: section.key" for the value at section.key of `root` (const lookups:
/// nothing is inserted), or the section's place if the key is absent, for messages.
std::string location_at(const Reader& reader, const YAML::Node& root, const std::string& section,
                        const std::string& key)
{
  const YAML::Node none(YAML::NodeType::Undefined);
  const YAML::Node outer = root.IsMap() ? static_cast<const YAML::Node&>(root)[section] : none;
  const YAML::Node inner = outer.IsDefined() && outer.IsMap() ? static_cast<const YAML::Node&>(outer)[key] : none;
  return reader.location(inner.IsDefined() ? inner : outer, section + "." + key);
}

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

/// The text's own checks, before YAML reads it: a text file, of config size, with line breaks
/// yaml-cpp takes, and not more values than the tree walk allows.
void check_text(const std::string& file, const std::string& content)
{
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
  if (separators(content) > max_nodes) too_many_values(file);
}

/// The config's tree, checked node by node: a mapping of sections (empty where only --set
/// overrides give settings).
YAML::Node read_tree(const std::string& file, const std::string& content, bool overridden)
{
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
  check_tree(root, file, "", 0, visited);
  if (!root.IsDefined() || root.IsNull()) {
    if (!overridden) {
      const bool blank = content.find_first_not_of(" \t\r\n") == std::string::npos;
      throw ConfigError(file + (blank ? ": the config is empty" : ": the config has no settings (only comments)"));
    }
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) throw ConfigError(file + ":1:1: (top level): expected a mapping of sections");
  return root;
}

/// Applies the --set overrides in order; gives each edited path (and each section an
/// override created) → the --set that supplied it.
std::map<std::string, std::string> apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides)
{
  std::map<std::string, std::string> overridden;
  for (const auto& o : overrides) {
    const Override applied = apply_override(root, o);
    overridden[applied.key] = applied.key;
    if (!applied.created.empty()) overridden.emplace(applied.created, applied.key);
  }
  return overridden;
}

/// A dotted key's node by const lookups (which never insert; reset(), not =, which would
/// rebind the tree's own nodes); undefined where a section on the way is absent.
YAML::Node node_at(const YAML::Node& root, const std::string& key)
{
  YAML::Node node;
  node.reset(root);
  for (std::size_t at = 0; at <= key.size();) {
    const std::size_t dot = std::min(key.find('.', at), key.size());
    const YAML::Node& parent = node;
    if (!parent.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = parent[key.substr(at, dot - at)];
    if (!child.IsDefined()) return child;
    node.reset(child);
    at = dot + 1;
  }
  return node;
}

/// The model's own sections, by its parser; the spec learns where its keys came from, for the
/// checks its build makes on combinations of them.
void read_model(const ModelParser& parser, const Section& top, const YAML::Node& root, Scenario& s)
{
  const Reader& reader = top.reader();
  // The spec is the parser's own (made non-const) until it is stored.
  const auto spec = std::const_pointer_cast<models::ModelSpec>(parser.parse(top));
  spec->keys.where = [reader, root](const std::string& key) { return reader.location(node_at(root, key), key); };
  spec->keys.given = [root](const std::string& key) { return node_at(root, key).IsDefined(); };
  s.spec = spec;
  // Where the mesh size came from, for messages about it (e.g. flexsim modes' round-off).
  const YAML::Node elements = node_at(root, "discretization.elements");
  s.elements_location = elements.IsDefined() ? reader.location(elements, "discretization.elements")
                                             : "discretization.elements (the default)";
  if (elements.IsDefined() && elements.IsScalar()) s.elements = elements.as<long>(0);  // checked by the model's parser
}

void read_solver(const Section& top, Scenario& s)
{
  const Section solver = top.section("solver", {"t_end", "method", "rtol", "atol", "algebraic_atol", "max_order",
                                                "max_steps", "max_step", "max_events"});
  auto& sim = s.simulation;
  const std::string method = solver.choice("method", "auto", {"auto", "ida", "exact"});
  sim.method = method == "exact" ? Method::exact : method == "ida" ? Method::ida : Method::automatic;
  s.method_location = solver.has("method") ? top.reader().location(solver.node("method"), solver.path("method"))
                                           : solver.path("method");
  sim.t_end = solver.real("t_end", 5.0, positive, "> 0");
  // IDA takes any rtol >= 0, but a relative error below about 100 units of round-off
  // (2.2e-16) is below the rounding of the state itself: its error weights 1/(rtol|y| + atol)
  // would then rest on atol alone, and the tolerance asked for would silently not be kept.
  sim.ida.rtol = solver.real(
      "rtol", 1e-6, [](double v) { return v >= min_rtol && v < 1; },
      "in [1e-14, 1) (a smaller relative error is below the round-off of the state, "
      "which IDA cannot keep)");
  // The error weights are 1/atol where a component is 0: atol must be a normal number.
  sim.ida.atol = solver.real(
      "atol", 1e-8, [](double v) { return v >= DBL_MIN; }, ">= 2.2e-308 (IDA weighs by 1/atol)");
  sim.ida.algebraic_atol = solver.real(
      "algebraic_atol", 1e-6, [](double v) { return v >= DBL_MIN; }, ">= 2.2e-308 (IDA weighs by 1/atol)");
  sim.ida.max_order = int(solver.integer("max_order", 5, 1, 5));
  sim.ida.max_steps = solver.integer("max_steps", 100000, 1, 1000000000);
  sim.ida.max_step = solver.real("max_step", 0.0, non_negative, ">= 0 (0: no limit)");
  sim.max_events = solver.integer("max_events", sim.max_events, 1, 1000000000);
}

/// A section whose keys the model's parser has checked (those present are all allowed here).
Section checked_section(const Section& top, const char* name, std::vector<std::string> keys)
{
  const YAML::Node node = Section::present(top.node(name));
  if (node.IsMap())
    for (const auto& kv : node) keys.push_back(kv.first.as<std::string>());
  return top.section(name, keys);
}

/// contact.type, restitution, capture_velocity and surface: the contact's law, every model's
/// (its own keys of `contact` its parser has read and checked).
void read_contact(const Section& top, Scenario& s)
{
  const Section contact = checked_section(top, "contact", with_contact_law({}));
  if (contact.has("desired_force") && contact.node("desired_force").IsMap())
    s.simulation.reference = read_force_reference(contact, std::nullopt);
  dae::ContactLaw& law = s.simulation.contact;
  law.unilateral = contact.choice("type", "bilateral", {"bilateral", "unilateral"}) == "unilateral";
  if (!law.unilateral) {
    for (const char* key : {"restitution", "capture_velocity", "surface"})
      if (contact.has(key)) contact.fail(key, "applies to a contact that can open: set contact.type: unilateral");
    return;
  }
  law.restitution = contact.real(
      "restitution", 0.0, [](double e) { return e >= 0.0 && e <= 1.0; }, "in [0, 1]");
  law.capture_velocity = contact.real("capture_velocity", dae::default_capture_velocity, non_negative, ">= 0 [m/s]");
  if (contact.has("surface")) {
    const Section surface = contact.section("surface", {"stiffness", "damping"});
    law.surface.stiffness = surface.real("stiffness", std::nullopt, positive, "> 0 [N/m]");
    law.surface.damping = surface.real("damping", 0.0, non_negative, ">= 0 [N s/m]");
    if (contact.has("restitution"))
      contact.fail("restitution", "applies to an impact on a rigid surface; a compliant surface (contact.surface) "
                                  "loses energy by its damping");
  }
}

/// initial.state, gap and approach_velocity.
void read_initial(const Section& top, Scenario& s)
{
  const Section initial = top.section("initial", {"state", "gap", "approach_velocity"});
  SimulationOptions& sim = s.simulation;
  sim.start_at_equilibrium = initial.choice("state", "rest", {"rest", "equilibrium"}) == "equilibrium";
  for (const char* key : {"gap", "approach_velocity"}) {
    if (!initial.has(key)) continue;
    if (!sim.contact.unilateral) initial.fail(key, "needs contact.type: unilateral (a bilateral contact cannot open)");
    if (sim.start_at_equilibrium)
      initial.fail(key, "initial.state: equilibrium starts with the tip on the surface; use initial.state: rest");
  }
  sim.initial_gap = initial.real(
      "gap", 0.0, [](double g) { return g >= 0.0 && g <= 1e3; }, "in [0, 1000] [m]");
  sim.approach_velocity = initial.real("approach_velocity", 0.0, drive, drive_range);
}

/// The most samples a run may take (10^8: minutes of law calls, gigabytes of rows).
constexpr double max_samples = 1e8;

/// controller.sample_period, delay and sample_offset: a sampled law's timing.
void read_sampling(const Section& top, Scenario& s)
{
  const Section ctl = checked_section(top, "controller", with_sampling({}));
  control::Sampling& sampling = s.simulation.sampling;
  if (!ctl.has("sample_period")) {
    for (const char* key : {"delay", "sample_offset"})
      if (ctl.has(key))
        ctl.fail(key, "needs controller.sample_period (a continuous law acts at once, at every instant)");
    return;
  }
  if (ctl.has("type") && ctl.node("type").IsScalar() && ctl.node("type").Scalar() == "none")
    ctl.fail("sample_period", "controller.type none has no law to sample");
  const double t_end = s.simulation.t_end;
  sampling.period = ctl.real(
      "sample_period", std::nullopt, [](double T) { return T > 0.0 && T <= 1e6; }, "in (0, 1e6] [s]");
  sampling.delay = ctl.real(
      "delay", 0.0, [](double d) { return d >= 0.0 && d <= 1e6; }, "in [0, 1e6] [s]");
  sampling.offset = ctl.real(
      "sample_offset", 0.0, [](double o) { return o >= 0.0 && o <= 1e6; }, "in [0, 1e6] [s]");
  if (sampling.offset >= t_end)
    ctl.fail("sample_offset", formatted("the first sample, at t = %g s, is at or after solver.t_end = %g s: the law "
                                        "would never act",
                                        sampling.offset, t_end));
  if (sampling.offset + sampling.delay >= t_end - time_tolerance(t_end, s.simulation.output_interval))
    s.notes.push_back(
        top.reader().location(ctl.node(ctl.has("delay") ? "delay" : "sample_offset"),
                              ctl.path(ctl.has("delay") ? "delay" : "sample_offset")) +
        formatted(": the first command arrives at t = %g s, at or after solver.t_end = %g s: no command acts in "
                  "this run",
                  sampling.offset + sampling.delay, t_end));
  if ((t_end - sampling.offset) / sampling.period > max_samples)
    ctl.fail("sample_period", formatted("takes %.3g samples over solver.t_end = %g s, more than %.0e: a longer period "
                                        "or a shorter run",
                                        (t_end - sampling.offset) / sampling.period, t_end, max_samples));
}

/// sensors.<reading>: {offset, noise: {sd}, quantization}, and sensors.seed.
void read_sensors(const Section& top, Scenario& s)
{
  const Section sensors = checked_section(top, "sensors", {});
  control::Sensors& out = s.simulation.sensors;
  const Reader& reader = top.reader();
  const YAML::Node node = Section::present(top.node("sensors"));
  if (node.IsMap())
    for (const auto& kv : node) {
      if (!kv.second.IsMap()) continue;  // the model's own keys
      const std::string reading = kv.first.as<std::string>();
      const Section c = sensors.section(reading, {"offset", "noise", "quantization"});
      control::SensorChannel channel;
      channel.reading = reading;
      channel.location = reader.location(kv.second, sensors.path(reading));
      channel.offset = c.real("offset", 0.0, drive, drive_range);
      if (c.has("noise")) channel.noise_sd = c.section("noise", {"sd"}).real("sd", std::nullopt, non_negative, ">= 0");
      channel.quantization = c.real("quantization", 0.0, non_negative, ">= 0 (0: none)");
      for (const char* key : {"noise", "quantization"})
        if (c.has(key) && !s.simulation.sampling.active())
          c.fail(key, "needs a sampled law (controller.sample_period): noise and quantisation are what a sampled "
                      "sensor reads at each sample, and a continuous law in the integrator would see a signal with "
                      "no time derivative");
      out.channels.push_back(std::move(channel));
    }
  if (sensors.has("seed")) out.seed = std::uint64_t(sensors.integer("seed", 0, 0, (1L << 62)));
}

/// actuators.<name>: {limit: L (±L) or {min, max}, rate_limit}.
void read_actuators(const Section& top, Scenario& s)
{
  const Section actuators = checked_section(top, "actuators", {});
  const Reader& reader = top.reader();
  const YAML::Node node = Section::present(top.node("actuators"));
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) actuators.fail("", "expected a map of actuator names to {limit, rate_limit}");
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    const Section a = actuators.section(name, {"limit", "rate_limit"});
    if (!kv.second.IsMap()) a.fail("", "expected {limit, rate_limit}");
    control::ActuatorLimit limit;
    limit.actuator = name;
    limit.location = reader.location(kv.second, actuators.path(name));
    if (a.has("limit")) {
      if (a.node("limit").IsMap()) {
        const Section l = a.section("limit", {"min", "max"});
        if (!l.has("min") && !l.has("max")) l.fail("", "give min, max or both");
        limit.min = l.real("min", -std::numeric_limits<double>::infinity(), drive, drive_range);
        limit.max = l.real("max", std::numeric_limits<double>::infinity(), drive, drive_range);
        if (l.has("min") && l.has("max") && !(limit.max > limit.min)) l.fail("max", "must be greater than min");
      } else {
        limit.max = a.real(
            "limit", std::nullopt, [](double v) { return v > 0.0 && v <= max_drive; },
            "> 0 (the range -limit..limit) and within 1e12");
        limit.min = -limit.max;
      }
    }
    if (a.has("rate_limit")) {
      limit.rate = a.real("rate_limit", std::nullopt, positive, "> 0 [unit/s]");
      if (!s.simulation.sampling.active())
        a.fail("rate_limit", "needs a sampled law (controller.sample_period): it limits how far each new command "
                             "moves from the one before");
    }
    if (!a.has("limit") && !a.has("rate_limit")) a.fail("", "give limit, rate_limit or both");
    s.simulation.actuator_limits.push_back(std::move(limit));
  }
}

/// output.field.stations given as a list of positions x [m]: each finite, each once.
std::vector<double> read_stations(const Section& field)
{
  const Reader& reader = field.reader();
  const YAML::Node stations = field.node("stations");
  if (stations.size() == 0 || stations.size() > 10000) field.fail("stations", "give 1 to 10000 positions x [m]");
  std::vector<double> xs;
  std::map<double, std::size_t> seen;  // x → its item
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
    // The field's rows are written station by station in the order given: a station
    // given twice would be written twice.
    const auto [same, fresh] = seen.emplace(x, i);
    if (!fresh)
      reader.fail(stations[i], where,
                  "x = " + printable(stations[i].Scalar()) + " m is given twice (also as item " +
                      std::to_string(same->second) + "); give each station once");
    xs.push_back(x);
  }
  return xs;
}

/// output.field: the stations, a stride of trace rows, and the file; its rows count against
/// output.max_rows with the trace's `rows`.
void read_field(const Section& output, long rows, Scenario& s)
{
  const auto& sim = s.simulation;
  const Section field = output.section("field", {"stations", "interval", "file"});
  FieldOutput& f = s.field;
  f.enabled = true;
  if (!field.has("stations")) field.fail("stations", "required key is missing (a count n >= 2, or a list of x in m)");
  f.stations_location = field.reader().location(field.node("stations"), field.path("stations"));
  if (field.node("stations").IsSequence()) f.stations = read_stations(field);
  else f.station_count = int(field.integer("stations", 0, 2, 10000));
  const double interval = field.real("interval", sim.output_interval, positive, "> 0");
  if (interval > sim.t_end) field.fail("interval", "must not exceed solver.t_end");
  const double ratio = interval / sim.output_interval;
  f.stride = long(std::llround(ratio));
  if (f.stride < 1 || std::abs(ratio - double(f.stride)) > 1e-9 * ratio)
    field.fail("interval",
               formatted("must be a whole multiple of output.interval (%g s): field rows fall on trace rows",
                         sim.output_interval));
  const long stations_count = f.stations.empty() ? f.station_count : long(f.stations.size());
  s.field_rows = ((rows - 1) / f.stride + 1) * stations_count;
  if (s.field_rows > s.max_rows - rows)
    field.fail(field.has("interval") ? "interval" : "stations",
               formatted("the field output gives %ld rows (%ld stations at %ld times to t_end = %g s; about %.3g GB of "
                         "CSV), more than output.max_rows = %ld leaves beside the trace's %ld rows; raise "
                         "output.field.interval, use fewer stations, or raise output.max_rows if the disk holds it",
                         s.field_rows, stations_count, (rows - 1) / f.stride + 1, sim.t_end,
                         double(s.field_rows) * 120e-9, s.max_rows, rows));
  if (field.has("file")) {
    f.file = field.text("file", "");
    if (f.file.empty()) field.fail("file", "is empty; name the field file");
    f.file_location = field.reader().location(field.node("file"), field.path("file"));
  } else {
    f.file_location = "the default field name (<trace stem>_field.csv)";
  }
}

/// output: the row interval and cap, the trace file (default: the config's stem), the field.
void read_output(const Section& top, const std::string& path, Scenario& s)
{
  auto& sim = s.simulation;
  const Section output = top.section("output", {"interval", "file", "max_rows", "field"});
  sim.output_interval = output.real("interval", 1e-3, positive, "> 0");
  if (sim.output_interval > sim.t_end) output.fail("interval", "must not exceed solver.t_end");
  s.max_rows = output.integer("max_rows", s.max_rows, 1, 1000000000000L);
  const long rows = output_rows(sim.t_end, sim.output_interval);
  if (rows > s.max_rows)
    output.fail("interval",
                formatted("gives %ld rows to t_end = %g s (about %.3g GB of CSV), more than output.max_rows = %ld",
                          rows, sim.t_end, double(rows) * 400e-9, s.max_rows) +
                    "; raise output.interval, or output.max_rows if the disk holds it");
  s.output_file = output.text("file", std::filesystem::path(path).stem().string() + ".csv");
  s.output_file_given = output.has("file");
  if (s.output_file_given) {
    if (s.output_file.empty()) output.fail("file", "is empty; name the trace file");
    s.output_location = top.reader().location(output.node("file"), output.path("file"));
  } else {
    s.output_location = "the default trace name (<config stem>.csv)";
  }
  if (output.has("field")) read_field(output, rows, s);
}

/// Every jump of the input is a restart of the integrator; IDA cannot take steps much shorter
/// than 1e-10 of t (measured: an interval of 1e-11 s at t = 0.5 s fails). Jumps within
/// rounding of each other (time_tolerance) are one; others must lie resolvably far apart.
/// One pulse's item in the config (in the order of SimulationOptions' pulses), for messages.
struct PulseItem {
  YAML::Node node;
  std::string path;  ///< e.g. "disturbance.pulses[1]"
  std::vector<std::string> keys;
};

void check_jumps_resolvable(const Section& dist, const std::vector<PulseItem>& items, const SimulationOptions& sim)
{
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
    const Section p(dist.reader(), items[which].node, items[which].path, items[which].keys);
    p.fail(sim.disturbance.pulses[which].end == b ? "end" : "start",
           formatted("the input jumps at t = %.17g s and %.17g s, only %.3g s apart: the integrator cannot resolve "
                     "intervals shorter than %.3g s (1e-6 of output.interval, or 1e-8 of t) between jumps, "
                     "solver.t_end and 0; make the times equal or move them apart",
                     a, b, gap, resolvable(b)));
  }
}

/// One pulse {start, end, <value_key>} of a list, found at `location`, on `actuator` (empty:
/// the item's own `actuator` key).
control::Pulse read_pulse(const Section& p, const std::string& location, const std::string& actuator,
                          const char* value_key, Scenario& s)
{
  const Reader& reader = p.reader();
  const auto& sim = s.simulation;
  control::Pulse pulse;
  pulse.actuator = actuator.empty() ? p.text("actuator", "") : actuator;
  if (pulse.actuator.empty()) p.fail("actuator", "required key is missing (the actuator the pulse drives)");
  pulse.location = location;
  pulse.start = p.real("start", std::nullopt, non_negative, ">= 0");
  pulse.end = p.real("end", std::nullopt);
  pulse.value = p.real(value_key, std::nullopt, drive, drive_range);
  if (!(pulse.end > pulse.start)) p.fail("end", "must be greater than start");
  if (pulse.start >= sim.t_end - time_tolerance(sim.t_end, sim.output_interval))
    s.notes.push_back(reader.location(p.node("start"), p.path("start")) + ": " +
                      formatted("starts at t = %g s, at or after solver.t_end = %g s: it does not act in this run",
                                pulse.start, sim.t_end));
  return pulse;
}

/// disturbance.torque_pulses (pulses on hub_torque, each {start, end, torque}) and
/// disturbance.pulses (each {actuator, start, end, value}, on any actuator the model declares).
void read_disturbance(const Section& top, Scenario& s)
{
  auto& sim = s.simulation;
  const Reader& reader = top.reader();
  const Section dist = top.section("disturbance", {"torque_pulses", "pulses"});
  std::vector<PulseItem> items;
  for (const char* key : {"torque_pulses", "pulses"}) {
    if (!dist.has(key)) continue;
    const bool torque = std::string(key) == "torque_pulses";
    const std::vector<std::string> keys = torque ? std::vector<std::string>{"start", "end", "torque"}
                                                 : std::vector<std::string>{"actuator", "start", "end", "value"};
    const YAML::Node list = dist.node(key);
    if (torque) s.pulses_location = reader.location(list, dist.path(key));
    if (!list.IsSequence())
      dist.fail(key, torque ? "expected a list of {start, end, torque}"
                            : "expected a list of {actuator, start, end, value}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = dist.path(key) + "[" + std::to_string(i) + "]";
      const Section p(reader, list[i], item, keys);
      if (!list[i].IsMap())
        p.fail("", torque ? "expected {start, end, torque}" : "expected {actuator, start, end, value}");
      sim.disturbance.pulses.push_back(
          read_pulse(p, reader.location(list[i], item), torque ? "hub_torque" : "", torque ? "torque" : "value", s));
      if (torque) ++s.torque_pulses;
      items.push_back({list[i], item, keys});
    }
  }
  if (!items.empty()) check_jumps_resolvable(dist, items, sim);
}

/// What the model will build, before anything is assembled: a disturbance needs its actuator,
/// and the build must fit in memory (a run's own size is checked by the verbs that run it);
/// a long one is announced.
void check_model_size(const ModelParser& parser, const Reader& reader, const YAML::Node& root, Scenario& s)
{
  if (!parser.size) return;
  s.size = parser.size(*s.spec);
  const auto& pulses = s.simulation.disturbance.pulses;
  const auto has = [](const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  std::string declared;
  for (const auto& a : s.size->actuators) declared += (declared.empty() ? "" : ", ") + a;
  for (std::size_t i = std::size_t(s.torque_pulses); i < pulses.size(); ++i) {  // disturbance.pulses
    const control::Pulse& p = pulses[i];
    if (!has(s.size->actuators, p.actuator))
      throw ConfigError(p.location + ".actuator: this model has no actuator '" + printable(p.actuator) + "'" +
                        (declared.empty() ? std::string(" (it has none)") : " (its actuators: " + declared + ")"));
    if (has(s.size->held, p.actuator))
      throw ConfigError(p.location + ".actuator: " + p.actuator +
                        " is held by its drive (locked or prescribed): a pulse would change only the drive's "
                        "reaction, not the arm's motion; make it actuated or remove the pulse");
  }
  if (s.torque_pulses > 0 && !has(s.size->actuators, "hub_torque")) {
    throw ConfigError(s.pulses_location + ": torque pulses act on the motor (hub_torque), and this arm has no motor" +
                      (declared.empty() ? std::string() : " (its actuators: " + declared + ")") +
                      ": add a motor section or remove the pulses");
  }
  // On a motor its drive holds, a pulse would move nothing but the drive's reaction.
  if (s.torque_pulses > 0 && has(s.size->held, "hub_torque"))
    throw ConfigError(s.pulses_location +
                      ": torque pulses act on the motor (hub_torque), and this arm's motor is "
                      "held by its drive (locked or prescribed): they would change only its reaction "
                      "(hub_torque_reaction), not the arm's motion; make the motor actuated or remove the pulses");
  models::ModelSize fe_only = *s.size;
  fe_only.modes = 0;
  // Blame the key that makes the build large: the modes where the basis dominates.
  const bool basis_dominates = s.size->modes > 0 &&
                               estimate_build(*s.size).memory_bytes > 2.0 * estimate_build(fe_only).memory_bytes;
  const std::string where = location_at(reader, root, "discretization", basis_dominates ? "modes" : "elements");
  s.build = check_build(*s.size, where);
  if (s.build.seconds > announced_seconds)
    s.notes.push_back(
        where + ": building the model (" + std::to_string(s.size->fe_coordinates) + " FE coordinates" +
        (s.size->modes > 0 ? ", the " + std::to_string(s.size->modes) + " lowest modes of its interior" : "") +
        ") is expected to take " + format_duration(s.build.seconds));
}

Scenario parse(const std::string& content, const std::string& path, const std::vector<std::string>& overrides,
               const ModelTable& models)
{
  const std::string file = printable(path);
  if (models.empty()) throw ConfigError(file + ": no model parsers are registered");
  check_text(file, content);
  YAML::Node root = read_tree(file, content, !overrides.empty());
  const Reader reader(file, apply_overrides(root, overrides));

  // The model decides which other top-level sections exist, so it is read first (an unknown
  // or malformed name is reported by choice(), before the key check of `top`).
  const std::string default_model = models.count("morita2002") ? "morita2002" : models.begin()->first;
  std::vector<std::string> names, present;
  for (const auto& entry : models) names.push_back(entry.first);
  for (const auto& kv : root) present.push_back(kv.first.as<std::string>());
  Scenario s;
  s.source = path;
  s.text = content;
  s.model = Section(reader, root, "", present).choice("model", default_model, names);
  const ModelParser& parser = models.at(s.model);
  std::vector<std::string> keys{"model"};
  keys.insert(keys.end(), parser.sections.begin(), parser.sections.end());
  for (const char* common : {"disturbance", "initial", "solver", "output", "actuators"}) keys.push_back(common);
  const Section top(reader, root, "", keys);

  read_model(parser, top, root, s);
  read_solver(top, s);
  read_output(top, path, s);
  read_contact(top, s);
  read_initial(top, s);
  read_disturbance(top, s);
  read_sampling(top, s);
  read_sensors(top, s);
  read_actuators(top, s);
  check_model_size(parser, reader, root, s);
  return s;
}

}  // namespace

}  // namespace flexarm::config
