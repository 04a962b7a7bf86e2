#pragma once
/// @file Natural frequencies of a constrained mechanical system with some coordinates locked,
/// and damping defined on those modes.
#include <vector>

#include <Eigen/Core>

#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The lowest `count` natural frequencies ω [rad/s], ascending, of K x = ω² M x on the
/// coordinates not in `locked` (held at zero, e.g. a locked motor), restricted to the null
/// space of the constraint rows. K must be positive definite there. Dense generalised
/// symmetric eigensolver: meant for verification sizes (n ≲ 2000).
[[nodiscard]] std::vector<double> constrained_modes(const dae::MechanicalSystem& system,
                                                    const std::vector<Eigen::Index>& locked, int count);

/// Modal damping: the damping matrix C (n × n, zero in the `locked` rows and columns) that
/// gives every mode of constrained_modes(system, locked, ·) the damping ratio ζ and leaves
/// them uncoupled: with T a basis of the constraints' null space on the free coordinates and
/// Φ the modes there (ΦᵀTᵀMTΦ = I, ΦᵀTᵀKTΦ = Ω²), C_free = M T Φ (2ζΩ) Φᵀ Tᵀ M, so that
/// Φᵀ(TᵀCT)Φ = 2ζΩ. Dense (n ≲ 2000): meant for reduced (modal) models. ζ ≥ 0.
[[nodiscard]] Eigen::MatrixXd modal_damping(const dae::MechanicalSystem& system, const std::vector<Eigen::Index>& locked,
                                            double zeta);

}  // namespace flexarm::analysis
