#pragma once
/// @file The sampled loop's one-period map: its multipliers (z-plane eigenvalues) and the
/// largest sample period at which it is stable.
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/control/controller.hpp"
#include "flexarm/control/sampled_controller.hpp"
#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The plant a sampled law acts on, once for every period: the system under a hold of the
/// law's commands (no instrument: it reads the mechanics and never feeds them), and the law's
/// readings as maps m = R z + R_u u of its state and the command held (a reading may depend on
/// the input, as a consistent hub reaction does, and on a multiplier: they are outputs here).
struct SampledPlant {
  LtiClosedLoop loop;      ///< under control::HeldCommand at 0: u₀ = 0, b = 0
  Eigen::MatrixXd R, R_u;  ///< n_readings × n_z, n_readings × n_commands
  Eigen::MatrixXd S;       ///< n_actuators × n_commands: the law's commands on the system's actuators
};

/// The plant of `system` for a law that reads `readings` and commands `actuators` (by name;
/// ConfigError for a name the system lacks). Throws ConfigError for a loop a prescribed motion
/// drives (its generator has no stability to speak of).
[[nodiscard]] SampledPlant sampled_plant(const dae::MechanicalSystem& system, const std::vector<std::string>& readings,
                                         const std::vector<std::string>& actuators);

/// The sampled loop over one period T of a linear law whose sensitivities are `law`
/// (control::SampledController::linearize: L, K, and the discrete states' G, F), the command
/// of sample k applied at t_k + delay: the state (z_k, x_k, u_{k−1}, …, u_{k−n−1}) with
/// n = ⌊delay/T⌋ maps to the next by this matrix. Its eigenvalues are the loop's multipliers.
[[nodiscard]] Eigen::MatrixXd one_period_map(const SampledPlant& plant, const control::Linearization& law,
                                             double period, double delay);

struct SampledSpectrum {
  double period = 0.0, delay = 0.0;  ///< [s]
  Eigen::Index states = 0;           ///< of the one-period map
  /// Its eigenvalues z, largest |z| first, and s = ln z / T, the continuous-time equivalents.
  std::vector<std::complex<double>> multipliers, equivalent;
  double largest = 0.0;  ///< max |z|: the loop is stable where it is below 1
  /// What round-off leaves of |z|: 10 ε ‖M‖₁, the eigensolver's backward error (a multiplier
  /// within it of the unit circle is marginal as far as double precision can tell: a loop
  /// whose continuous modes are undamped, or a period so short that e^{sT} − 1 is below it).
  double roundoff = 0.0;
  [[nodiscard]] bool stable() const { return largest < 1.0 - roundoff; }
  [[nodiscard]] bool unstable() const { return largest > 1.0 + roundoff; }
};

/// The multipliers of `law` (linear: is_linear(); its linearisation at m = 0, x = 0 is exact)
/// sampled at its own period with `delay`, on `plant`.
[[nodiscard]] SampledSpectrum sampled_spectrum(const SampledPlant& plant, const control::SampledController& law,
                                               double delay);

/// Where a continuous linear `law`, sampled (control::SampledLaw) with `delay`, first becomes
/// unstable going up through `periods` (ascending): the spectrum at each, and the boundary,
/// bracketed by the first period asked that is unstable beyond round-off and the one before,
/// and bisected to 1e-6 relative.
struct PeriodScan {
  std::vector<SampledSpectrum> at;  ///< one per period asked
  /// The period at which the largest |z| reaches 1; NaN where none was bracketed (`reason` says why).
  double largest_stable = 0.0;
  /// Whether the loop just below it is stable beyond round-off (false: marginal there, as a
  /// loop with undamped modes is; the boundary is then where it turns unstable).
  bool stable_below = false;
  std::string reason;
};
[[nodiscard]] PeriodScan scan_sample_periods(const SampledPlant& plant, const control::Controller& law,
                                             const std::vector<double>& periods, double delay);

}  // namespace flexarm::analysis
