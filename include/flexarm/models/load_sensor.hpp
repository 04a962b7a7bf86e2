#pragma once
/// @file Which reading a controller takes for the load the arm exerts on its hub.

namespace flexarm::models {

/// The config's `sensors.root_moment` (PD/PDS law) and `sensors.cancellation` (boundary law).
enum class LoadSensor {
  consistent_reaction,  ///< root_shear_reaction, root_moment_reaction: the discrete arm's load on each hub
  strain_gauge,         ///< the beam's strains: root_moment_gauge (PD/PDS), root_shear and root_moment (boundary)
};

/// "consistent_reaction" or "strain_gauge", as the config spells it.
[[nodiscard]] inline const char* name(LoadSensor sensor)
{
  return sensor == LoadSensor::strain_gauge ? "strain_gauge" : "consistent_reaction";
}

}  // namespace flexarm::models
