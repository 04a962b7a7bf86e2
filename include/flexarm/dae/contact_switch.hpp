#pragma once
/// @file What a switch of a unilateral contact does to the closed loop's state: the velocity
/// jump of an impact, the consistent state after it, and an open start away from the surface.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Cholesky>

#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/dae/contact.hpp"

namespace flexarm::dae {

/// The switches of `dae`'s unilateral contact, in the DAE's terms, so that IDA and the exact
/// propagator switch alike. At a rigid impact with approach speed v⁻ = G_c v⁻ > 0 the
/// velocities jump to the nearest ones in the kinetic-energy norm that leave every other
/// constraint row's velocity as it was and give the contact row −e v⁻ (Newton's law):
/// Δv = M⁻¹Gᵀ P, (G M⁻¹Gᵀ) P = (−(1 + e) v⁻, 0, …), the impulse on the tip −P_c. A rebound
/// e v⁻ slower than the capture velocity is 0 instead (the contact closes). The positions
/// are projected onto the surface the same way (their round-off from locating the event).
/// Then the algebraic variables are solved anew (ClosedLoopDae::make_consistent), and a
/// closed contact whose force would pull at once opens again.
class ContactSwitch {
 public:
  /// `dae` must outlive this; factorises M once.
  explicit ContactSwitch(const ClosedLoopDae& dae);

  /// `dae`'s mode's switching_value at (y).
  [[nodiscard]] double value(const ClosedLoopDae& dae, const Eigen::VectorXd& y) const;

  /// How long ago `dae`'s mode's quantity itself (the force, the gap or the push, without
  /// switching_value's tolerance) crossed 0, by one Newton step from (y, ẏ) at a located
  /// event; 0 where it has not (or is not falling).
  [[nodiscard]] double root_lag(const ClosedLoopDae& dae, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) const;

  /// The switch at an event at t, (y, ẏ) the state there (the left limit): the new mode set
  /// on `dae`, the state made consistent in it, and the events (one, or a capture followed by
  /// a release) appended to `events`.
  void apply(double t, ClosedLoopDae& dae, Eigen::VectorXd& y, Eigen::VectorXd& yp,
             std::vector<ContactEvent>& events) const;

  /// The state at t made consistent in `dae`'s mode, switched while that mode's value is < 0
  /// (a closed start whose force would pull opens).
  void settle(double t, ClosedLoopDae& dae, Eigen::VectorXd& y, Eigen::VectorXd& yp,
              std::vector<ContactEvent>& events) const;

  /// An open start at t = 0: the arm at rest (or moving as a rigid body toward the surface at
  /// `approach_velocity` [m/s]) with the tip `gap` [m] away, set on the system's approach
  /// coordinate (a free motor, else a free slider). Throws ConfigError where it has none.
  void open_start(ClosedLoopDae& dae, double gap, double approach_velocity, Eigen::VectorXd& y,
                  Eigen::VectorXd& yp) const;

 private:
  /// x moved, in the M-norm, the least that sets G x to `target`.
  [[nodiscard]] Eigen::VectorXd project(const Eigen::VectorXd& x, const Eigen::VectorXd& target,
                                        Eigen::VectorXd* multipliers = nullptr) const;
  Eigen::MatrixXd g_;                   ///< G, dense (a few rows)
  Eigen::MatrixXd minv_gt_;             ///< M⁻¹Gᵀ
  Eigen::LDLT<Eigen::MatrixXd> schur_;  ///< of G M⁻¹Gᵀ
};

}  // namespace flexarm::dae
