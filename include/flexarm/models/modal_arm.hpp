#pragma once
/// @file The modal (reduced-order) arm a builder may project its FE arm on, and how the run
/// summary names the discretisation.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::models {

/// The modal arm: q = V η on the `hub` coordinates, the contact force's static shapes (Gᵀ)
/// and the `modes` lowest modes with the hub locked (analysis::craig_bampton_basis), the
/// system projected on it (analysis::project), plus modal damping ζ = `modal_ratio` on those
/// modes (analysis::modal_damping) when it is > 0. The hub coordinates keep their indices.
struct ModalArm {
  dae::MechanicalSystem system;
  Eigen::MatrixXd basis;  ///< V, n_full × n_reduced
};
[[nodiscard]] ModalArm modal_arm(const dae::MechanicalSystem& full, const std::vector<Eigen::Index>& hub, int modes,
                                 double modal_ratio);

/// "N = 64 elements" + ", reduced to 19 coordinates (16 modes)" + ", modal damping ratio 0.01"
/// as they apply, for the run summary.
[[nodiscard]] std::string describe_discretization(const std::string& elements, Eigen::Index reduced_coordinates,
                                                  int modes, double modal_ratio);

}  // namespace flexarm::models
