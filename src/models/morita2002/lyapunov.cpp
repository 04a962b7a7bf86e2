#include "flexarm/models/morita2002/lyapunov.hpp"

#include <utility>

namespace flexarm::models::morita2002 {

trace::Column lyapunov_column(const dae::MechanicalSystem& system, Eigen::VectorXd q_desired, Eigen::Index th,
                              double motor_inertia, LyapunovWeights w)
{
  // k₁T_motor + k₂(T − T_motor + V̄) + ½k₃(θ − θ_d)², T = ½vᵀMv, V̄ = ½(q − q_d)ᵀK(q − q_d).
  const Eigen::Index n = system.n_dofs();
  Eigen::SparseMatrix<double> theta_theta(n, n);
  theta_theta.insert(th, th) = 1.0;
  trace::Energy e;
  e.wq = w.k2 * system.K + w.k3 * theta_theta;
  e.wv = w.k2 * system.M + (w.k1 - w.k2) * motor_inertia * theta_theta;
  e.q_ref = std::move(q_desired);
  return trace::energy_column("lyapunov", "J", std::move(e));
}

}  // namespace flexarm::models::morita2002
