#pragma once
/// @file Natural frequencies of a constrained mechanical system with some coordinates locked.
#include <vector>

#include <Eigen/Core>

#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::analysis {

/// The lowest `count` natural frequencies ω [rad/s], ascending, of K x = ω² M x on the
/// coordinates not in `locked` (held at zero, e.g. a locked motor), restricted to the null
/// space of the constraint rows. K must be positive definite there. Dense generalised
/// symmetric eigensolver: meant for verification sizes (n ≲ 2000).
[[nodiscard]] std::vector<double> constrained_modes(const dae::MechanicalSystem& system,
                                                    const std::vector<Eigen::Index>& locked, int count);

}  // namespace flexarm::analysis
