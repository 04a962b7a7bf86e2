#pragma once
/// @file Strict YAML loading of a Scenario, with --set overrides.
#include <string>
#include <vector>

#include "flexarm/config/scenario.hpp"

namespace flexarm::config {

/// Reads `path` and applies `overrides` ("dotted.key=value", YAML scalar syntax), then
/// checks every key: unknown keys, wrong types, missing required keys and values outside
/// their physical range throw ConfigError naming file:line:column and the dotted key.
[[nodiscard]] Scenario load_scenario(const std::string& path,
                                     const std::vector<std::string>& overrides = {});

/// The same from the text of a config; `source` names it in messages (and its stem is the
/// default trace name). Never throws anything but ConfigError for bad input.
[[nodiscard]] Scenario parse_scenario(const std::string& text, const std::string& source,
                                      const std::vector<std::string>& overrides = {});

}  // namespace flexarm::config
