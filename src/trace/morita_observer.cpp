#include "flexarm/trace/morita_observer.hpp"

namespace flexarm::trace {

MoritaObserver::MoritaObserver(const assembly::MoritaDiscretization& disc, const dae::ClosedLoopDae& dae,
                               Eigen::VectorXd q_desired, LyapunovWeights weights)
    : disc_(disc), dae_(dae), q_desired_(std::move(q_desired)), weights_(weights)
{
}

TraceRow MoritaObserver::row(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) const
{
  const auto& L = dae_.layout();
  const auto& S = disc_.system;
  const Eigen::Index n = L.n_q, th = assembly::MoritaDofMap::theta;
  const auto q = y.segment(L.q(), n), v = y.segment(L.v(), n);
  const control::Measurement m = dae_.measure(y, yp);

  TraceRow r;
  r.t = t;
  r.theta = m.theta;
  r.theta_dot = m.theta_dot;
  r.tau = y[L.u() + Eigen::Index(control::Actuator::hub_torque)];
  r.tau_disturbance = dae_.disturbance().hub_torque;
  r.contact_force = m.contact_force;
  r.contact_force_filtered = dae_.filtered(y);
  r.root_moment = m.root_moment;
  r.root_moment_gauge = m.root_moment_gauge;
  r.root_moment_reaction = m.root_moment_reaction;
  r.torsion_moment = m.torsion_moment;
  r.w_tip = m.w_tip;
  r.phi_tip = m.phi_tip;
  const double length = disc_.dofs.length;
  r.constraint_residual = (S.G * q)[0] / length;
  r.velocity_residual = (S.G * v)[0] / length;

  const Eigen::VectorXd dq = q - q_desired_;
  const double kinetic = 0.5 * v.dot(S.M * v);
  const double motor = 0.5 * disc_.arm.motor_inertia * v[th] * v[th];
  const double strain = 0.5 * dq.dot(S.K * dq);
  const double dtheta = q[th] - q_desired_[th];
  r.lyapunov = weights_.k1 * motor + weights_.k2 * (kinetic - motor + strain) +
               0.5 * weights_.k3 * dtheta * dtheta;
  return r;
}

}  // namespace flexarm::trace
