#pragma once
/// @file Structural (Rayleigh) damping on an arm's elastic coordinates.
#include <Eigen/SparseCore>

#include "flexarm/assembly/scatter.hpp"

namespace flexarm::models {

/// Structural damping C = α M_e + β K, with M_e the mass on the arm's elastic coordinates (M
/// without the hub coordinates' rows and columns): rigid hub motion is not damped through the
/// coupling terms, and with the hub locked every mode has ζ = α/(2ω) + βω/2. Neither paper
/// has any.
struct RayleighDamping {
  double alpha = 0.0;  ///< α [1/s], ≥ 0
  double beta = 0.0;   ///< β [s], ≥ 0
};

/// C of `damping` from the mass and stiffness triplets of an n × n model whose hub
/// coordinates are the indices below `first_elastic` (empty when α = β = 0).
[[nodiscard]] Eigen::SparseMatrix<double> rayleigh_damping(Eigen::Index n, const assembly::Triplets& mass,
                                                           const assembly::Triplets& stiffness,
                                                           Eigen::Index first_elastic, const RayleighDamping& damping);

}  // namespace flexarm::models
