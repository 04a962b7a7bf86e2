#pragma once
/// @file Input disturbances: torque pulses added to the actuator command.
#include <algorithm>
#include <vector>

#include "flexarm/control/measurement.hpp"

namespace flexarm::control {

/// A rectangular pulse of hub torque, d(t) = torque for start ≤ t < end (Morita Fig. 3).
struct TorquePulse {
  double start = 0.0;   ///< [s]
  double end = 0.0;     ///< [s], > start
  double torque = 0.0;  ///< [N·m]
};

/// Sum of pulses. Its jumps are integration breakpoints: the integrator stops at each, and
/// the disturbance is evaluated per open interval, so the residual never sees a jump.
struct InputDisturbance {
  std::vector<TorquePulse> pulses;

  /// Value on the open interval (a, b) that contains no breakpoint.
  [[nodiscard]] Command on_interval(double a, double b) const
  {
    const double mid = 0.5 * (a + b);
    Command d;
    for (const auto& p : pulses)
      if (p.start <= mid && mid < p.end) d.hub_torque += p.torque;
    return d;
  }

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
};

}  // namespace flexarm::control
