#include "flexarm/models/structural_damping.hpp"

namespace flexarm::models {

Eigen::SparseMatrix<double> rayleigh_damping(Eigen::Index n, const assembly::Triplets& mass,
                                             const assembly::Triplets& stiffness, Eigen::Index first_elastic,
                                             const RayleighDamping& damping)
{
  assembly::Triplets c;
  if (damping.alpha != 0.0 || damping.beta != 0.0) {
    c.reserve(mass.size() + stiffness.size());
    for (const auto& e : mass)
      if (e.row() >= first_elastic && e.col() >= first_elastic)
        c.emplace_back(e.row(), e.col(), damping.alpha * e.value());
    for (const auto& e : stiffness) c.emplace_back(e.row(), e.col(), damping.beta * e.value());
  }
  return assembly::from_triplets(n, n, c);
}

}  // namespace flexarm::models
