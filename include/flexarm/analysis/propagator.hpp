#pragma once
/// @file The exact propagator of an LTI closed loop over a time h.
#include <Eigen/Core>

#include "flexarm/analysis/lti_closed_loop.hpp"

namespace flexarm::analysis {

/// z(t + h) = phi z(t) + gamma (1, d)ᵀ, exact for d constant over [t, t + h].
struct Propagator {
  Eigen::MatrixXd phi;    ///< e^{Ah}
  Eigen::MatrixXd gamma;  ///< ∫₀ʰ e^{As} ds (b E)
};

/// The propagator over h from one matrix exponential of the augmented matrix [A, (b E); 0, 0]
/// (scaling and squaring: no eigenvector basis, so non-normal and nearly defective A are
/// fine). The filter's rows are built around the mechanics' own exponential, so that no
/// bandwidth changes the mechanical blocks by a single bit. O(n³).
[[nodiscard]] Propagator propagator(const LtiClosedLoop& loop, double h);

/// z moved on by a time δ much shorter than the mechanics' time scales (|δ|·‖A‖ ≪ 1e-8):
/// z + δ ż, to second order in δ. The filter takes the step only where it is slow enough too
/// (ω|δ| ≤ 1e-8); a faster one is left where it is, off by |δ ṡ| at most.
void nudge(const LtiClosedLoop& loop, Eigen::VectorXd& z, double delta, const Eigen::VectorXd& d);

/// What round-off may cost a trace propagated over `horizon` [s], relative to its scale:
/// ε‖A‖₁·horizon, the backward error of the mechanics' exponential (ε‖Ah‖) summed over the
/// steps. Measured on Morita's arm under Rayleigh damping α = 1e8 … 1e12 (‖A‖₁ ≈ 50α), the
/// contact force against IDA at rtol 1e-10 was off by 0.15 to 0.4 times this.
[[nodiscard]] double roundoff_drift(const LtiClosedLoop& loop, double horizon);

}  // namespace flexarm::analysis
