#pragma once
/// @file Static equilibrium of a constrained mechanical system with prescribed multipliers.
#include <vector>

#include <Eigen/Core>

#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// K q = B u + Gᵀλ, G q = 0 with the multipliers λ prescribed (e.g. λ = −f_d for a desired
/// contact force) and the inputs of the `free` actuators unknown (the others are zero).
struct StaticSolution {
  Eigen::VectorXd q;  ///< generalised coordinates
  Eigen::VectorXd u;  ///< every actuator's input (zero for those not free)

  /// A reading of the static state (its q, u and λ terms; velocities and accelerations are 0).
  [[nodiscard]] double read(const dae::Functional& f, const Eigen::VectorXd& lambda) const;
};

/// A coordinate held at a value in a static solve (e.g. the slider at its set point s_d).
struct HeldCoordinate {
  Eigen::Index index;
  double value;
};

/// Solves the static saddle-point system by sparse LU; throws Error if it is singular. With
/// `held` coordinates (each adds the equation q_i = value), one more free actuator per held
/// coordinate: an arm with more drives than constraints has a family of equilibria for one
/// contact force, and the held coordinates pick one.
[[nodiscard]] StaticSolution static_solve(const dae::MechanicalSystem& system, const Eigen::VectorXd& lambda,
                                          const std::vector<Eigen::Index>& free_actuators,
                                          const std::vector<HeldCoordinate>& held = {});

}  // namespace flexarm::analysis
