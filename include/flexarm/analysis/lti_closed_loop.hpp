#pragma once
/// @file The semi-discrete closed loop under a linear law, as data: an LTI system and the maps
/// from its state to the DAE's.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "flexarm/control/controller.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/dae/contact.hpp"
#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The FE model under a linear (affine) stateless control law u = c₀ + L m, reduced to the
/// LTI ODE ż = A z + b + E d (d the input disturbance, one entry per actuator, constant
/// between breakpoints), with the maps that give back q, v, v̇, u and λ, and so every reading.
/// It is plain data, like Drake's LinearSystem: linearize() makes it; the exact propagator
/// (analysis/propagator.hpp), the eigen-decomposition and the response from rest
/// (analysis/closed_loop_modes.hpp) and the spectrum (analysis/closed_loop_spectrum.hpp) are
/// free functions on it. Any model and controller: readings and actuators are bound by name,
/// as in dae::ClosedLoopDae.
///
/// Reduction (docs/theory.md §6): q = Tξ with T an orthonormal basis of null(G) removes λ; the
/// law is solved for u together with the dynamics (it may read v̇ and u itself, as a
/// consistent hub reaction does, even one that cancels its own command); modal coordinates
/// ξ = Φη and energy coordinates z = (σ η, γw, η̇) keep A nearly normal. Prescribed motions of
/// constraint rows (dae::Motion with an exosystem: cosine ramps, sines, ramps) join z as their
/// generators' states γw, so a driven loop is exact too (it then has no equilibrium). λ is
/// recovered from the full equations. The output filter, if any, reads the mechanics and never
/// feeds them: its two states x = (s, ṡ/ω) follow z, ẋ = ω(F̂ x + (0, f)), f = f₀ + c z + g d.
/// Dense: n = 2(n_dofs − n_constraints) + n_w (+ 2 with the filter) states.
///
/// One such LTI per contact mode (the rows of G that hold) is linearize() of the system with
/// those rows. A controller sampled with period T makes a discrete map per period: linearize
/// the plant under control::NoControl, so that d is the applied input, and
/// propagator(loop, T) gives z_{k+1} = Φ z_k + Γ (1, u_k) for the command u_k held over the
/// period; a linear sampled law u_k = u₀ + K z_k (its rows from state() and the readings it
/// takes) closes it to z_{k+1} = (Φ + Γ_d K) z_k + Γ (1, u₀), whose spectrum (inside the unit
/// circle) is the z-plane stability answer.
struct LtiClosedLoop {
  /// The closed loop at one time, in the DAE's terms.
  struct State {
    Eigen::VectorXd q, v, a;  ///< coordinates, velocities, accelerations
    Eigen::VectorXd u;        ///< actuator commands, one per system actuator
    Eigen::VectorXd d;        ///< the disturbance added to them
    Eigen::VectorXd lambda;   ///< constraint multipliers
    double filtered = 0.0;    ///< the output filter's reading (0 without one)
  };
  /// λ from the full equations of motion: (G Gᵀ)⁻¹ G (M v̇ + C v + K q − B(u + d)).
  struct Multipliers {
    dae::MechanicalSystem::Sparse M, C, K, G;  ///< C may be empty
    Eigen::MatrixXd B;
    Eigen::LDLT<Eigen::MatrixXd> gram;  ///< of G Gᵀ
  };
  /// The output filter's rows, acting on the states after the mechanics'.
  struct Instrument {
    double omega = 0.0;  ///< bandwidth [rad/s]; 0: no filter
    double f0 = 0.0;     ///< its input f = f0 + by_z · z_mechanics + by_d · d
    Eigen::RowVectorXd by_z, by_d;
    [[nodiscard]] bool active() const { return omega > 0.0; }
  };

  Eigen::Index r = 0;   ///< reduced coordinates η
  Eigen::Index nw = 0;  ///< exosystem states w of the prescribed motions
  /// The mechanics: ż = A z + b + E d, z = (σ η, γw, η̇), 2r + nw states.
  Eigen::MatrixXd A;
  Eigen::VectorXd b;   ///< constant forcing (the law's affine part)
  Eigen::MatrixXd E;   ///< disturbance input, one column per actuator
  Eigen::VectorXd w0;  ///< γw(0): the motions at their start
  /// q = q_by_z z.head(r + nw), v = v_by_z z.segment(r, nw + r) (the maps of contiguous
  /// segments), v̇ = v_by_z.rightCols(r) η̈ + a_by_w γw.
  Eigen::MatrixXd q_by_z, v_by_z, a_by_w;
  Eigen::VectorXd u0;  ///< u = u0 + u_by_z z + u_by_d d
  Eigen::MatrixXd u_by_z, u_by_d;
  Multipliers multipliers;
  Instrument instrument;
  /// Where the system's contact row is held by a law instead of by the loop (an open contact,
  /// a compliant surface: linearize's contact overload): that row of the system's G, and its
  /// multiplier λ_c = by_q q + by_v v. The loop's own multipliers are the other rows, in
  /// order. row < 0: the loop holds every row.
  struct LawRow {
    Eigen::Index row = -1;
    Eigen::RowVectorXd by_q, by_v;
  } law_row;

  /// Mechanical states, 2r + nw.
  [[nodiscard]] Eigen::Index n_mechanics() const { return 2 * r + nw; }
  /// Number of first-order states z (the mechanics', then the filter's two).
  [[nodiscard]] Eigen::Index size() const { return n_mechanics() + (instrument.active() ? 2 : 0); }
  /// Whether a prescribed motion drives it (then it has no equilibrium).
  [[nodiscard]] bool driven() const { return nw > 0; }
};

/// The closed loop of `system` under `controller`, with the DAE's instrument (dae::OutputFilter)
/// as two more states where its bandwidth is > 0. The controller must be affine in its
/// readings, stateless, and must not read a multiplier (λ): its linearisation at m = 0 is
/// taken as exact. Throws Error otherwise, NumericalError where the constrained arm's
/// eigensolver fails.
[[nodiscard]] LtiClosedLoop linearize(const dae::MechanicalSystem& system, const control::Controller& controller,
                                      const dae::OutputFilter& filter = {});

/// The closed loop of `system` under `controller` in a mode of its unilateral contact `law`:
/// closed on a rigid surface, linearize(system, controller, filter); open, the loop without
/// the contact row (λ_c = 0); closed on a compliant surface, without the row and with the
/// surface's spring and damper k G_cᵀG_c, c G_cᵀG_c (λ_c = −k G_c q − c G_c v). Readings of
/// λ_c read that law instead. The loop's to_dae writes the system's whole layout.
[[nodiscard]] LtiClosedLoop linearize(const dae::MechanicalSystem& system, const control::Controller& controller,
                                      const dae::OutputFilter& filter, const dae::ContactLaw& law,
                                      dae::ContactMode mode);

/// The state z of `loop` (not driven by a motion) at the DAE's coordinates q and velocities
/// v, the nearest in the mass norm (exact where q and v satisfy the loop's constraints), the
/// instrument's two states `filter` (s, ṡ) where it has one.
[[nodiscard]] Eigen::VectorXd coordinates(const LtiClosedLoop& loop, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                          const Eigen::Vector2d& filter);

/// The closed loop at z under disturbance d.
[[nodiscard]] LtiClosedLoop::State state(const LtiClosedLoop& loop, const Eigen::VectorXd& z, const Eigen::VectorXd& d);
/// A linear reading of a state, e.g. system.reading("contact_force").functional (readings see
/// the applied input u + d).
[[nodiscard]] double read(const dae::Functional& reading, const LtiClosedLoop::State& s);
/// The same as a consistent (y, ẏ) of dae::ClosedLoopDae with layout `L` (μ = 0; the
/// controller is stateless), so that trace columns evaluate it as they do an IDA state.
void to_dae(const LtiClosedLoop& loop, const Eigen::VectorXd& z, const Eigen::VectorXd& d, const dae::StateLayout& L,
            Eigen::VectorXd& y, Eigen::VectorXd& yp);

/// z at rest (q = 0, v = 0, the motions at their start), the filter at its reading there
/// under disturbance d.
[[nodiscard]] Eigen::VectorXd rest(const LtiClosedLoop& loop, const Eigen::VectorXd& d);
/// z at the closed-loop equilibrium under a constant disturbance d: −A⁻¹(b + E d), the filter
/// at rest at its reading there. Throws ConfigError for a driven loop.
[[nodiscard]] Eigen::VectorXd equilibrium(const LtiClosedLoop& loop, const Eigen::VectorXd& d);
/// ż, the filter's rows included.
[[nodiscard]] Eigen::VectorXd rate(const LtiClosedLoop& loop, const Eigen::VectorXd& z, const Eigen::VectorXd& d);
/// ż = A_all z + f(d): the first-order system, the filter's block included.
[[nodiscard]] Eigen::MatrixXd system_matrix(const LtiClosedLoop& loop);
[[nodiscard]] Eigen::VectorXd forcing(const LtiClosedLoop& loop, const Eigen::VectorXd& d);

}  // namespace flexarm::analysis
