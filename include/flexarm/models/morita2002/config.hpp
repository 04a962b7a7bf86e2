#pragma once
/// @file The `model: morita2002` config sections (docs/config.md); part of flexarm::config.
#include "flexarm/config/load_scenario.hpp"

namespace flexarm::models::morita2002 {

/// arm, motor, tip_body, contact, controller, sensors, discretization → a Morita2002 spec.
[[nodiscard]] config::ModelParser config_parser();

}  // namespace flexarm::models::morita2002
