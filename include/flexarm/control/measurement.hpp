#pragma once
/// @file What a controller may read (Measurement) and what it commands (Command).
#include <array>
#include <cstddef>

namespace flexarm::control {

/// Sensor channels. Every channel is a linear reading of the discrete state, defined by the
/// model (dae::MechanicalSystem::channels).
enum class Channel : std::size_t {
  theta,                 ///< motor angle θ [rad]
  theta_dot,             ///< motor rate θ̇ [rad/s]
  root_moment,           ///< root bending moment from the sensor the scenario selects [N·m]
  root_moment_gauge,     ///< strain gauge: EI w_h''(r_g) from the shape functions [N·m]
  root_moment_reaction,  ///< consistent reaction on the hub: τ − J_m θ̈ [N·m]
  torsion_moment,        ///< root torsion moment GJ φ_h'(0) [N·m]
  contact_force,         ///< f = −λ, > 0 when the tip pushes the surface [N]
  w_tip,                 ///< tip bending deflection w(L) [m]
  phi_tip,               ///< tip torsion angle φ(L) [rad]
  count
};
inline constexpr std::size_t n_channels = static_cast<std::size_t>(Channel::count);

/// One reading of every channel (SI units, see Channel).
struct Measurement {
  double theta = 0.0;
  double theta_dot = 0.0;
  double root_moment = 0.0;
  double root_moment_gauge = 0.0;
  double root_moment_reaction = 0.0;
  double torsion_moment = 0.0;
  double contact_force = 0.0;
  double w_tip = 0.0;
  double phi_tip = 0.0;

  /// Field of a channel, for code that loops over channels.
  [[nodiscard]] double& operator[](Channel c) { return this->*fields[static_cast<std::size_t>(c)]; }
  [[nodiscard]] double operator[](Channel c) const
  {
    return this->*fields[static_cast<std::size_t>(c)];
  }

  static constexpr std::array<double Measurement::*, n_channels> fields{
      &Measurement::theta,         &Measurement::theta_dot,
      &Measurement::root_moment,   &Measurement::root_moment_gauge,
      &Measurement::root_moment_reaction, &Measurement::torsion_moment,
      &Measurement::contact_force, &Measurement::w_tip,
      &Measurement::phi_tip};
};

/// Actuators a model may have; the columns of dae::MechanicalSystem::B follow this order.
enum class Actuator : std::size_t { hub_torque, count };
inline constexpr std::size_t n_actuators = static_cast<std::size_t>(Actuator::count);

/// Actuator commands, SI: hub torque [N·m].
struct Command {
  double hub_torque = 0.0;

  [[nodiscard]] double& operator[](Actuator a) { return this->*fields[static_cast<std::size_t>(a)]; }
  [[nodiscard]] double operator[](Actuator a) const
  {
    return this->*fields[static_cast<std::size_t>(a)];
  }
  static constexpr std::array<double Command::*, n_actuators> fields{&Command::hub_torque};
};

}  // namespace flexarm::control
