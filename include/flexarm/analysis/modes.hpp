#pragma once
/// @file Natural frequencies of a constrained mechanical system with some coordinates locked,
/// their round-off, what solving for them costs, and damping defined on those modes.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The lowest natural modes of K x = ω² M x with the coordinates in `locked` held at zero
/// (e.g. a locked motor) and the constraint rows G x = 0.
struct NaturalModes {
  Eigen::VectorXd omega;   ///< ω [rad/s], ascending; 0 for a rigid motion the constraints allow
  Eigen::MatrixXd shapes;  ///< one column per ω, M-orthonormal, zero on `locked`, G x = 0
  std::string method;      ///< "dense" or "shift-invert Lanczos"
  double shift = 0.0;      ///< α ≥ 0: the solver factored K + αM (0 when K is definite on the constraints)
  /// How many of the first modes are rigid motions (ω = 0 in exact arithmetic): motions of the
  /// coordinates that K does not touch (its rows there are zero) which the constraints allow.
  Eigen::Index rigid = 0;
};

/// How natural_modes solves: `automatic` picks dense for at most 1500 free coordinates (or
/// when `count` is most of them), Lanczos above.
enum class EigenMethod { automatic, dense, lanczos };

/// What natural_modes(system, locked, count, method) will do, known before it solves (for a
/// caller to refuse a solve too large for the machine before it starts).
struct ModesPlan {
  EigenMethod method = EigenMethod::dense;  ///< `automatic` resolved
  Eigen::Index coordinates = 0;             ///< free coordinates: n less the constraint rows
  Eigen::Index modes = 0;                   ///< how many it returns: count, at most what the solver can give
  double memory_bytes = 0.0;                ///< the solve's peak memory (measured model, docs/validation.md §11)
  double seconds = 0.0;                     ///< its time on one core of the reference machine (ditto)
};
[[nodiscard]] ModesPlan plan_natural_modes(const dae::MechanicalSystem& system, const std::vector<Eigen::Index>& locked,
                                           int count, EigenMethod method = EigenMethod::automatic);

/// The coordinates among `candidates` that a row of G holds alone (a locked or prescribed
/// drive's row x_i = g(t)): held in every mode, whatever `locked` says.
[[nodiscard]] std::vector<Eigen::Index> held_by_constraints(const dae::MechanicalSystem& system,
                                                            const std::vector<Eigen::Index>& candidates);

/// The `count` lowest natural modes (fewer if the constrained system has fewer). K may be
/// semi-definite there (a free hub: rigid motions about the contact point); M must be positive
/// definite. Dense: the generalised symmetric solver on a null-space basis of the constraints,
/// solving M x = μ (K + αM) x so that the lowest frequencies come out to full relative
/// precision (α = 0 when K is definite there, else a shift far below the stiffest mode).
/// Lanczos (Spectra, shift-invert about −α on the same sparse null-space basis, then a
/// Rayleigh–Ritz step): storage linear in n (10⁴ elements, a few modes: seconds). Sizes and
/// costs: plan_natural_modes.
[[nodiscard]] NaturalModes natural_modes(const dae::MechanicalSystem& system, const std::vector<Eigen::Index>& locked,
                                         int count, EigenMethod method = EigenMethod::automatic);

/// The FE mesh a model's modes come from, for their round-off: its element count, how K's
/// condition grows with it (∝ N^growth: 4 for Hermite bending, whose K ∝ EI/h³ meets M ∝ ρh;
/// 2 for Timoshenko shear and torsion) and, on a modal arm, the mesh's K and M and the basis
/// V (q_mesh = V q). K, M empty: the model's own system is the mesh.
struct FeMesh {
  int elements = 0;
  int growth = 4;
  Eigen::SparseMatrix<double> K, M;
  Eigen::MatrixXd basis;
};

/// A first-order bound of each frequency's round-off [rad/s] (docs/validation.md §11). K and
/// M of the mesh carry relative errors up to ε in their entries (assembly rounds each; a
/// backward-stable solver commits as much again), and a perturbation |ΔK| ≤ ε|K|, |ΔM| ≤ ε|M|
/// moves the eigenvalue λ = ω² of an M-normalised shape x by at most
///   δ = ε (|x|ᵀ|K||x| + (λ + α)|x|ᵀ|M||x|)   (α: the solver's shift)
/// to first order; the bound on ω is √(λ + δ) − ω. For a smooth shape |x|ᵀ|K||x| far exceeds
/// xᵀKx = λ (K's entries grow like the mesh's stiffest mode, its strain energy does not),
/// which is why the bound grows like N^growth. `mesh` null or without K: `system` is the mesh.
[[nodiscard]] Eigen::VectorXd frequency_roundoff(const NaturalModes& modes, const dae::MechanicalSystem& system,
                                                 const FeMesh* mesh = nullptr);

/// natural_modes(system, locked, count, dense).omega as a list (verification sizes).
[[nodiscard]] std::vector<double> constrained_modes(const dae::MechanicalSystem& system,
                                                    const std::vector<Eigen::Index>& locked, int count);

/// Modal damping: the damping matrix C (n × n, zero in the `locked` rows and columns) that
/// gives every mode of constrained_modes(system, locked, ·) the damping ratio ζ and leaves
/// them uncoupled: with T a basis of the constraints' null space on the free coordinates and
/// Φ the modes there (ΦᵀTᵀMTΦ = I, ΦᵀTᵀKTΦ = Ω²), C_free = M T Φ (2ζΩ) Φᵀ Tᵀ M, so that
/// Φᵀ(TᵀCT)Φ = 2ζΩ. Dense (n ≲ 2000): meant for reduced (modal) models. ζ ≥ 0.
[[nodiscard]] Eigen::MatrixXd modal_damping(const dae::MechanicalSystem& system,
                                            const std::vector<Eigen::Index>& locked, double zeta);

}  // namespace flexarm::analysis
