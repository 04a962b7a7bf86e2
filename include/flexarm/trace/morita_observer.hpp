#pragma once
/// @file Turns a DAE state of the Morita arm into a TraceRow.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "flexarm/assembly/morita_arm.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/trace/trace_row.hpp"

namespace flexarm::trace {

/// Weights of the Lyapunov function (19): V = k₁T_motor + k₂(T_arm + T_tip + V̄) + ½k₃(θ − θ_d)².
/// For PDS (51): k₁ = 1, k₂ = 1 + K_s, k₃ = K_p.
struct LyapunovWeights {
  double k1 = 1.0;
  double k2 = 1.0;
  double k3 = 0.0;
};

/// Evaluates every TraceRow column from (y, ẏ). V̄ = ½(q − q_d)ᵀK(q − q_d) uses the FE static
/// state q_d (which equals (16)–(17) at the nodes, and between them, since cubic w_d and
/// linear φ_d lie in the element spaces). The references must outlive the observer.
class MoritaObserver {
 public:
  MoritaObserver(const assembly::MoritaDiscretization& disc, const dae::ClosedLoopDae& dae,
                 Eigen::VectorXd q_desired, LyapunovWeights weights);

  [[nodiscard]] TraceRow row(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) const;

 private:
  const assembly::MoritaDiscretization& disc_;
  const dae::ClosedLoopDae& dae_;
  Eigen::VectorXd q_desired_;
  LyapunovWeights weights_;
};

}  // namespace flexarm::trace
