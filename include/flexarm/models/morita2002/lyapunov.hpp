#pragma once
/// @file Morita's Lyapunov function (19) as a trace column.
#include <Eigen/Core>

#include "flexarm/trace/columns.hpp"

namespace flexarm::models::morita2002 {

/// Weights of (19): V = k₁T_motor + k₂(T_arm + T_tip + V̄) + ½k₃(θ − θ_d)².
/// For PDS (51): k₁ = 1, k₂ = 1 + K_s, k₃ = K_p.
struct LyapunovWeights {
  double k1 = 1.0;
  double k2 = 1.0;
  double k3 = 0.0;
};

/// The column `lyapunov` [J] of `system`, an energy column (trace::Energy). V̄ =
/// ½(q − q_d)ᵀK(q − q_d) uses the FE static state q_d (which equals (16)–(17) at the nodes,
/// and between them, since cubic w_d and linear or quadratic φ_d lie in the element spaces);
/// T_motor = ½J_m θ̇² with θ = q[theta_index].
[[nodiscard]] trace::Column lyapunov_column(const dae::MechanicalSystem& system, Eigen::VectorXd q_desired,
                                            Eigen::Index theta_index, double motor_inertia, LyapunovWeights weights);

}  // namespace flexarm::models::morita2002
