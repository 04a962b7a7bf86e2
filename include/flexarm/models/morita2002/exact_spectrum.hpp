#pragma once
/// @file Exact natural frequencies of the distributed-parameter Morita arm, motor locked.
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

/// The lowest `count` roots ω [rad/s] of locked_motor_characteristic, found by a sign scan
/// with steps of 1/2048 of the local bending and torsion root spacing (bending and torsion
/// roots can pass within a few rad/s of each other), then bisection to
/// machine precision.
[[nodiscard]] std::vector<double> exact_locked_motor_frequencies(const MoritaArm& arm,
                                                                 int count);

}  // namespace flexarm::models::morita2002
