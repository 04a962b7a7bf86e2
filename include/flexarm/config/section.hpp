#pragma once
/// @file Strict reading of YAML config sections: the tools a model's config parser uses.
/// Part of flexarm::config (links yaml-cpp); the core library never sees YAML.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace flexarm::config {

/// Where messages point: the config file, or the --set override that supplied a key.
class Reader {
 public:
  /// `overridden`: dotted path → the --set key that supplied it (its own key, and the first
  /// section on its way that the file did not have: a typo there is the --set's).
  Reader(std::string file, std::map<std::string, std::string> overridden);

  /// Throws ConfigError "file:line:column: dotted.key: what", or "--set key: what" for a key
  /// an override supplied (or one inside a value it supplied: "--set key: inner.key: what").
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const;
  /// "file:line:column: dotted.key", or "--set key", for messages.
  [[nodiscard]] std::string location(const YAML::Node& node, const std::string& key) const;
  /// The config file (as given), for paths relative to it.
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  /// The override that supplied `key` (itself or a section above it); empty if none.
  [[nodiscard]] std::string override_of(const std::string& key) const;
  std::string file_;
  std::map<std::string, std::string> overridden_;
};

/// A mapping whose keys are checked against a fixed list when it is constructed: an unknown
/// key throws ConfigError with a "did you mean" hint. Accessors read one typed value each,
/// with its default, and throw ConfigError naming the key for a wrong type or range.
class Section {
 public:
  Section(const Reader& reader, YAML::Node node, std::string path, std::vector<std::string> keys);

  /// An absent section reads as empty (a fresh null node): its keys take their defaults.
  static YAML::Node present(const YAML::Node& n);

  [[nodiscard]] bool has(const std::string& key) const;
  /// The value at `key` (a const lookup: never inserts into the tree).
  [[nodiscard]] YAML::Node node(const std::string& key) const;
  [[nodiscard]] std::string path(const std::string& key) const;
  [[nodiscard]] Section section(const std::string& key, std::vector<std::string> keys) const;
  /// section(key, keys), which must be given: ConfigError "required section is missing" (and
  /// `why`, in parentheses) otherwise.
  [[nodiscard]] Section required(const std::string& key, std::vector<std::string> keys,
                                 const std::string& why = {}) const;
  [[nodiscard]] const Reader& reader() const { return reader_; }

  /// A finite real; `ok` (if given) must accept it, `range` says what it allows.
  [[nodiscard]] double real(const std::string& key, std::optional<double> fallback,
                            const std::function<bool(double)>& ok = nullptr, const char* range = "") const;
  [[nodiscard]] long integer(const std::string& key, long fallback, long min, long max) const;
  [[nodiscard]] bool boolean(const std::string& key, bool fallback) const;
  [[nodiscard]] std::string choice(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& allowed) const;
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const;
  /// A quantity the model derives from keys (`formula` names them, e.g. "EI =
  /// arm.youngs_modulus x arm.second_moment_of_area"), checked as if it had been given
  /// directly: finite, and not underflowed to 0 or below the normal range where its factors
  /// are not 0. Throws ConfigError at `key`; returns `value`.
  double derived(const std::string& key, double value, const std::string& formula) const;
  /// The product of the finite reals > 0 at `factors` (all required), checked by derived()
  /// at the last one: e.g. EI from arm.youngs_modulus and arm.second_moment_of_area.
  [[nodiscard]] double product(const std::vector<std::string>& factors, const std::string& quantity) const;
  /// Throws ConfigError at `key` (or at the section when the key is absent).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> keys_;
};

/// Range checks for Section::real.
inline bool positive(double v) { return v > 0.0; }
inline bool non_negative(double v) { return v >= 0.0; }

/// The largest magnitude of what drives an arm, in SI units: a desired force or position, a
/// torque pulse, a prescribed motion's value, rate and acceleration. The response is linear in
/// them and its energies quadratic: they overflow from about 1e150 (measured), and the linear
/// model has left its range long before this bound.
inline constexpr double max_drive = 1e12;
inline bool drive(double v) { return v >= -max_drive && v <= max_drive; }
inline constexpr const char* drive_range = "within +-1e12 (SI; a larger load makes the run's energies overflow)";

}  // namespace flexarm::config
