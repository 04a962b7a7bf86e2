#include "flexarm/models/morita2002/lyapunov.hpp"

#include <utility>

namespace flexarm::models::morita2002 {

trace::Column lyapunov_column(Eigen::VectorXd q_desired, Eigen::Index th, double motor_inertia, LyapunovWeights w)
{
  return {"lyapunov", "J",
          [qd = std::move(q_desired), th, motor_inertia, w](const dae::ClosedLoopDae& dae, const Eigen::VectorXd& y,
                                                            const Eigen::VectorXd&) {
            const auto& L = dae.layout();
            const auto& S = dae.system();
            const auto q = y.segment(L.q(), L.n_q), v = y.segment(L.v(), L.n_q);
            const Eigen::VectorXd dq = q - qd;
            const double kinetic = 0.5 * v.dot(S.M * v);
            const double motor = 0.5 * motor_inertia * v[th] * v[th];
            const double strain = 0.5 * dq.dot(S.K * dq);
            const double dtheta = q[th] - qd[th];
            return w.k1 * motor + w.k2 * (kinetic - motor + strain) + 0.5 * w.k3 * dtheta * dtheta;
          }};
}

}  // namespace flexarm::models::morita2002
