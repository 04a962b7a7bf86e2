#pragma once
/// @file The config keys every arm model shares: the beam's length and theory, a hub and its
/// drive, the sensors, discretization.modes and the damping section (docs/config.md); part of
/// flexarm::config.
#include <optional>

#include "flexarm/config/section.hpp"
#include "flexarm/control/force_reference.hpp"
#include "flexarm/models/arm/description.hpp"
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/beam_theory.hpp"
#include "flexarm/models/load_sensor.hpp"
#include "flexarm/models/structural_damping.hpp"
#include "flexarm/models/model_size.hpp"

namespace flexarm::models::arm {
struct ArmModel;
}

namespace flexarm::config {

/// The keys of `contact` every model takes besides its own: the contact's law, read by
/// config::load_scenario for every model (docs/config.md).
[[nodiscard]] inline std::vector<std::string> with_contact_law(std::vector<std::string> keys)
{
  for (const char* key : {"type", "restitution", "capture_velocity", "surface"}) keys.emplace_back(key);
  return keys;
}

/// The keys of `controller` every model takes besides its own: a sampled law's timing
/// (sample_period, delay, sample_offset), read by config::load_scenario (docs/config.md).
[[nodiscard]] inline std::vector<std::string> with_sampling(std::vector<std::string> keys)
{
  for (const char* key : {"sample_period", "delay", "sample_offset"}) keys.emplace_back(key);
  return keys;
}

/// The keys of `sensors` every model takes besides its own: `seed`, and each map under a
/// reading's name (its offset, noise and quantization), read by config::load_scenario.
[[nodiscard]] std::vector<std::string> with_sensor_channels(std::vector<std::string> keys, const Section& top);

/// contact.desired_force: a number (a step; `fallback` where absent, required without one) or
/// a trajectory {ramp: {from, to, duration}}, {sine: {mean, amplitude, frequency}} or
/// {table: [[t, f], …] or a CSV file of t, f rows beside the config}; values within ±1e12.
[[nodiscard]] control::ForceReference read_force_reference(const Section& contact, std::optional<double> fallback);

/// `arm.length` [m], > 0 and within [1e-6, 1e6] (the element matrices scale like powers of l/N
/// up to the fourth: outside this range they overflow or underflow).
[[nodiscard]] double read_arm_length(const Section& arm);

/// `discretization.timoshenko_element` (exact or linear).
[[nodiscard]] models::TimoshenkoVariant read_timoshenko_element(const Section& discretization);

/// `discretization.torsion_element` (quadratic or linear).
[[nodiscard]] models::arm::TorsionElement read_torsion_element(const Section& discretization);

/// `discretization.beam` (euler_bernoulli or timoshenko) and, for a Timoshenko beam, its
/// element into `element`; on an Euler–Bernoulli beam the Timoshenko beam's keys of `arm`
/// (`timoshenko_keys`) and timoshenko_element are refused.
[[nodiscard]] models::arm::BeamTheory read_beam_theory(const Section& arm, const Section& discretization,
                                                       const std::vector<std::string>& timoshenko_keys,
                                                       models::TimoshenkoVariant& element);

/// A hub section: its `inertia_key` (slider: mass [kg], motor: inertia [kg·m²], > 0) and
/// drive (read_hub_drive).
[[nodiscard]] models::arm::Hub read_hub(const Section& hub, const char* inertia_key);

/// Refuses a locked or prescribed hub at its `drive`: "this hub is locked, but " + `commanded`.
void require_actuated(const Section& hub, const models::arm::HubDrive& drive, const std::string& commanded);

/// `sensors.<key>` (consistent_reaction or strain_gauge).
[[nodiscard]] models::LoadSensor read_load_sensor(const Section& sensors, const char* key);

struct ArmReduction {
  int modes = 0;  ///< 0: the full FE arm (`modes: all` or absent)
  double modal_ratio = 0.0;
  models::RayleighDamping damping;
};

/// `discretization.modes` (1 … max_modes, or `all`), `damping.rayleigh.{alpha, beta}` and
/// `damping.modal_ratio` (modal arm only), checked; a modal arm takes at most 20 000 elements.
[[nodiscard]] ArmReduction read_arm_reduction(const Section& top, const Section& discretization, int elements,
                                              long max_modes);

/// The size of what `arm` builds (ModelParser::size): with modes > 0 a modal arm (its hubs,
/// the contact force's static shape and the modes); the contact row and one per locked or
/// prescribed hub; an actuator per hub there is.
[[nodiscard]] models::ModelSize arm_size(const models::arm::ArmModel& arm);

/// A hub section's `drive` (actuated, locked, prescribed) and, when prescribed, its `motion`
/// ({type: cosine_ramp | sine, amplitude, omega}, {type: ramp, rate}, {type: table, times,
/// values}); a `step` is refused (a constraint cannot follow it), and so is a motion whose
/// peak value, rate or acceleration exceeds max_drive (naming the key that sets it).
[[nodiscard]] models::arm::HubDrive read_hub_drive(const Section& hub);

}  // namespace flexarm::config
