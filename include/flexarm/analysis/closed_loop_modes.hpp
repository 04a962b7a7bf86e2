#pragma once
/// @file The eigen-decomposition of an LTI closed loop and its response from rest, mode by mode.
#include <Eigen/Core>
#include <Eigen/LU>

#include "flexarm/analysis/lti_closed_loop.hpp"

namespace flexarm::analysis {

/// A = V Λ V⁻¹ of LtiClosedLoop's system matrix (the filter's block included), computed once
/// by the caller that needs it.
struct Eigensystem {
  /// Closed-loop eigenvalues, unsorted [1/s]; the filter's two poles ω(−1 ± i)/√2 (exact) last.
  /// Of a driven loop: the spectrum about which its motions act (the exosystem's rows and
  /// columns of A left out).
  Eigen::VectorXcd values;
  /// What round-off leaves of each eigenvalue, in the order of `values` [1/s]: the eigensolver's
  /// backward error, taken as 10ε‖A‖_F, times the eigenvalue's condition ‖x‖‖y‖/|yᴴx| (x, y
  /// its right and left eigenvectors), to first order; 0 for the filter's two poles. Infinite
  /// where no eigenvector basis was formed (a driven loop).
  Eigen::VectorXd errors;
  Eigen::MatrixXcd vectors;                     ///< V; empty for a driven loop
  Eigen::PartialPivLU<Eigen::MatrixXcd> basis;  ///< V's factorisation
  double rcond = 0.0;                           ///< V's reciprocal condition estimate; 0 for a driven loop

  /// Whether V is a usable basis (rcond above 1e-12: A not nearly defective), so that the
  /// response from rest can be written mode by mode.
  [[nodiscard]] bool spans() const { return rcond > 1e-12; }
};
[[nodiscard]] Eigensystem eigensystem(const LtiClosedLoop& loop);

/// The response from rest (q = 0, v = 0, the filter at its initial reading) without
/// disturbance, mode by mode: z(t) = z∞ + Re V (c ∘ e^{Λt}), c = V⁻¹(z(0) − z∞).
struct ModalResponse {
  Eigensystem modes;
  Eigen::VectorXd final;          ///< z∞, the equilibrium it tends to
  Eigen::VectorXcd coefficients;  ///< c
};
/// Throws Error where the basis does not span (Eigensystem::spans) or the loop is driven,
/// where propagator() still holds.
[[nodiscard]] ModalResponse modal_response(const LtiClosedLoop& loop, Eigensystem modes);
[[nodiscard]] inline ModalResponse modal_response(const LtiClosedLoop& loop)
{
  return modal_response(loop, eigensystem(loop));
}
/// The closed loop at t from rest.
[[nodiscard]] LtiClosedLoop::State from_rest(const LtiClosedLoop& loop, const ModalResponse& response, double t);
/// A reading's response from rest to the equilibrium, per eigenvalue:
/// reading(t) = reading(∞) + Σ_k r_k e^{λ_k t} over response.modes.values (a conjugate pair's
/// two terms conjugate).
[[nodiscard]] Eigen::VectorXcd residues(const LtiClosedLoop& loop, const ModalResponse& response,
                                        const dae::Functional& reading);

}  // namespace flexarm::analysis
