#pragma once
/// @file Natural frequencies of the discretised arm with the motor locked (θ = 0) and the
/// tip held on the surface.
#include <vector>

#include "flexarm/assembly/morita_arm.hpp"

namespace flexarm::analysis {

/// The lowest `count` natural frequencies ω [rad/s] of K x = ω² M x on the coordinates
/// without θ, restricted to the null space of the contact row (w_E + l_zφ_E = 0).
/// Dense generalised symmetric eigensolver: meant for verification sizes (N ≲ 500).
[[nodiscard]] std::vector<double> locked_motor_frequencies(const assembly::MoritaDiscretization& disc,
                                                           int count);

}  // namespace flexarm::analysis
