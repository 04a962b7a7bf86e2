#pragma once
/// @file The characteristic function of the Endo–Sasaki–Matsuno arm with slider and motor locked:
/// the oracle that the arm's Wittrick–Williams count (models/arm/natural_frequencies.hpp) is tested
/// against.

#include "flexarm/models/endo/parameters.hpp"

namespace flexarm::models::endo {

/// Characteristic function of the arm with s = θ = 0 held (docs/theory.md derives it). The
/// constraint lθ + w(l) + s = 0 then pins the tip, so the beam is clamped at x = 0 and pinned
/// at x = l: w(0) = φ(0) = w(l) = φ'(l) = 0 (the tip mass does not move). At frequency ω,
/// w, φ ∝ e^{λx} with μ = λ² a root of
///   EI·K μ² + ω²(K I_ρ + ρEI) μ + ρω²(I_ρω² − K) = 0,   μ₁ > μ₂, μ₂ < 0,
/// μ₁ > 0 below the cutoff ω_c = √(K/I_ρ), μ₁ < 0 above it. With c(μ) = cosh √μ l,
/// s(μ) = sinh(√μ l)/√μ (entire in μ: cos, sin/√−μ for μ < 0) and p = ρω²/K + μ, column
/// operations reduce the 4 × 4 boundary determinant exactly to
///   det = (μ₂ − μ₁)·[p₂ μ₁ s(μ₁) c(μ₂) − p₁ μ₂ c(μ₁) s(μ₂)],
/// and μ₂ − μ₁ ≠ 0. Returns the bracket, divided by cosh √μ₁ l when μ₁ > 0 (no overflow): it is
/// continuous, has no poles, and changes sign at each simple root.
[[nodiscard]] double locked_hub_characteristic(const EndoArm& arm, double omega);

}  // namespace flexarm::models::endo
