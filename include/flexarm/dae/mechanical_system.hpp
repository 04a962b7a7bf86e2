#pragma once
/// @file A discretised, linear, constrained mechanical model: the DAE's input.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flexarm/dae/motion.hpp"
#include "flexarm/dae/reading.hpp"

namespace flexarm::dae {

/// An actuator a model declares: one column of the input map B.
struct Actuator {
  std::string name;  ///< e.g. "hub_torque"
  std::string unit;  ///< e.g. "N·m"
};

/// M q̈ + C q̇ + K q = B u + Gᵀλ,  G q = g(t), with the readings and actuators the model declares.
/// Column j of B is actuators[j]; G has one row per bilateral constraint, λ its multipliers;
/// g is zero but for rows with a prescribed motion (a hub coordinate following a time
/// history: its multiplier is the force or torque that imposes it).
/// Controllers, disturbances, traces and analyses refer to readings and actuators by name.
struct MechanicalSystem {
  using Sparse = Eigen::SparseMatrix<double>;
  Sparse M;                         ///< mass, symmetric positive definite
  Sparse C;                         ///< damping (may be empty: no structural damping)
  Sparse K;                         ///< stiffness, symmetric positive semi-definite
  Eigen::MatrixXd B;                ///< n × n_actuators input map
  Sparse G;                         ///< n_constraints × n
  std::vector<Actuator> actuators;  ///< one per column of B
  std::vector<Reading> readings;    ///< what sensors (and traces) can read
  /// Empty, or one per constraint row: g_k(t) of that row (nullptr: g_k = 0).
  std::vector<MotionPtr> motions;
  /// The row of G that holds the tip on the surface (its multiplier is minus the contact
  /// force), −1: none. A unilateral contact (dae/contact.hpp) opens and closes this row.
  Eigen::Index contact_row = -1;
  /// A coordinate whose unit change moves the arm rigidly, undeformed, toward the surface
  /// with no other constraint row involved (a free motor, else a free slider), −1: none. An
  /// initial gap or approach velocity is set on it.
  Eigen::Index approach_coordinate = -1;

  /// True when some constraint row follows a motion (G q = g(t) with g not all zero); a
  /// locked coordinate (g ≡ 0) is not one.
  [[nodiscard]] bool has_motions() const
  {
    for (const auto& m : motions)
      if (m && !m->holds()) return true;
    return false;
  }

  [[nodiscard]] Eigen::Index n_dofs() const { return M.rows(); }
  [[nodiscard]] Eigen::Index n_constraints() const { return G.rows(); }
  [[nodiscard]] Eigen::Index n_actuators() const { return B.cols(); }

  /// Index into readings, or −1.
  [[nodiscard]] Eigen::Index find_reading(const std::string& name) const
  {
    for (std::size_t k = 0; k < readings.size(); ++k)
      if (readings[k].name == name) return Eigen::Index(k);
    return -1;
  }
  /// Index into actuators (a column of B), or −1.
  [[nodiscard]] Eigen::Index find_actuator(const std::string& name) const
  {
    for (std::size_t k = 0; k < actuators.size(); ++k)
      if (actuators[k].name == name) return Eigen::Index(k);
    return -1;
  }
  /// The reading called `name`; throws ConfigError listing the declared ones if there is none.
  [[nodiscard]] const Reading& reading(const std::string& name) const;
  /// Index of the actuator called `name`; throws ConfigError listing the declared ones.
  [[nodiscard]] Eigen::Index actuator(const std::string& name) const;
};

}  // namespace flexarm::dae
