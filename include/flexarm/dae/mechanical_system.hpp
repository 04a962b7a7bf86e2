#pragma once
/// @file A discretised, linear, constrained mechanical model: the DAE's input.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flexarm/control/measurement.hpp"

namespace flexarm::dae {

/// Which part of the extended state a Functional term reads.
enum class Part {
  q,          ///< generalised coordinates
  v,          ///< generalised velocities
  a,          ///< generalised accelerations v̇
  input,      ///< applied actuator input u + disturbance, by actuator index
  multiplier  ///< constraint multiplier λ
};

/// A linear functional of (q, v, v̇, applied input, λ): how a sensor reads the state.
struct Functional {
  struct Term {
    Part part;
    Eigen::Index index;
    double coefficient;
  };
  std::vector<Term> terms;  ///< empty: the model has no such channel (reads 0)

  Functional& add(Part part, Eigen::Index index, double coefficient)
  {
    terms.push_back({part, index, coefficient});
    return *this;
  }
};

/// M q̈ + C q̇ + K q = B u + Gᵀλ,  G q = 0, with the sensor channels a controller may read.
/// The columns of B are the model's actuators (control::Actuator order); G has one row per
/// bilateral constraint, λ its multipliers.
struct MechanicalSystem {
  using Sparse = Eigen::SparseMatrix<double>;
  Sparse M;           ///< mass, symmetric positive definite
  Sparse C;           ///< damping (may be empty: no structural damping)
  Sparse K;           ///< stiffness, symmetric positive semi-definite
  Eigen::MatrixXd B;  ///< n × n_actuators input map
  Sparse G;           ///< n_constraints × n
  std::array<Functional, control::n_channels> channels;  ///< by control::Channel

  [[nodiscard]] Eigen::Index n_dofs() const { return M.rows(); }
  [[nodiscard]] Eigen::Index n_constraints() const { return G.rows(); }
  [[nodiscard]] Eigen::Index n_actuators() const { return B.cols(); }
  [[nodiscard]] const Functional& channel(control::Channel c) const
  {
    return channels[static_cast<std::size_t>(c)];
  }
};

}  // namespace flexarm::dae
