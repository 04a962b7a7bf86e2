#pragma once
/// @file The paper's characteristic function of the Morita arm with its motor locked (Appendix A,
/// corrected): the oracle that the arm's Wittrick–Williams count (models/arm/natural_frequencies.hpp)
/// is tested against.

#include "flexarm/models/morita2002/parameters.hpp"

namespace flexarm::models::morita2002 {

/// Characteristic function of the locked-motor arm (docs/theory.md derives it):
/// ψ₁ = a₁(cos kr + sin kr − e^{kr}) e^{−kL} + a₂(cos kr − sin kr − e^{−kr}),  ψ₂ = b sin αr,
/// k⁴ = ρω²/EI, α² = ρκ²ω²/GJ, with the tip conditions
///   EI ψ₁''(L) = 0,   ψ₁(L) + l_z ψ₂(L) = 0,
///   −ω² [m(e_z − l_z)² + J_x] ψ₂(L) + GJ ψ₂'(L) + l_z EI ψ₁'''(L) = 0.
/// Returns the determinant of that 3 × 3 system (rows scaled by positive factors), whose
/// zeros are the natural frequencies (a sign change at each simple one).
[[nodiscard]] double locked_motor_characteristic(const MoritaArm& arm, double omega);

}  // namespace flexarm::models::morita2002
