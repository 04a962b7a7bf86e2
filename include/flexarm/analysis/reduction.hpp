#pragma once
/// @file Reduced-order models: a Craig–Bampton-style basis and the Galerkin projection of a
/// constrained mechanical system (with its readings) onto it.
#include <vector>

#include <Eigen/Core>

#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// Columns V of q = V η, in this order:
/// - one per `boundary` coordinate (e.g. the hub angle): a unit value there and the static
///   response of the interior to it (−K_ii⁻¹ K_ib), so that rigid and driven motion is exact;
/// - one per column of `loads` (n × m; e.g. Gᵀ, the directions of the contact force): the
///   interior's static response K_ii⁻¹ f_i with the boundary held, M-orthogonalised against
///   the modes and dropped when already spanned by them — with these, static states under
///   those loads lie in the basis, so statics are exact for any number of modes;
/// - the `modes` lowest modes of the interior with the boundary fixed (K_ii φ = ω² M_ii φ).
/// The boundary coordinates stay coordinates of η (η_j = q_{boundary[j]}). K_ii must be
/// positive definite (the interior clamped by the boundary). Dense: n ≲ 2000.
[[nodiscard]] Eigen::MatrixXd craig_bampton_basis(const dae::MechanicalSystem& system,
                                                  const std::vector<Eigen::Index>& boundary, int modes,
                                                  const Eigen::MatrixXd& loads);

/// The system on q = V η: VᵀMV, VᵀCV, VᵀKV, VᵀB, GV, and every reading re-expressed in η
/// (its q, v and v̇ terms through V; input and multiplier terms as they were), names,
/// units and actuators unchanged.
[[nodiscard]] dae::MechanicalSystem project(const dae::MechanicalSystem& system, const Eigen::MatrixXd& V);

/// A functional of (q, v, v̇, …) as one of (η, η̇, η̈, …) for q = V η.
[[nodiscard]] dae::Functional project(const dae::Functional& f, const Eigen::MatrixXd& V);

}  // namespace flexarm::analysis
