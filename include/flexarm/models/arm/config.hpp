#pragma once
/// @file The `model: arm` config sections (docs/config.md); part of flexarm::config.
#include "flexarm/config/load_scenario.hpp"

namespace flexarm::models::arm {

/// arm, slider, motor, tip_body, contact, controller, sensors, discretization, damping → an
/// ArmModel spec.
[[nodiscard]] config::ModelParser config_parser();

}  // namespace flexarm::models::arm
