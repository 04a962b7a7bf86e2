#pragma once
/// @file The closed loop's spectrum as a report: eigenvalues by pair, their sources and
/// round-off bounds, the abscissa, the response's amplitudes, and a settling estimate.
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/control/controller.hpp"
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/dae/output_filter.hpp"

namespace flexarm::analysis {

/// The closed loop's spectrum about which prescribed motions act (their constraint rows held
/// homogeneous, their generators left out): one eigenvalue per conjugate pair (im > 0) and the
/// real ones, by increasing im, then decreasing re, each with its round-off bound
/// (Eigensystem::errors); the number of states; the spectral abscissa and the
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
  /// 2|r_k|); empty where it is not defined (residues(), analysis/closed_loop_modes.hpp).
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
