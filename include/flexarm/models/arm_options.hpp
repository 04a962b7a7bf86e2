#pragma once
/// @file What every arm model shares beyond its FE assembly: structural damping on the elastic
/// coordinates, and the modal (reduced-order) arm the builder may project on.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flexarm/assembly/scatter.hpp"
#include "flexarm/dae/mechanical_system.hpp"

namespace flexarm::models {

/// The Timoshenko element (fe/timoshenko_beam.hpp): `exact`, interdependent interpolation with
/// the exact static stiffness (static nodal values exact for any N), or `linear`, linear w and
/// section rotation with one-point shear integration (errors O(h²)).
enum class TimoshenkoVariant { exact, linear };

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

/// printf of one number, for messages.
[[nodiscard]] std::string format_number(const char* fmt, double value);

}  // namespace flexarm::models
