#pragma once
/// @file Natural frequencies of a constrained mechanical system with some coordinates locked,
/// and damping defined on those modes.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The lowest natural modes of K x = ω² M x with the coordinates in `locked` held at zero
/// (e.g. a locked motor) and the constraint rows G x = 0.
struct NaturalModes {
  Eigen::VectorXd omega;   ///< ω [rad/s], ascending; 0 for a rigid motion the constraints allow
  Eigen::MatrixXd shapes;  ///< one column per ω, M-orthonormal, zero on `locked`, G x = 0
  std::string method;      ///< "dense" or "shift-invert Lanczos"
};

/// How natural_modes solves: `automatic` picks dense for at most 1500 free coordinates (or
/// when `count` is most of them), Lanczos above.
enum class EigenMethod { automatic, dense, lanczos };

/// The `count` lowest natural modes (fewer if the constrained system has fewer). K may be
/// semi-definite there (a free hub: rigid motions about the contact point); M must be positive
/// definite. Dense: the generalised symmetric solver on a null-space basis of the constraints,
/// solving M x = μ (K + αM) x so that the lowest frequencies come out to full relative
/// precision (α = 0 when K is definite there, else a shift far below the stiffest mode).
/// Lanczos (Spectra, shift-invert about −α): each step solves the sparse saddle-point system
/// [K + αM, Gᵀ; G, 0] by sparse LU, so storage stays linear in n (10⁴ elements: seconds).
[[nodiscard]] NaturalModes natural_modes(const dae::MechanicalSystem& system, const std::vector<Eigen::Index>& locked,
                                         int count, EigenMethod method = EigenMethod::automatic);

/// natural_modes(system, locked, count, dense).omega as a list (verification sizes).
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
