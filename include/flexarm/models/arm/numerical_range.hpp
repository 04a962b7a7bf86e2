#pragma once
/// @file The part of an arm's parameter space that double precision resolves: dimensionless
/// ratios of its masses, stiffnesses and lengths, each held within bounds (docs/config.md,
/// "Numerical range").
#include <string>
#include <vector>

#include "flexarm/error.hpp"
#include "flexarm/models/arm/description.hpp"
#include "flexarm/models/structural_damping.hpp"
#include "flexarm/models/model.hpp"

namespace flexarm::models::arm {

/// The config keys behind each parameter of an ArmDescription, for messages; a parameter
/// given as a product (EI = E·I) names each factor.
struct ArmKeys {
  std::vector<std::string> length{"arm.length"};
  std::vector<std::string> mass_per_length{"arm.mass_per_length"};
  std::vector<std::string> bending_stiffness{"arm.bending_stiffness"};
  std::vector<std::string> shear_stiffness{"arm.shear_stiffness"};
  std::vector<std::string> rotary_inertia{"arm.rotary_inertia_per_length"};
  std::vector<std::string> torsional_stiffness{"arm.torsional_stiffness"};
  std::vector<std::string> torsional_inertia{"arm.torsional_inertia_per_length"};
  std::vector<std::string> slider_mass{"slider.mass"};
  std::vector<std::string> motor_inertia{"motor.inertia"};
  std::vector<std::string> tip_mass{"tip_body.mass"};
  std::vector<std::string> tip_inertia_x{"tip_body.inertia_x"};
  std::vector<std::string> tip_com_offset{"tip_body.com_offset"};
  std::vector<std::string> tip_contact_offset{"tip_body.contact_offset"};
};

/// The largest ratio of two scales of the arm that share its matrices' entries (a tip mass
/// to the beam's, torsion's stiffness to bending's): at 1e8 the smaller keeps about 8 of
/// double precision's 16 digits, what the modal solvers and the exact propagation need to give
/// their results to about 1e-8.
inline constexpr double scale_ratio_limit = 1e8;
/// The largest offset of the tip body against the arm's length (its square multiplies the
/// tip's mass in the torsional inertia, so the same digits as scale_ratio_limit).
inline constexpr double offset_ratio_limit = 1e4;

/// Throws ConfigError naming the keys (located by `where`) of the first ratio out of range:
/// the tip's, slider's and motor's inertia against the beam's (at most scale_ratio_limit), the
/// sections' rotary inertia against ρl², κGA l²/EI (at least 1/scale_ratio_limit), and with
/// torsion GJ/EI and ρκ²/(ρl²) (within a factor scale_ratio_limit of 1), J_x and m e_z² against
/// ρκ²l (at most scale_ratio_limit), |e_z|/l and |l_z|/l (at most offset_ratio_limit).
void check_numerical_range(const ArmDescription& arm, const ArmKeys& names, const KeyLocations& where);

/// The same for the damping (keys damping.*): α/ω_b and β ω_b, with ω_b = √(EI/(ρl⁴)) the
/// beam's own bending rate, and the modal ratio ζ, each at most scale_ratio_limit (a mode damped
/// 1e8 times critically decays at a rate 1e16 times slower than its fastest: below round-off).
void check_damping_range(const ArmDescription& arm, const RayleighDamping& damping, double modal_ratio,
                         const ArmKeys& names, const KeyLocations& where);

/// The same for a PD/PDS law on the motor (keys controller.kp, controller.kd): K_p l/EI and
/// K_d ω_b l/EI, the hub's stiffness and damping against the beam's, each at most
/// scale_ratio_limit.
void check_pd_range(const ArmDescription& arm, double kp, double kd, const ArmKeys& names, const KeyLocations& where);

/// `solve()`, where a NumericalError it throws (a static solve that round-off defeats) names
/// the keys that set the scales of what it solved.
template <class Solve>
auto naming_keys(const KeyLocations& where, const std::vector<std::string>& keys, Solve&& solve) -> decltype(solve())
{
  try {
    return solve();
  } catch (const NumericalError& e) {
    throw ConfigError(where(keys) + ": " + e.what());
  }
}

}  // namespace flexarm::models::arm
