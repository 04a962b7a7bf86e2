#include "sweep_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/stat.h>

#include <yaml-cpp/yaml.h>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/config/section.hpp"
#include "flexarm/error.hpp"
#include "flexarm/version.hpp"

namespace flexsim::sweep {

const std::vector<std::string> known_metrics{
    "final_contact_force",          "force_error", "overshoot", "settling_time", "peak_torque", "spectral_abscissa",
    "largest_stable_sample_period", "exit"};

bool Sweep::wants(const std::string& metric) const
{
  return std::find(metrics.begin(), metrics.end(), metric) != metrics.end();
}

std::string shortest(double v)
{
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

namespace {

using flexarm::ConfigError;
using flexarm::printable;
using flexarm::config::Reader;
using flexarm::config::Section;

/// A value as the YAML text of an override: a scalar as written, a list or map in flow style.
std::string yaml_text(const YAML::Node& n)
{
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string read_text(const std::string& path)
{
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw ConfigError(printable(path) + ": not a readable sweep file (it must be a regular file)");
  if (st.st_size > 16 * 1024 * 1024) throw ConfigError(printable(path) + ": a sweep file of more than 16 MB");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) throw ConfigError(printable(path) + ": cannot read it");
  return s.str();
}

/// 64-bit FNV-1a, as 16 hex digits.
std::string hash_of(const std::vector<std::string>& parts)
{
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const auto& p : parts) {
    for (const unsigned char c : p) h = (h ^ c) * 0x100000001b3ULL;
    h = (h ^ 0xffU) * 0x100000001b3ULL;  // a separator no text contains
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

/// splitmix64: a task's noise seed from the sweep's and the task's id.
std::uint64_t mixed(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// [0, 1) from 53 bits of the generator (its sequence is fixed by the standard; this
/// transform is ours, unlike std::uniform_real_distribution's).
double unit(std::mt19937_64& bits) { return double(bits() >> 11) * 0x1.0p-53; }

struct Distribution {
  std::string kind;  ///< uniform | normal | loguniform
  double a = 0.0, b = 0.0;
  /// The value at u in [0, 1) (uniform, loguniform), or the standard normal z (normal).
  [[nodiscard]] double at(double u) const
  {
    if (kind == "uniform") return a + (b - a) * u;
    if (kind == "loguniform") return std::exp(std::log(a) + (std::log(b) - std::log(a)) * u);
    return a + b * u;
  }
};

/// One key's values: a list as written, or a range {from, to, count, scale: linear|log} (both
/// ends exact).
std::vector<std::string> key_values(const Reader& reader, const YAML::Node& v, const std::string& where)
{
  std::vector<std::string> list;
  if (v.IsSequence()) {
    if (v.size() == 0) reader.fail(v, where, "an empty list of values");
    for (const auto& item : v) {
      if (item.IsNull()) reader.fail(item, where, "a null value (it would silently mean the default)");
      list.push_back(yaml_text(item));
    }
  } else if (v.IsMap()) {
    const Section range(reader, v, where, {"from", "to", "count", "scale"});
    const std::string scale = range.choice("scale", "linear", {"linear", "log"});
    const double from = range.real("from", std::nullopt), to = range.real("to", std::nullopt);
    const long count = range.integer("count", 0, 2, 1000000);
    if (scale == "log" && !(from > 0.0 && to > 0.0)) range.fail("from", "a log scale needs from and to > 0");
    for (long i = 0; i < count; ++i) {
      const double f = double(i) / double(count - 1);
      const double x = i == count - 1 ? to : scale == "log" ? from * std::pow(to / from, f) : from + (to - from) * f;
      list.push_back(shortest(x));
    }
  } else {
    reader.fail(v, where, "a list of values, or {from, to, count, scale: linear|log}");
  }
  return list;
}

/// An axis of the grid: the keys that step together on it (one, or a zip's), each key's values.
struct Axis {
  std::vector<std::vector<std::string>> values;
  [[nodiscard]] std::size_t size() const { return values.front().size(); }
};

/// `section` (grid or zip): a mapping of dotted keys to their values; a grid's keys are an axis
/// each, a zip's keys one axis, whose lists must be equally long.
std::vector<Axis> axes_of(const Reader& reader, const YAML::Node& node, const std::string& section,
                          std::vector<std::string>& keys)
{
  if (!node.IsMap() || node.size() == 0) reader.fail(node, section, "a mapping of dotted keys to their values");
  std::vector<Axis> axes;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>(), where = section + "." + key;
    std::vector<std::string> values = key_values(reader, entry.second, where);
    if (section == "zip" && !axes.empty() && values.size() != axes.front().size())
      reader.fail(entry.second, where,
                  "has " + std::to_string(values.size()) + " values and " + keys.front() + " " +
                      std::to_string(axes.front().size()) +
                      ": a zip's keys step together, so their lists are equally long");
    keys.push_back(key);
    if (section == "zip" && !axes.empty()) axes.front().values.push_back(std::move(values));
    else axes.push_back(Axis{{std::move(values)}});
  }
  return axes;
}

/// The random draws, one row of values per sample.
std::vector<std::vector<std::string>> random_values(const Reader& reader, const Section& random,
                                                    std::vector<std::string>& keys)
{
  const long samples = random.integer("samples", 0, 1, 10000000);
  const auto seed = std::uint64_t(random.integer("seed", 1, 0, std::numeric_limits<long>::max()));
  const bool latin = random.boolean("latin_hypercube", false);
  const YAML::Node list = random.node("keys");
  if (!list.IsMap() || list.size() == 0)
    random.fail("keys", "a mapping of dotted keys to {uniform: [a, b]}, {normal: [mean, sd]} or {loguniform: [a, b]}");
  std::vector<Distribution> dists;
  for (const auto& entry : list) {
    const std::string key = entry.first.as<std::string>(), where = "random.keys." + key;
    const YAML::Node& d = entry.second;
    if (!d.IsMap() || d.size() != 1)
      reader.fail(d, where, "one of {uniform: [a, b]}, {normal: [mean, sd]}, {loguniform: [a, b]}");
    Distribution dist;
    dist.kind = d.begin()->first.as<std::string>();
    const YAML::Node p = d.begin()->second;  // a copy: the iterator is a temporary
    if (dist.kind != "uniform" && dist.kind != "normal" && dist.kind != "loguniform")
      reader.fail(d, where, "'" + printable(dist.kind) + "' is not uniform, normal or loguniform");
    double ab[2] = {0.0, 0.0};
    if (!p.IsSequence() || p.size() != 2) reader.fail(p, where + "." + dist.kind, "two numbers");
    for (int i = 0; i < 2; ++i) {
      try {
        ab[i] = p[std::size_t(i)].as<double>();
      } catch (const YAML::Exception&) {
        reader.fail(p, where + "." + dist.kind, "two numbers");
      }
      if (!std::isfinite(ab[i])) reader.fail(p, where + "." + dist.kind, "finite numbers");
    }
    dist.a = ab[0];
    dist.b = ab[1];
    if (dist.kind == "normal" && !(dist.b > 0.0)) reader.fail(p, where + ".normal", "the sd must be > 0");
    if (dist.kind != "normal" && !(dist.b > dist.a)) reader.fail(p, where + "." + dist.kind, "needs a < b");
    if (dist.kind == "loguniform" && !(dist.a > 0.0)) reader.fail(p, where + ".loguniform", "needs a > 0");
    if (dist.kind == "normal" && latin)
      reader.fail(d, where,
                  "latin_hypercube stratifies uniform and loguniform keys; a normal key has no stratified "
                  "draw here");
    keys.push_back(key);
    dists.push_back(dist);
  }
  std::mt19937_64 bits(seed);
  std::vector<std::vector<std::string>> rows(std::size_t(samples), std::vector<std::string>(dists.size()));
  if (latin) {  // per key, a permutation of the strata (Fisher–Yates), a uniform draw in each
    for (std::size_t j = 0; j < dists.size(); ++j) {
      std::vector<long> stratum(static_cast<std::size_t>(samples));
      for (long k = 0; k < samples; ++k) stratum[std::size_t(k)] = k;
      for (long k = samples - 1; k > 0; --k)
        std::swap(stratum[std::size_t(k)], stratum[std::size_t(std::min<long>(k, long(unit(bits) * double(k + 1))))]);
      for (long k = 0; k < samples; ++k)
        rows[std::size_t(k)][j] =
            shortest(dists[j].at((double(stratum[std::size_t(k)]) + unit(bits)) / double(samples)));
    }
    return rows;
  }
  for (auto& row : rows)
    for (std::size_t j = 0; j < dists.size(); ++j) {
      if (dists[j].kind == "normal") {  // Box–Muller on (0, 1]
        const double u1 = 1.0 - unit(bits), u2 = unit(bits);
        row[j] = shortest(dists[j].at(std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2)));
      } else {
        row[j] = shortest(dists[j].at(unit(bits)));
      }
    }
  return rows;
}

}  // namespace

Sweep read_sweep(const std::string& path)
{
  Sweep sw;
  sw.path = path;
  sw.text = read_text(path);
  YAML::Node root;
  try {
    root = YAML::Load(sw.text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(printable(path) + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(printable(path) + ": a sweep file is a mapping (base, grid or random, ...)");
  const Reader reader(path, {});
  const Section top(reader, root, "", {"base", "set", "grid", "zip", "random", "metrics", "sample_periods", "seed"});
  const std::string base = top.text("base", "");
  if (base.empty()) top.fail("base", "the config the sweep varies is required (a path, from the sweep file's folder)");
  sw.base = base.front() == '/' ? base : (std::filesystem::path(path).parent_path() / base).lexically_normal().string();
  std::vector<std::string> fixed;
  if (top.has("set")) {
    const YAML::Node set = top.node("set");
    if (!set.IsMap()) reader.fail(set, "set", "a mapping of dotted keys to values");
    for (const auto& entry : set) fixed.push_back(entry.first.as<std::string>() + "=" + yaml_text(entry.second));
  }
  if (top.has("metrics")) {
    const YAML::Node m = top.node("metrics");
    if (!m.IsSequence() || m.size() == 0) reader.fail(m, "metrics", "a list of metric names");
    std::vector<std::string> asked;
    for (const auto& item : m) {
      const std::string name = item.as<std::string>();
      if (std::find(known_metrics.begin(), known_metrics.end(), name) == known_metrics.end()) {
        std::string all;
        for (const auto& k : known_metrics) all += (all.empty() ? "" : ", ") + k;
        reader.fail(item, "metrics", "'" + printable(name) + "' is not a metric (" + all + ")");
      }
      asked.push_back(name);
    }
    for (const auto& k : known_metrics)
      if (std::find(asked.begin(), asked.end(), k) != asked.end()) sw.metrics.push_back(k);
  } else {
    sw.metrics = {"final_contact_force", "force_error", "overshoot", "settling_time", "peak_torque", "exit"};
  }
  if (!sw.wants("exit")) sw.metrics.push_back("exit");  // a failed task is a row, always
  sw.sample_periods = top.text("sample_periods", "1e-5:1e-1:41");
  const auto seed = std::uint64_t(top.integer("seed", 1, 0, std::numeric_limits<long>::max()));
  const bool gridded = top.has("grid") || top.has("zip");
  if (gridded == top.has("random"))
    top.fail(top.has("random") ? "random" : "grid", "a sweep has either a grid (and zip) or random draws");
  std::vector<std::vector<std::string>> rows;
  if (gridded) {
    sw.kind = "grid";
    std::vector<Axis> axes;  // the zip's first (outermost), then the grid's
    if (top.has("zip")) axes = axes_of(reader, top.node("zip"), "zip", sw.keys);
    if (top.has("grid"))
      for (Axis& a : axes_of(reader, top.node("grid"), "grid", sw.keys)) axes.push_back(std::move(a));
    double count = 1.0;
    for (const auto& a : axes) count *= double(a.size());
    if (count > 1e7) top.fail("grid", "the grid has " + flexarm::formatted("%.3g", count) + " tasks (at most 1e7)");
    std::vector<std::size_t> at(axes.size(), 0);
    for (long k = 0; k < long(count); ++k) {  // nested loops, the last key innermost
      std::vector<std::string> row;
      for (std::size_t j = 0; j < axes.size(); ++j)
        for (const auto& key_values : axes[j].values) row.push_back(key_values[at[j]]);
      rows.push_back(std::move(row));
      for (std::size_t j = axes.size(); j-- > 0;) {
        if (++at[j] < axes[j].size()) break;
        at[j] = 0;
      }
    }
  } else {
    sw.kind = "random";
    rows = random_values(reader, top.section("random", {"samples", "seed", "latin_hypercube", "keys"}), sw.keys);
  }
  for (const auto& k : sw.keys)
    for (const auto& f : fixed)
      if (f.compare(0, k.size() + 1, k + "=") == 0)
        top.fail("set", "sets " + k + ", which the sweep varies; give it in one place");
  // The base under the fixed overrides: its errors are the sweep's; its noisy sensors get a
  // seed per task.
  const flexarm::config::Scenario base_scenario = flexarm::config::load_scenario(sw.base, fixed);
  bool noisy = false;
  for (const auto& c : base_scenario.simulation.sensors.channels) noisy = noisy || c.noise_sd > 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Task t;
    t.id = long(i) + 1;
    t.values = rows[i];
    t.seed = noisy ? mixed(seed + std::uint64_t(t.id)) >> 2 : 0;  // within sensors.seed's range, [0, 2^62]
    t.sets = fixed;
    for (std::size_t j = 0; j < sw.keys.size(); ++j) t.sets.push_back(sw.keys[j] + "=" + t.values[j]);
    if (noisy) t.sets.push_back("sensors.seed=" + std::to_string(t.seed));
    std::vector<std::string> parts{FLEXARM_VERSION_STRING, base_scenario.text, sw.sample_periods};
    for (const auto& m : sw.metrics) parts.push_back(m);
    parts.insert(parts.end(), t.sets.begin(), t.sets.end());
    t.hash = hash_of(parts);
    sw.tasks.push_back(std::move(t));
  }
  return sw;
}

}  // namespace flexsim::sweep
