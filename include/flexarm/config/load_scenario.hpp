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

}  // namespace flexarm::config
