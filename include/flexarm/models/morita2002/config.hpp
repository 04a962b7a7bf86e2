#pragma once
/// @file The `model: morita2002` config sections (docs/config.md); part of flexarm::config.
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/models/morita2002/pds_controller.hpp"

namespace flexarm::models::morita2002 {

/// arm, motor, tip_body, contact, controller, sensors, discretization → a Morita2002 spec.
[[nodiscard]] config::ModelParser config_parser();

/// K_p, K_d and (pds) K_s from `controller`; refuses gains outside the Lyapunov proof's
/// conditions (K_p, K_d > 0, K_s > −1) unless allow_unproven_gains: true.
[[nodiscard]] PdsGains read_pds_gains(const config::Section& ctl, bool pd);

}  // namespace flexarm::models::morita2002
