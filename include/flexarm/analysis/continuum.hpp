#pragma once
/// @file The extension point for a model's exact counterpart: the model undiscretised, in the
/// Laplace domain and in the real frequency domain. What `flexsim reference`, `spectrum --exact`
/// and `modes --exact` solve (analysis/reference.hpp), by names only: a model implements it
/// (models/arm/continuum.hpp does for every arm), and the analyses include nothing of the model.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/laplace_response.hpp"
#include "flexarm/control/controller.hpp"
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/dae/motion.hpp"

namespace flexarm::analysis {

/// An output of the continuum closed loop: a reading the FE model declares under the same name
/// (docs/trace.md), or an actuator's command.
struct ContinuumOutput {
  enum class Kind { reading, command } kind = Kind::reading;
  std::string name;
};

/// An input of the continuum closed loop: one column of its transfer matrix, each a Laplace
/// transform times its column of the boundary system's right-hand side.
struct ContinuumChannel {
  enum class Kind {
    setpoints,    ///< the law's constant part c₀ (a step at t = 0 from rest)
    disturbance,  ///< d added to the actuator `name`'s input
    motion        ///< g(s) of the hub `name` where a drive holds it or prescribes its motion
  };
  Kind kind = Kind::setpoints;
  std::string name;        ///< the actuator ("hub_torque") or the hub ("motor"); "setpoints"
  dae::MotionPtr motion;   ///< Kind::motion: the hub's prescribed motion; null: none prescribed
  std::string location{};  ///< where the config gives `motion`, for messages (empty: unknown)
};

/// A model as a distributed-parameter system: the exact closed loop under a linear, stateless
/// law, and the exact natural frequencies of the undamped structure.
class Continuum {
 public:
  virtual ~Continuum() = default;

  /// Empty, or why the closed loop has no continuum counterpart although the structure has
  /// (damping defined on the FE model's coordinates or modes only): reference and spectrum
  /// --exact refuse with it, the natural frequencies do not depend on it.
  [[nodiscard]] virtual std::string closed_loop_unavailable() const = 0;

  /// The closed loop under `law` (null: every command zero), from rest: Y(s) = G(s) w(s) with
  /// G's rows `outputs` and its columns channels(); its characteristic function is entire, with
  /// zeros exactly at the closed-loop poles. What it refers to is its own (it outlives this).
  /// Throws ConfigError when the law is not linear and stateless, or reads or commands what
  /// the continuum does not define, and when an output names such a quantity.
  [[nodiscard]] virtual LaplaceModel close(const control::Controller* law,
                                           const std::vector<ContinuumOutput>& outputs) const = 0;
  /// The columns of close()'s transfer matrix, in order.
  [[nodiscard]] virtual std::vector<ContinuumChannel> channels() const = 0;
  /// Whether the continuum defines this reading.
  [[nodiscard]] virtual bool defines(const std::string& reading) const = 0;
  /// Whether no finite input makes the reading jump and it is not held at 0 by a constraint
  /// (positions, velocities, elastic loads; not a drive's multiplier or a load's rate).
  [[nodiscard]] virtual bool continuous(const std::string& reading) const = 0;
  /// The FE model of the same structure and damping on `elements` elements, whose closed-loop
  /// eigenvalues under the law seed the pole search.
  [[nodiscard]] virtual dae::MechanicalSystem guess_system(int elements) const = 0;
  /// β of a Kelvin–Voigt damping (every stiffness k(1 + βs)), whose poles accumulate at −1/β,
  /// where no counting contour may pass; 0: none.
  [[nodiscard]] virtual double stiffness_damping() const = 0;
  /// How the drives hold the structure, for messages ("motor locked, slider actuated").
  [[nodiscard]] virtual std::string describe_drives(bool controlled) const = 0;

  /// The lowest `count` natural frequencies [rad/s], ascending, of the undamped structure with
  /// the coordinates `held` (hub coordinates of the FE model's system, BuiltModel's
  /// hub_coordinates) held at zero and the other hubs free, counted exactly (rigid motions as 0).
  [[nodiscard]] virtual std::vector<double> natural_frequencies(const std::vector<Eigen::Index>& held,
                                                                int count) const = 0;
};

}  // namespace flexarm::analysis
