#pragma once
/// @file Exact time response of the semi-discrete closed loop with a linear controller.
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "flexarm/control/controller.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The FE model under a linear (affine) stateless control law u = c₀ + L m, reduced to an
/// LTI ODE and solved in closed form: no time-stepping error at all. It is the exact
/// propagator behind `solver.method: exact` (simulate()), the reference the integrator is
/// measured against (docs/validation.md), and its eigenvalues are the closed-loop spectrum
/// of the FE model. Any model and controller: readings and actuators are bound by name, as in
/// dae::ClosedLoopDae.
///
/// Reduction: q = Tξ with T an orthonormal basis of null(G) removes λ; the law is solved for
/// u together with the dynamics (it may read v̇ and u itself, as a consistent hub reaction
/// does, even one that cancels its own command), giving
/// M_r ξ̈ + D_r ξ̇ + K_r ξ = f_r + E_r d, then in energy coordinates z (see the .cpp)
/// ż = A z + b + E d, with d the input disturbance (one entry per actuator, constant between
/// breakpoints). Prescribed motions of constraint rows (dae::Motion with an exosystem: cosine
/// ramps, sines, ramps) join z as their generators' states w, so a driven loop is exact too
/// (it then has no equilibrium, and from_rest() does not apply). step(h) gives
/// z(t + h) = Φ z(t) + Γ (1, d) from one matrix exponential of
/// the augmented matrix [A, (b E); 0, 0] (scaling and squaring: no eigenvector basis, so
/// non-normal and nearly defective A are fine). λ is recovered from the full equations.
/// The output filter, if any, reads the mechanics and never feeds them: its two states x
/// follow z, and its rows of the propagator are built around the mechanics' own exponential
/// (step()), so that no bandwidth changes the mechanical trace by a single bit.
/// Dense: n = 2(n_dofs − n_constraints) (+ 2 with the filter) states, O(n²) per row.
class LinearClosedLoop {
 public:
  /// The closed loop at one time, in the DAE's terms.
  struct State {
    Eigen::VectorXd q, v, a;  ///< coordinates, velocities, accelerations
    Eigen::VectorXd u;        ///< actuator commands, one per system actuator
    Eigen::VectorXd d;        ///< the disturbance added to them
    Eigen::VectorXd lambda;   ///< constraint multipliers
    double filtered = 0.0;    ///< the output filter's reading (0 without one)
  };

  /// The controller must be affine in its readings, stateless, and must not read a
  /// multiplier (λ): its linearisation at m = 0 is taken as exact. A filter with
  /// bandwidth > 0 adds the DAE's instrument (dae::OutputFilter) as two more states.
  LinearClosedLoop(const dae::MechanicalSystem& system, const control::Controller& controller,
                   const dae::OutputFilter& filter = {});

  /// z(t + h) = phi z(t) + gamma (1, d)ᵀ.
  struct Step {
    Eigen::MatrixXd phi;    ///< e^{Ah}
    Eigen::MatrixXd gamma;  ///< ∫₀ʰ e^{As} ds (b E)
  };

  /// Closed-loop eigenvalues (of A), unsorted [1/s] (computed on first use).
  [[nodiscard]] const Eigen::VectorXcd& eigenvalues() const;
  /// What round-off leaves of each eigenvalue, in the order of eigenvalues() [1/s]: the
  /// eigensolver's backward error, taken as 10ε‖A‖_F, times the eigenvalue's condition
  /// ‖x‖‖y‖/|yᴴx| (x, y its right and left eigenvectors), to first order; 0 for the filter's
  /// two poles, which are exact. Infinite where no eigenvector basis was formed (a loop driven
  /// by a motion).
  [[nodiscard]] const Eigen::VectorXd& eigenvalue_errors() const;
  /// Response at t from rest (q = 0, v = 0, the filter at its initial reading), no
  /// disturbance, from the eigen-decomposition of A; throws Error when the eigenvector basis
  /// is ill-conditioned (reciprocal condition below 1e-12: A nearly defective), where step()
  /// still holds.
  [[nodiscard]] State from_rest(double t) const;
  /// The equilibrium the response tends to, without disturbance.
  [[nodiscard]] State equilibrium() const;
  /// A reading's response from rest to that equilibrium, mode by mode:
  /// reading(t) = reading(∞) + Σ_k r_k e^{λ_k t} over eigenvalues() (a conjugate pair's two
  /// terms conjugate). Empty where from_rest() does not apply (an ill-conditioned eigenvector
  /// basis, a loop driven by a motion).
  [[nodiscard]] Eigen::VectorXcd residues(const dae::Functional& reading) const;

  /// What round-off may cost a trace propagated over `horizon` [s], relative to its scale:
  /// ε‖A‖₁·horizon, the backward error of the mechanics' exponential (ε‖Ah‖) summed over the
  /// steps. Measured on Morita's arm under Rayleigh damping α = 1e8 … 1e12 (‖A‖₁ ≈ 50α), the
  /// contact force against IDA at rtol 1e-10 was off by 0.15 to 0.4 times this.
  [[nodiscard]] double roundoff_drift(double horizon) const;

  /// Number of first-order states z (the mechanics', then the filter's two).
  [[nodiscard]] Eigen::Index size() const { return nz_ + (filtered_ ? 2 : 0); }
  /// z at rest (q = 0, v = 0), the filter at its reading there under disturbance d.
  [[nodiscard]] Eigen::VectorXd rest(const Eigen::VectorXd& d) const;
  /// z at the closed-loop equilibrium under a constant disturbance d: −A⁻¹(b + E d).
  [[nodiscard]] Eigen::VectorXd equilibrium(const Eigen::VectorXd& d) const;
  /// ż = A z + b + E d.
  [[nodiscard]] Eigen::VectorXd rate(const Eigen::VectorXd& z, const Eigen::VectorXd& d) const;
  /// The exact propagator over a time h.
  [[nodiscard]] Step step(double h) const;
  /// z moved on by a time δ much shorter than the mechanics' time scales (|δ|·‖A‖ ≪ 1e-8):
  /// z + δ ż, to second order in δ. The filter takes the step only where it is slow enough
  /// too (ω|δ| ≤ 1e-8); a faster one is left where it is, off by |δ ṡ| at most.
  void nudge(Eigen::VectorXd& z, double delta, const Eigen::VectorXd& d) const;
  /// The closed loop at z under disturbance d.
  [[nodiscard]] State state(const Eigen::VectorXd& z, const Eigen::VectorXd& d) const;
  /// The same as a consistent (y, ẏ) of dae::ClosedLoopDae with layout `L` (μ = 0; the
  /// controller is stateless), so that trace columns evaluate it as they do an IDA state.
  void to_dae(const Eigen::VectorXd& z, const Eigen::VectorXd& d, const dae::StateLayout& L, Eigen::VectorXd& y,
              Eigen::VectorXd& yp) const;
  /// The mechanical state as linear maps of a segment of z: q = Q z.segment(first, Q.cols()).
  struct Map {
    Eigen::Index first;
    const Eigen::MatrixXd& matrix;  ///< n_dofs × its segment
  };
  [[nodiscard]] Map q_map() const { return {0, q_by_z_}; }
  [[nodiscard]] Map v_map() const { return {r_, v_by_z_}; }
  /// ż = A z + f(d), f(d) = b + E d: the first-order system, the filter's block included
  /// (its states x = (s, ṡ/ω)).
  [[nodiscard]] Eigen::MatrixXd system_matrix() const;
  [[nodiscard]] Eigen::VectorXd forcing(const Eigen::VectorXd& d) const;
  /// A linear reading of a state, e.g. system.reading("contact_force").functional.
  [[nodiscard]] static double read(const dae::Functional& f, const State& s);
  /// The system's reading called `name` (throws ConfigError if it has none).
  [[nodiscard]] double read(const std::string& name, const State& s) const
  {
    return read(system_.reading(name).functional, s);
  }

 private:
  void decompose() const;
  /// (σ η, w, η̇) at rest: zero but for the motions' exosystem at w(0).
  [[nodiscard]] Eigen::VectorXd rest_mechanics() const;
  /// The filter's input f at (z, d).
  [[nodiscard]] double filter_input(const Eigen::VectorXd& z, const Eigen::VectorXd& d) const;

  const dae::MechanicalSystem& system_;
  Eigen::MatrixXd T_;                  ///< null(G) basis
  Eigen::LDLT<Eigen::MatrixXd> gram_;  ///< of G Gᵀ, to recover λ
  Eigen::Index r_ = 0;                 ///< reduced coordinates ξ (= η)
  Eigen::Index nw_ = 0;                ///< exosystem states w of the prescribed motions
  Eigen::VectorXd w0_;                 ///< w(0)
  /// z = (σ η, γw, η̇): q = Q (σ η, γw), v = V (γw, η̇), v̇ = V_η η̈ + A_w γw.
  Eigen::MatrixXd q_by_z_, v_by_z_, a_by_w_;
  Eigen::Index nz_ = 0;              ///< mechanical states, 2r + nw
  Eigen::MatrixXd A_;                ///< the mechanics' first-order system matrix (nz × nz)
  Eigen::VectorXd b_;                ///< constant forcing (the law's affine part)
  Eigen::MatrixXd E_;                ///< disturbance input, one column per actuator
  Eigen::MatrixXd u_by_z_, u_by_d_;  ///< u = u0 + U_z z + U_d d
  Eigen::VectorXd u0_;
  bool filtered_ = false;
  double omega_ = 0.0;                            ///< the filter's bandwidth
  Eigen::RowVectorXd filter_by_z_, filter_by_d_;  ///< the filter's input f = f0 + c z + g d (z mechanical)
  double filter_f0_ = 0.0;
  // Eigen-decomposition A = V Λ V⁻¹, on first use.
  mutable bool decomposed_ = false;
  mutable Eigen::VectorXcd lambda_;
  mutable Eigen::MatrixXcd V_;
  mutable Eigen::VectorXcd coefficients_;  ///< V⁻¹(z(0) − z_∞) for the start at rest
  mutable Eigen::VectorXd z_inf_;
  mutable double rcond_ = 0.0;      ///< reciprocal condition estimate of V
  mutable Eigen::VectorXd errors_;  ///< eigenvalue_errors()
};

/// The closed loop's spectrum about which prescribed motions act (their constraint rows held
/// homogeneous, their generators left out): one eigenvalue per conjugate pair (im > 0) and the
/// real ones, by increasing im, then decreasing re, each with its round-off bound
/// (LinearClosedLoop::eigenvalue_errors); the number of states; the spectral abscissa and the
/// interval round-off leaves it in, [max(re − error), max(re + error)]; and max |λ| of the
/// mechanics (ε·max|λ| is the resolution of the real parts of well-conditioned eigenvalues).
struct ClosedLoopSpectrum {
  std::vector<std::complex<double>> eigenvalues;
  std::vector<double> errors;
  /// What each eigenvalue belongs to: "instrument" (the force instrument's pair) or "arm" (the
  /// controlled arm; the controller is stateless, so it adds no states of its own).
  std::vector<std::string> sources;
  /// The response of `response` (the instrument's reading) from rest to its equilibrium, per
  /// eigenvalue: its amplitude |r_k| in reading(t) − reading(∞) (a pair's two terms together,
  /// 2|r_k|); empty where it is not defined (LinearClosedLoop::residues).
  std::string response;
  std::vector<double> amplitudes;
  double response_start = 0.0, response_final = 0.0;  ///< the reading at rest and at equilibrium
  Eigen::Index states = 0;
  double abscissa = 0.0;
  double abscissa_low = 0.0, abscissa_high = 0.0;
  double largest = 0.0;
  /// Whether round-off leaves the abscissa meaningful: known to within ±1e-6·max|λ| (it is
  /// not where an eigenvalue at the abscissa is ill-conditioned, e.g. a mode damped 1e10
  /// times critically, or a nearly defective pair).
  [[nodiscard]] bool resolved() const { return abscissa_high - abscissa_low <= 2e-6 * largest; }
};
[[nodiscard]] ClosedLoopSpectrum closed_loop_spectrum(const dae::MechanicalSystem& system,
                                                      const control::Controller& controller,
                                                      const dae::OutputFilter& filter = {});

/// How long the response of ClosedLoopSpectrum::response takes to settle from rest into a band
/// of ±`band`·|reading(∞)| about its final value, bounded from the modes: the envelope
/// E(t) = Σ_k a_k e^{re λ_k t} ≥ |reading(t) − reading(∞)| (a_k the amplitudes) falls below the
/// band at `time` and stays there (E decreases), so the response has settled by then at the
/// latest. `dominant`: the eigenvalues (indices into the spectrum's lists) whose terms make up
/// most of E at that time, largest first, with their shares. A term whose real part lies within
/// its round-off bound of 0 counts as one that stays (its amplitude taken out of the band). NaN
/// time where it is not defined (no amplitudes, a final value of 0) or never settles (a term
/// that grows beyond its bound, or staying terms that fill the band).
struct SettlingEstimate {
  double time = 0.0;
  std::vector<std::size_t> dominant;
  std::vector<double> shares;  ///< of E(time), in the order of `dominant`
};
[[nodiscard]] SettlingEstimate settling_estimate(const ClosedLoopSpectrum& spectrum, double band = 0.02);

}  // namespace flexarm::analysis
