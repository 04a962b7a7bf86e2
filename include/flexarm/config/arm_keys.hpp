#pragma once
/// @file The config keys every arm model shares: discretization.modes, the damping section and
/// a hub's drive (docs/config.md); part of flexarm::config.
#include "flexarm/config/section.hpp"
#include "flexarm/models/arm/description.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/structural_damping.hpp"
#include "flexarm/models/model_size.hpp"

namespace flexarm::config {

struct ArmReduction {
  int modes = 0;  ///< 0: the full FE arm (`modes: all` or absent)
  double modal_ratio = 0.0;
  models::RayleighDamping damping;
};

/// `discretization.modes` (1 … max_modes, or `all`), `damping.rayleigh.{alpha, beta}` and
/// `damping.modal_ratio` (modal arm only), checked; a modal arm takes at most 20 000 elements.
[[nodiscard]] ArmReduction read_arm_reduction(const Section& top, const Section& discretization, int elements,
                                              long max_modes);

/// The size of an arm model with the coordinates `dofs` (ModelParser::size): `modes` > 0 a
/// modal arm (its hubs, the contact force's static shape and the modes); the contact row and
/// one per locked or prescribed hub; an actuator per hub there is (null: no such hub).
[[nodiscard]] models::ModelSize arm_size(const models::arm::ArmDofMap& dofs, int modes,
                                         const models::arm::HubDrive* slider, const models::arm::HubDrive* motor);

/// A hub section's `drive` (actuated, locked, prescribed) and, when prescribed, its `motion`
/// ({type: cosine_ramp | sine, amplitude, omega}, {type: ramp, rate}, {type: table, times,
/// values}); a `step` is refused (a constraint cannot follow it), and so is a motion whose
/// peak value, rate or acceleration exceeds max_drive (naming the key that sets it).
[[nodiscard]] models::arm::HubDrive read_hub_drive(const Section& hub);

}  // namespace flexarm::config
