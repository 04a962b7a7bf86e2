#pragma once
/// @file The desired contact force as a function of time: a step, a ramp, a sine or a table.
#include <string>
#include <utility>
#include <vector>

namespace flexarm::control {

/// contact.desired_force: a number (a step at t = 0, the papers' case) or a trajectory.
struct ForceReference {
  enum class Kind { step, ramp, sine, table };
  Kind kind = Kind::step;
  double value = 0.0;                                   ///< step: f_d [N]
  double from = 0.0, to = 0.0, duration = 0.0;          ///< ramp: from → to over [0, duration], then to
  double mean = 0.0, amplitude = 0.0, frequency = 0.0;  ///< sine: mean + amplitude sin(2π frequency t), [Hz]
  std::vector<std::pair<double, double>> table;         ///< (t, f), t ascending: linear between, held outside

  /// f(t) [N].
  [[nodiscard]] double at(double t) const;
  /// The level the model's statics are for (its equilibrium, the summary's desired force): the
  /// step's value, the ramp's end, the sine's mean, the table's last value.
  [[nodiscard]] double nominal() const;
  [[nodiscard]] bool varies() const { return kind != Kind::step; }
  /// "a ramp to 3 N over 1 s", for summaries.
  [[nodiscard]] std::string describe() const;
};

}  // namespace flexarm::control
