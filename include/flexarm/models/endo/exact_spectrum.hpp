#pragma once
/// @file Exact natural frequencies of the Endo–Sasaki–Matsuno arm, slider and motor locked or free.
#include <vector>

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

/// How many natural frequencies of the locked-hub arm lie below ω (Wittrick–Williams): the
/// negative eigenvalues of the exact dynamic stiffness of the beam cut into members short
/// enough that none has a clamped–clamped frequency below ω (a Poincaré bound), the tip
/// pinned. A count, not a grid: no root can be stepped over.
[[nodiscard]] int locked_hub_count_below(const EndoArm& arm, double omega);

/// The lowest `count` natural frequencies ω [rad/s], ascending, each the bisection limit of a
/// jump of locked_hub_count_below (to a relative 4ε; a double root appears twice); they are
/// the roots of locked_hub_characteristic.
[[nodiscard]] std::vector<double> exact_locked_hub_frequencies(const EndoArm& arm, int count);

/// The same with slider and motor free (M, J on the root's displacement and rotation, the tip
/// on the surface): the count, and the lowest `count` frequencies as the count's jumps (to a
/// relative 4ε; the rigid turn about the contact point is the first, at 0).
[[nodiscard]] int free_hub_count_below(const EndoArm& arm, double omega);
[[nodiscard]] std::vector<double> exact_free_hub_frequencies(const EndoArm& arm, int count);

/// Which hubs are held at zero (a locked or prescribed drive, or `modes --hub locked`); the
/// others are free, their M or J on the root's displacement or rotation.
struct HeldHubs {
  bool slider = true;
  bool motor = true;
};

/// The count and the lowest `count` frequencies with each hub held or free as `held` says:
/// both held, the locked-hub ones above (refined by the characteristic function); neither,
/// the free-hub ones; one held, the count's jumps (to a relative 4ε).
[[nodiscard]] int hub_count_below(const EndoArm& arm, HeldHubs held, double omega);
[[nodiscard]] std::vector<double> exact_hub_frequencies(const EndoArm& arm, HeldHubs held, int count);

}  // namespace flexarm::models::endo
