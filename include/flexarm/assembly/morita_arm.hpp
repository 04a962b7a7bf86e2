#pragma once
/// @file Finite-element discretisation of the Morita arm into a dae::MechanicalSystem.
#include "flexarm/dae/mechanical_system.hpp"
#include "flexarm/model/morita_arm.hpp"

namespace flexarm::assembly {

/// Where each unknown lives in q. Nodes 0..N at r_i = iL/N; node 0 is clamped
/// (w = w' = φ = 0). q = [θ, (w_i, w'_i, φ_i) for i = 1..N]: interleaving keeps the
/// beam part banded, θ couples to every bending dof through the mass.
struct MoritaDofMap {
  int n_elements = 0;
  double length = 0.0;

  static constexpr Eigen::Index theta = 0;
  [[nodiscard]] Eigen::Index n_dofs() const { return 1 + 3 * Eigen::Index(n_elements); }
  [[nodiscard]] Eigen::Index w(int node) const { return node == 0 ? -1 : 1 + 3 * Eigen::Index(node - 1); }
  [[nodiscard]] Eigen::Index slope(int node) const { return node == 0 ? -1 : w(node) + 1; }
  [[nodiscard]] Eigen::Index phi(int node) const { return node == 0 ? -1 : w(node) + 2; }
  [[nodiscard]] double element_length() const { return length / n_elements; }
  [[nodiscard]] double node_position(int node) const { return length * node / n_elements; }
};

/// Which reading feeds the controller's Measurement::root_moment.
enum class RootMomentSensor {
  strain_gauge,         ///< EI w_h''(r_g) from the shape functions at gauge_position
  consistent_reaction,  ///< τ − J_m θ̈: the load the discrete arm exerts on the motor
};

struct MoritaSensors {
  RootMomentSensor root_moment = RootMomentSensor::consistent_reaction;
  double gauge_position = 0.0;  ///< r_g [m], 0 ≤ r_g ≤ L
};

struct MoritaDiscretization {
  model::MoritaArm arm;
  MoritaDofMap dofs;
  dae::MechanicalSystem system;
};

/// Galerkin projection of the energies (5)–(6) on N Hermite bending and N linear torsion
/// elements: M is the exact mass of T (motor, arm with its rigid–flexible coupling
/// −∫ρ r N dr, tip body), K of the strain energy, B the motor torque, G the contact row
/// Lθ − w_E − l_zφ_E. Cost and storage are linear in N.
[[nodiscard]] MoritaDiscretization assemble_morita(const model::MoritaArm& arm, int n_elements,
                                                   const MoritaSensors& sensors = {});

}  // namespace flexarm::assembly
