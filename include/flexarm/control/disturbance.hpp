#pragma once
/// @file Input disturbances: rectangular pulses added to a named actuator's command.
#include <algorithm>
#include <string>
#include <vector>

namespace flexarm::control {

/// d(t) = value for start ≤ t < end, added to the command of `actuator` (Morita Fig. 3:
/// a hub-torque pulse).
struct Pulse {
  std::string actuator = "hub_torque";  ///< a name the model declares
  double start = 0.0;                   ///< [s]
  double end = 0.0;                     ///< [s], > start
  double value = 0.0;                   ///< in the actuator's unit
  std::string location = {};  ///< "file:line:column: disturbance.torque_pulses[i]" (or "--set …"), for messages
};

/// Sum of pulses. Its jumps are integration breakpoints: the integrator stops at each, and
/// the disturbance is evaluated per open interval, so the residual never sees a jump.
struct InputDisturbance {
  std::vector<Pulse> pulses;

  /// Sorted, unique times where d(t) jumps.
  [[nodiscard]] std::vector<double> breakpoints() const
  {
    std::vector<double> t;
    for (const auto& p : pulses) {
      t.push_back(p.start);
      t.push_back(p.end);
    }
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    return t;
  }

  /// Whether pulse `p` acts on the open interval (a, b) that contains no breakpoint.
  [[nodiscard]] static bool acts_on(const Pulse& p, double a, double b)
  {
    const double mid = 0.5 * (a + b);
    return p.start <= mid && mid < p.end;
  }
};

}  // namespace flexarm::control
