#pragma once
/// @file What an arm is, before it is discretised: its hubs (a linear slider and a rotary
/// motor, either or both, each driven, locked or prescribed), its beam (Euler–Bernoulli or
/// Timoshenko bending, torsion on or off), its tip body and the contact constraint. Both
/// papers' arms are instances: Morita's (motor, Euler–Bernoulli, torsion, rigid tip body) and
/// Endo's (slider and motor, Timoshenko, point mass).
#include <string>

#include "flexarm/dae/motion.hpp"

namespace flexarm::models::arm {

enum class BeamTheory { euler_bernoulli, timoshenko };

/// How a hub coordinate (s or θ) moves: driven by its actuator (the controller's command), held
/// at zero, or following a prescribed time history. Locked and prescribed coordinates are
/// constraint rows G q = g(t) after the contact row; their multipliers are the drive's force
/// or torque (readings `slider_force_reaction`, `hub_torque_reaction`).
enum class Drive { actuated, locked, prescribed };

struct HubDrive {
  Drive drive = Drive::actuated;
  dae::MotionPtr motion;      ///< for Drive::prescribed
  std::string location = {};  ///< "file:line:column: motor.motion" (or "--set …"), for messages
};

/// A rigid hub the beam is clamped to. Absent: its coordinate is not in q at all (the beam's
/// base does not move that way); locked: in q, held by a constraint whose multiplier is read.
struct Hub {
  bool present = false;
  double inertia = 0.0;  ///< slider: M [kg]; motor: J [kg·m²]; > 0
  HubDrive drive;
};

/// The bending beam, uniform along its length.
struct Beam {
  BeamTheory theory = BeamTheory::euler_bernoulli;
  double length = 0.0;                     ///< l [m], > 0
  double mass_per_length = 0.0;            ///< ρ [kg/m], > 0
  double bending_stiffness = 0.0;          ///< EI [N·m²], > 0
  double shear_stiffness = 0.0;            ///< κGA [N], > 0 (Timoshenko only)
  double rotary_inertia_per_length = 0.0;  ///< ρI [kg·m], ≥ 0 (Timoshenko only)
};

/// Linear (St Venant) torsion of the beam about its axis, uncoupled from bending in the
/// stiffness; the tip body couples them through its offsets.
struct Torsion {
  bool present = false;
  double stiffness = 0.0;           ///< GJ [N·m²], > 0
  double inertia_per_length = 0.0;  ///< ρκ² [kg·m], > 0
};

/// The body at the tip. Offsets along the beam's cross-section axis, from the beam's end: its
/// centre of mass at e_z, the contact point at l_z; a twist φ_E moves them by e_zφ_E, l_zφ_E in
/// the bending direction. A point mass has zero offsets and J_x = 0; offsets and J_x need
/// torsion (without it nothing turns the body).
struct TipBody {
  double mass = 0.0;            ///< m [kg], ≥ 0
  double inertia_x = 0.0;       ///< J_x about the beam's axis through the centre of mass [kg·m²], ≥ 0
  double com_offset = 0.0;      ///< e_z [m] (signed)
  double contact_offset = 0.0;  ///< l_z [m] (signed)
};

/// Which way w (and the twist φ) is counted. The kinematics are those of a frame that
/// translates with the slider and turns with the motor: a point at x on the beam sits at
/// x θ + s + σ w across the surface normal, the contact point at l θ + s + σ(w_E + l_z φ_E) = 0.
///   along_rotation   σ = +1: w positive where θ moves the beam (Endo et al.; `model: arm`);
///   against_rotation σ = −1: w positive against it (Morita et al.: Lθ − w_E − l_zφ_E = 0).
/// Readings keep their formulas in the arm's own w: root_moment = EI w''(0) either way.
enum class Deflection { along_rotation, against_rotation };

struct ArmDescription {
  Hub slider;  ///< s, along the surface normal
  Hub motor;   ///< θ
  Beam beam;
  Torsion torsion;
  TipBody tip;
  Deflection deflection = Deflection::along_rotation;

  [[nodiscard]] double sign() const { return deflection == Deflection::along_rotation ? 1.0 : -1.0; }
};

/// "slider locked, motor θ(t) = 0.001 (1 - cos 600 t)/2", for the run summary; an actuated hub
/// reads "actuated" under a controller, "unactuated" without one.
[[nodiscard]] std::string describe_drives(const ArmDescription& arm, bool controlled);

}  // namespace flexarm::models::arm
