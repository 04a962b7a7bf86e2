#pragma once
/// @file The exact natural frequencies of every undamped arm (models/arm/description.hpp), counted
/// by Wittrick–Williams on the exact dynamic stiffness built from the arm's field matrix
/// (models/arm/continuum.hpp, analysis/dynamic_stiffness.hpp; docs/theory.md §12).
#include <vector>

#include "flexarm/models/arm/description.hpp"

namespace flexarm::models::arm {

/// Which hubs are held at zero (`modes --hub locked`, or a locked or prescribed drive, which
/// holds its hub whatever this says); the others are free, their M or J on the root's
/// displacement or rotation. An absent hub does not move.
struct HeldHubs {
  bool slider = true;
  bool motor = true;
};

/// How many natural frequencies lie below ω > 0: J₀ + the negative eigenvalues of the exact
/// dynamic stiffness of the beam cut into members short enough that none has a clamped–clamped
/// frequency below ω (J₀ = 0), on the nodes' (u, ψ[, φ̃]), with the free hubs' −ω²M, −ω²J at
/// the root, the tip body's −ω²M_tip and the contact u + l_zφ̃ = 0 eliminated at the tip. A
/// count, not a grid: no root can be stepped over. 0 for ω ≤ 0.
[[nodiscard]] int natural_frequencies_below(const ArmDescription& arm, HeldHubs held, double omega);

/// The lowest `count` natural frequencies [rad/s], ascending: each isolated by the count, then
/// pinned by a sign change of the dynamic stiffness's determinant there (a double root, with
/// none, keeps the count's limit, to a relative 4ε, and appears twice); rigid motions as 0.
[[nodiscard]] std::vector<double> natural_frequencies(const ArmDescription& arm, HeldHubs held, int count);

}  // namespace flexarm::models::arm
