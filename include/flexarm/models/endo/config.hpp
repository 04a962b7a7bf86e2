#pragma once
/// @file The `model: endo` config sections (docs/config.md); part of flexarm::config.
#include "flexarm/config/load_scenario.hpp"

namespace flexarm::models::endo {

/// arm, slider, motor, tip_body, contact, controller, sensors, discretization, damping → an Endo spec.
[[nodiscard]] config::ModelParser config_parser();

}  // namespace flexarm::models::endo
