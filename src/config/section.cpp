#include "flexarm/config/section.hpp"

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <utility>

#include "flexarm/error.hpp"

namespace flexarm::config {

namespace {

/// Edits (insertions, deletions, substitutions, and swaps of two neighbours: "feild" is one
/// from "field") that turn a into b.
std::size_t edit_distance(const std::string& a, const std::string& b)
{
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string join(const std::string& prefix, const std::string& key)
{
  if (key.empty()) return prefix;
  return prefix.empty() ? key : prefix + "." + key;
}

}  // namespace

Reader::Reader(std::string file, std::map<std::string, std::string> overridden)
    : file_(std::move(file)), overridden_(std::move(overridden))
{
}

std::string Reader::override_of(const std::string& key) const
{
  for (std::string k = key;;) {
    if (const auto it = overridden_.find(k); it != overridden_.end()) return it->second;
    const auto cut = k.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) return {};
    k.resize(cut);
  }
}

std::string Reader::location(const YAML::Node& node, const std::string& key) const
{
  const std::string shown = printable(key.empty() ? "(top level)" : key);
  const std::string by = override_of(key);
  if (!by.empty()) return "--set " + printable(by) + (by == key ? "" : ": " + shown);
  std::ostringstream os;
  os << file_;
  if (node.IsDefined() && node.Mark().line >= 0) os << ':' << node.Mark().line + 1 << ':' << node.Mark().column + 1;
  os << ": " << shown;
  return os.str();
}

void Reader::fail(const YAML::Node& node, const std::string& key, const std::string& what) const
{
  throw ConfigError(location(node, key) + ": " + what);
}

Section::Section(const Reader& reader, YAML::Node node, std::string path, std::vector<std::string> keys)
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
    if (!hint.empty()) {
      what += " (did you mean '" + hint + "'?)";
    } else {
      what += "; allowed:";
      for (const auto& k : keys_) what += " " + k;
    }
    reader_.fail(kv.first, join(path_, key), what);
  }
}

// yaml-cpp nodes for missing keys are "invalid" and throw on most calls.
YAML::Node Section::present(const YAML::Node& n) { return n.IsDefined() && !n.IsNull() ? n : YAML::Node(); }

bool Section::has(const std::string& key) const
{
  const YAML::Node n = node(key);
  return n.IsDefined() && !n.IsNull();
}

YAML::Node Section::node(const std::string& key) const
{
  const YAML::Node& map = node_;
  return map.IsMap() ? map[key] : YAML::Node(YAML::NodeType::Undefined);
}

std::string Section::path(const std::string& key) const { return join(path_, key); }

Section Section::section(const std::string& key, std::vector<std::string> keys) const
{
  return Section(reader_, node(key), path(key), std::move(keys));
}

Section Section::required(const std::string& key, std::vector<std::string> keys, const std::string& why) const
{
  if (!has(key)) fail(key, "required section is missing" + (why.empty() ? std::string() : " (" + why + ")"));
  return section(key, std::move(keys));
}

double Section::real(const std::string& key, std::optional<double> fallback, const std::function<bool(double)>& ok,
                     const char* range) const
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
    reader_.fail(n, path(key), "expected a number, got '" + printable(n.Scalar()) + "'");
  }
  if (!std::isfinite(v)) reader_.fail(n, path(key), "must be finite, got '" + printable(n.Scalar()) + "'");
  if (ok && !ok(v)) reader_.fail(n, path(key), std::string("must be ") + range + ", got " + printable(n.Scalar()));
  return v;
}

long Section::integer(const std::string& key, long fallback, long min, long max) const
{
  if (!has(key)) return fallback;
  const YAML::Node n = node(key);
  if (!n.IsScalar()) reader_.fail(n, path(key), "expected an integer, got a collection");
  // Decimal digits only: yaml-cpp (like YAML 1.1) would read 020 as octal 16 and 0x10 as 16.
  const std::string text = n.Scalar();
  const std::size_t sign = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  const bool digits = text.size() > sign &&
                      std::all_of(text.begin() + long(sign), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) reader_.fail(n, path(key), "expected an integer, got '" + printable(text) + "'");
  const std::size_t first = text.find_first_not_of('0', sign);
  if (text.size() - sign > 1 && text[sign] == '0') {
    const std::string plain = text.substr(0, sign) + (first == std::string::npos ? "0" : text.substr(first));
    reader_.fail(n, path(key),
                 "'" + text +
                     "': integers are decimal and a leading zero is not allowed (YAML 1.1 "
                     "reads it as octal): write " +
                     plain);
  }
  errno = 0;
  const long v = std::strtol(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v < min || v > max)
    reader_.fail(n, path(key),
                 "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + printable(text));
  return v;
}

bool Section::boolean(const std::string& key, bool fallback) const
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

std::string Section::choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& allowed) const
{
  if (!has(key)) return fallback;
  const YAML::Node n = node(key);
  if (!n.IsScalar()) reader_.fail(n, path(key), "expected a string");
  const std::string v = n.Scalar();
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string what = "unknown value '" + printable(v) + "'; allowed:";
    for (const auto& a : allowed) what += " " + a;
    reader_.fail(n, path(key), what);
  }
  return v;
}

std::string Section::text(const std::string& key, const std::string& fallback) const
{
  if (!has(key)) return fallback;
  const YAML::Node n = node(key);
  if (!n.IsScalar()) reader_.fail(n, path(key), "expected a string");
  return n.Scalar();
}

double Section::derived(const std::string& key, double value, const std::string& formula) const
{
  char shown[64];
  std::snprintf(shown, sizeof shown, "%.6g", value);
  if (!std::isfinite(value))
    fail(key, formula + " = " + shown + " overflows: it must be finite, as if it were given directly");
  if (std::abs(value) < DBL_MIN)
    fail(key, formula + " = " + shown + " underflows" + (value == 0.0 ? " to 0" : " (below 2.2e-308)") +
                  ": it must be a normal number, as if it were given directly");
  return value;
}

double Section::product(const std::vector<std::string>& factors, const std::string& quantity) const
{
  double value = 1.0;
  std::string formula = quantity + " =";
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (!has(factors[i])) fail(factors[i], "required key is missing (a factor of " + quantity + ")");
    value *= real(factors[i], std::nullopt, positive, "> 0");
    formula += (i == 0 ? " " : " x ") + path(factors[i]);
  }
  return derived(factors.back(), value, formula);
}

void Section::fail(const std::string& key, const std::string& what) const
{
  reader_.fail(has(key) ? node(key) : node_, path(key), what);
}

}  // namespace flexarm::config
