#pragma once
/// @file What an actuator can do: a range (saturation) and a slew rate.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "flexarm/control/bind_by_name.hpp"

namespace flexarm::control {

/// actuators.<name>.limit {min, max} and actuators.<name>.rate_limit: the command the actuator
/// applies is clamped to [min, max]; under a sampled law each new command also moves from the
/// one before by at most rate · T (T the sample period).
struct ActuatorLimit {
  std::string actuator;  ///< a name the model declares
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  double rate = std::numeric_limits<double>::infinity();  ///< [unit/s], > 0
  std::string location;                                   ///< "file:line:column: actuators.<name>", for messages

  [[nodiscard]] bool saturates() const { return std::isfinite(min) || std::isfinite(max); }
  [[nodiscard]] bool rate_limited() const { return std::isfinite(rate); }
  /// The value applied for a command u.
  [[nodiscard]] double clamp(double u) const { return std::min(std::max(u, min), max); }
  /// The value applied for a new command u after `before`, a sample period T later.
  [[nodiscard]] double next(double u, double before, double period) const
  {
    if (rate_limited()) u = std::min(std::max(u, before - rate * period), before + rate * period);
    return clamp(u);
  }
};

/// The limit of each of a law's `commanded` actuators (null: none; the law named `law` in
/// messages). A limit on an actuator the law does not command would change nothing: ConfigError
/// at the limit.
[[nodiscard]] inline std::vector<const ActuatorLimit*> limits_for(const std::vector<ActuatorLimit>& limits,
                                                                  const std::vector<std::string>& commanded,
                                                                  const std::string& law)
{
  return bind_by_name(limits, commanded, &ActuatorLimit::actuator, law, "command", "limit");
}

}  // namespace flexarm::control
