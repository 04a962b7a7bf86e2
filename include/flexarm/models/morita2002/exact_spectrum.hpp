#pragma once
/// @file Exact natural frequencies of the distributed-parameter Morita arm, motor locked or free.
#include <vector>

#include "flexarm/models/morita2002/parameters.hpp"

namespace flexarm::models::morita2002 {

/// Characteristic function of the locked-motor arm (docs/theory.md derives it):
/// ψ₁ = a₁(cos kr + sin kr − e^{kr}) e^{−kL} + a₂(cos kr − sin kr − e^{−kr}),  ψ₂ = b sin αr,
/// k⁴ = ρω²/EI, α² = ρκ²ω²/GJ, with the tip conditions
///   EI ψ₁''(L) = 0,   ψ₁(L) + l_z ψ₂(L) = 0,
///   −ω² [m(e_z − l_z)² + J_x] ψ₂(L) + GJ ψ₂'(L) + l_z EI ψ₁'''(L) = 0.
/// Returns the determinant of that 3 × 3 system (rows scaled by positive factors), whose
/// zeros are the natural frequencies.
[[nodiscard]] double locked_motor_characteristic(const MoritaArm& arm, double omega);

/// How many natural frequencies of the locked-motor arm lie below ω (Wittrick–Williams): the
/// negative eigenvalues of the exact dynamic stiffness of the arm cut into m members short
/// enough that none has a clamped–clamped frequency below ω (bending and torsion members, the
/// tip body's −ω²M, the contact w_E = −l_zφ_E eliminated). A count, not a grid: no root can
/// be stepped over.
[[nodiscard]] int locked_motor_count_below(const MoritaArm& arm, double omega);

/// The lowest `count` natural frequencies ω [rad/s], ascending, each the bisection limit of a
/// jump of locked_motor_count_below (to a relative 4ε; a double root appears twice); they are
/// the roots of locked_motor_characteristic.
[[nodiscard]] std::vector<double> exact_locked_motor_frequencies(const MoritaArm& arm, int count);

/// The same with the motor free (inertia J_m on the root's slope, the tip on the surface):
/// the count, and the lowest `count` frequencies as the count's jumps (to a relative 4ε).
[[nodiscard]] int free_motor_count_below(const MoritaArm& arm, double omega);
[[nodiscard]] std::vector<double> exact_free_motor_frequencies(const MoritaArm& arm, int count);

}  // namespace flexarm::models::morita2002
