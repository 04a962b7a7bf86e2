#pragma once
// Exact natural frequencies of the papers' arms: through the arm's Wittrick–Williams count
// (models/arm/natural_frequencies.hpp), and the roots of the papers' characteristic functions
// (their oracles) by a sign scan.
#include <functional>
#include <limits>
#include <vector>

#include "flexarm/analysis/bisect.hpp"
#include "flexarm/models/arm/natural_frequencies.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/morita2002/discretization.hpp"

namespace test_support {

/// How far (relative) the count's roots may lie from the exact ones: within an ulp where the
/// long double polish has more digits than double (measured 1.1 ulp), 4ε with margin; where
/// long double is double, the determinant's sign change alone (measured up to 16 ulps), 32ε.
constexpr double count_error =
    (std::numeric_limits<long double>::digits > std::numeric_limits<double>::digits ? 4 : 32) *
    std::numeric_limits<double>::epsilon();

/// The lowest `count` roots ω > 0 of a continuous characteristic function without poles: its
/// sign scanned at `step`, each change bisected to 4ε. An oracle only where the roots lie
/// further apart than `step` (a scan steps over a closer pair; the count does not).
inline std::vector<double> characteristic_roots(const std::function<double(double)>& f, int count, double step)
{
  std::vector<double> roots;
  double lo = step, f_lo = f(lo);
  while (int(roots.size()) < count) {
    const double hi = lo + step, f_hi = f(hi);
    if ((f_lo < 0) != (f_hi < 0)) roots.push_back(flexarm::analysis::bisect_sign_change(f, lo, hi, f_lo));
    lo = hi;
    f_lo = f_hi;
  }
  return roots;
}

/// Morita's Euler–Bernoulli arm, the motor held or free.
inline flexarm::models::arm::ArmDescription morita_description(const flexarm::models::morita2002::MoritaArm& arm)
{
  return flexarm::models::morita2002::arm_description(arm, flexarm::models::arm::BeamTheory::euler_bernoulli);
}
inline std::vector<double> morita_frequencies(const flexarm::models::morita2002::MoritaArm& arm, bool motor_held,
                                              int count)
{
  return flexarm::models::arm::natural_frequencies(morita_description(arm), {true, motor_held}, count);
}
inline int morita_count_below(const flexarm::models::morita2002::MoritaArm& arm, bool motor_held, double omega)
{
  return flexarm::models::arm::natural_frequencies_below(morita_description(arm), {true, motor_held}, omega);
}

/// Endo's arm with both drives actuated, each hub held or free as `held` says.
inline flexarm::models::arm::ArmDescription endo_description(const flexarm::models::endo::EndoArm& arm)
{
  return flexarm::models::endo::arm_description(arm, {}, {});
}
inline std::vector<double> endo_frequencies(const flexarm::models::endo::EndoArm& arm,
                                            flexarm::models::arm::HeldHubs held, int count)
{
  return flexarm::models::arm::natural_frequencies(endo_description(arm), held, count);
}
inline int endo_count_below(const flexarm::models::endo::EndoArm& arm, flexarm::models::arm::HeldHubs held,
                            double omega)
{
  return flexarm::models::arm::natural_frequencies_below(endo_description(arm), held, omega);
}

}  // namespace test_support
