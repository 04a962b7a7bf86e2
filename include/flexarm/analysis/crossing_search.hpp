#pragma once
/// @file Where an affine function of an LTI closed loop's state first becomes negative between
/// two times: how exact propagation finds a contact's switches between rows.
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/closed_loop_modes.hpp"
#include "flexarm/analysis/lti_closed_loop.hpp"

namespace flexarm::analysis {

/// Functions φ_j(z) = c_j z + c0_j of the state of `loop`, written mode by mode:
/// φ_j(t + s) = p_j + Σ_k β_jk e^{λ_k s} with β_jk = (c_j V)_k α_k, α = V⁻¹(z(t) − z_p) and
/// z_p = −A⁻¹f the equilibrium under the interval's constant forcing f. From s the search
/// steps on by the largest Δ that the bound φ(s + Δ) ≥ φ_slow(s) − Σ_{fast} |β| − Δ Σ_{slow}
/// |β λ| keeps positive (φ_slow the particular part and the slow modes' terms at s; the modes
/// split at whichever |λ| gives the longest step): no crossing hides in such a step, and a
/// function far from 0 is passed in a few steps whatever its high modes do. Near 0, where the
/// bound proves no step, it visits points an eighth of a radian of the fastest mode apart (or
/// 1/4096 of the interval, if longer). The bracket found is refined by bisection to the
/// round-off of t. Cost: O(n²) to start, O(n) per row and per point visited.
class CrossingSearch {
 public:
  /// `by_z`: one row c_j per function over the loop's whole state (size()). Throws Error
  /// where the loop cannot be written mode by mode: driven by a motion, nearly defective
  /// (Eigensystem::spans), or with an eigenvalue at 0 (a rigid-body motion: a free hub).
  CrossingSearch(const LtiClosedLoop& loop, const Eigen::MatrixXd& by_z);

  /// The interval's start: the state z under disturbance d, the functions' constants c0 there.
  void start(const Eigen::VectorXd& z, const Eigen::VectorXd& d, const Eigen::VectorXd& c0);
  /// The state moved on by h (as the propagator moved it), in O(n).
  void advance(double h);
  /// The first s ∈ (0, h] at which a function that is >= 0 at the points visited becomes < 0,
  /// with the function's index; none where there is none.
  struct Crossing {
    double s = 0.0;
    Eigen::Index function = 0;
  };
  [[nodiscard]] std::optional<Crossing> first(double h) const;

 private:
  /// How far from s, at which function j's partial sums are `slow`, it certainly stays >= 0
  /// within the interval.
  [[nodiscard]] double safe_step(Eigen::Index j, const Eigen::VectorXd& slow) const;
  /// The terms' bounds over an interval of length h: |β_jk| max(1, e^{Re λ_k h}), by speed.
  void bound(double h) const;

  const LtiClosedLoop& loop_;
  Eigensystem modes_;
  std::vector<Eigen::Index> by_speed_;  ///< mode indices by |λ|, slowest first
  Eigen::MatrixXcd cv_;                 ///< c_j V, one row per function
  Eigen::VectorXcd alpha_;
  Eigen::VectorXd particular_;             ///< p_j
  Eigen::MatrixXcd beta_;                  ///< β_jk at the start of the current interval
  Eigen::VectorXd margin_;                 ///< what the modal evaluation of φ_j may be off by
  Eigen::VectorXd speed_;                  ///< |λ_k|, by speed
  bool grows_ = false;                     ///< some Re λ_k > 0
  mutable Eigen::MatrixXd amplitude_;      ///< bound(): |β_jk| g_k, by speed
  mutable double bound_h_ = -1.0;          ///< the h amplitude_ holds, < 0: stale
  mutable Eigen::VectorXcd floor_factor_;  ///< e^{λ·floor} of first()'s shortest step
  mutable double floor_h_ = -1.0;
  mutable Eigen::MatrixXcd terms_, next_terms_;  ///< first()'s scratch, sized once
  mutable Eigen::VectorXcd factor_;
  mutable Eigen::VectorXd phi_, slow_;
  Eigen::VectorXcd step_factor_;  ///< e^{λh} of the last advance(h)
  double step_h_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace flexarm::analysis
