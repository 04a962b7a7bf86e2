#pragma once
/// @file The `model: endo` config sections (docs/config.md); part of flexarm::config.
#include <string>
#include <vector>

#include "flexarm/config/load_scenario.hpp"
#include "flexarm/models/endo/boundary_controller.hpp"

namespace flexarm::models::endo {

/// arm, slider, motor, tip_body, contact, controller, sensors, discretization, damping → an Endo spec.
[[nodiscard]] config::ModelParser config_parser();

/// k1..k8 and k1_tilde..k8_tilde: the keys of the boundary controller's gains.
[[nodiscard]] std::vector<std::string> boundary_gain_keys();

/// The boundary controller's gains from `controller`: k1..k8 (the paper's k_i) or
/// k1_tilde..k8_tilde (k̃_i = M k_i for i ≤ 4, J k_i above), one form for all eight; refuses
/// gains that violate condition (16) unless allow_unproven_gains: true. Returns the k_i.
[[nodiscard]] BoundaryGains read_boundary_gains(const config::Section& ctl, double slider_mass, double motor_inertia);

}  // namespace flexarm::models::endo
