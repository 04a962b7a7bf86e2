#pragma once
/// @file The force instrument: a second-order Butterworth low-pass of one reading m,
/// s̈ + 2ζω ṡ + ω² s = ω² m with ζ = 1/√2 (unit static gain, −40 dB/decade above ω), whose
/// output a trace carries as `<reading>_filtered`. Its transfer function is
/// ω²/(s² + √2 ω s + ω²), its poles ω(−1 ± i)/√2. It reads the mechanics and never feeds them.
/// Every place that integrates it (dae::ClosedLoopDae), propagates it (the exact LTI), inverts
/// it (the continuum's residue series) or lists its poles (the spectra) takes them from here.
#include <cmath>
#include <complex>
#include <string>

namespace flexarm::dae {

struct OutputFilter {
  std::string reading = "contact_force";  ///< a reading the model declares
  double bandwidth = 0.0;                 ///< ω [rad/s]; 0: no filter

  [[nodiscard]] bool active() const { return bandwidth > 0.0; }
  /// 2ζ = √2: the Butterworth pair's damping.
  [[nodiscard]] static double two_zeta() { return std::sqrt(2.0); }
  /// The pole in the upper half plane, ω(−1 + i)/√2 (the other is its conjugate).
  [[nodiscard]] static std::complex<double> pole(double bandwidth)
  {
    return bandwidth * std::complex<double>(-1.0, 1.0) / std::sqrt(2.0);
  }
  [[nodiscard]] std::complex<double> pole() const { return pole(bandwidth); }
  /// ω²/(s² + √2 ω s + ω²); 1 without a filter (ω = 0: the reading itself).
  [[nodiscard]] static std::complex<double> transfer(double bandwidth, std::complex<double> s)
  {
    if (bandwidth <= 0.0) return 1.0;
    return bandwidth * bandwidth / (s * s + two_zeta() * bandwidth * s + bandwidth * bandwidth);
  }
  [[nodiscard]] std::complex<double> transfer(std::complex<double> s) const { return transfer(bandwidth, s); }
};

}  // namespace flexarm::dae
