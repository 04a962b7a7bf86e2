#pragma once
/// @file Strict YAML loading of a Scenario, with --set overrides; the table of model parsers.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flexarm/config/scenario.hpp"
#include "flexarm/config/section.hpp"

namespace flexarm::config {

/// How a model reads its part of a config: the top-level sections it owns (besides the
/// common `model`, `disturbance`, `initial`, `solver`, `output`), and the parser, which reads
/// them from the top-level section and throws ConfigError (via Section) for bad input.
/// Optional: the size of what a parsed spec will build, for the estimates that refuse a
/// build or a run too large before anything is assembled (empty: the model is measured once
/// built).
struct ModelParser {
  std::vector<std::string> sections;
  std::function<std::shared_ptr<const models::ModelSpec>(const Section& top)> parse;
  std::function<models::ModelSize(const models::ModelSpec& spec)> size = nullptr;
};

/// model name → parser. builtin_models() holds every model shipped with flexarm; add your
/// own by copying it and inserting an entry.
using ModelTable = std::map<std::string, ModelParser>;
[[nodiscard]] const ModelTable& builtin_models();

/// Reads `path` and applies `overrides` ("dotted.key=value", YAML scalar syntax), then
/// checks every key: unknown keys, empty or null values, wrong types, missing required keys,
/// values outside their range (docs/config.md) and quantities derived from several keys that
/// leave it throw ConfigError naming file:line:column and the dotted key. A model whose build
/// would need more memory than the process may use (estimated from its size) is refused too.
[[nodiscard]] Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {},
                                     const ModelTable& models = builtin_models());

/// The same from the text of a config; `source` names it in messages (and its stem is the
/// default trace name). Never throws anything but ConfigError for bad input.
[[nodiscard]] Scenario parse_scenario(const std::string& text, const std::string& source,
                                      const std::vector<std::string>& overrides = {},
                                      const ModelTable& models = builtin_models());

}  // namespace flexarm::config
