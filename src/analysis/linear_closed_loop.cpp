#include "flexarm/analysis/linear_closed_loop.hpp"

#include <Eigen/Dense>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

using control::n_actuators;
using control::n_channels;
using Index = Eigen::Index;

LinearClosedLoop::LinearClosedLoop(const dae::MechanicalSystem& system, const control::Controller& controller,
                                   double filter_bandwidth)
    : system_(system)
{
  if (controller.n_states() != 0) throw Error("LinearClosedLoop: the controller must be stateless");
  const Index n = system.n_dofs(), nu = Index(n_actuators), nk = Index(n_channels);
  const Eigen::MatrixXd M(system.M), K(system.K), G(system.G);
  const Eigen::MatrixXd C = system.C.nonZeros() > 0 ? Eigen::MatrixXd(system.C) : Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd& B = system.B;

  // Channel matrices: m = Pq q + Pv v + Pa a + Pu u.
  Eigen::MatrixXd Pq = Eigen::MatrixXd::Zero(nk, n), Pv = Pq, Pa = Pq, Pu = Eigen::MatrixXd::Zero(nk, nu);
  for (Index k = 0; k < nk; ++k)
    for (const auto& term : system.channels[std::size_t(k)].terms) {
      switch (term.part) {
        case dae::Part::q: Pq(k, term.index) += term.coefficient; break;
        case dae::Part::v: Pv(k, term.index) += term.coefficient; break;
        case dae::Part::a: Pa(k, term.index) += term.coefficient; break;
        case dae::Part::input: Pu(k, term.index) += term.coefficient; break;
        case dae::Part::multiplier: break;  // checked below: the law must not read λ
      }
    }
  const control::Measurement zero;
  const Eigen::VectorXd no_states(0);
  const control::Linearization lin = controller.linearize(0.0, zero, no_states);
  const Eigen::MatrixXd& L = lin.command_by_measurement;
  for (Index k = 0; k < nk; ++k)
    for (const auto& term : system.channels[std::size_t(k)].terms)
      if (term.part == dae::Part::multiplier && L.col(k).cwiseAbs().maxCoeff() > 0.0)
        throw Error("LinearClosedLoop: the controller reads the contact force, which this reduction eliminates");
  const control::Command c0 = controller.command(0.0, zero, no_states);
  Eigen::VectorXd c0v(nu);
  for (Index a = 0; a < nu; ++a) c0v[a] = c0[control::Actuator(a)];

  // u = W (c0 + L Pq q + L Pv v + L Pa a), W = (I − L Pu)⁻¹.
  const Eigen::MatrixXd W = (Eigen::MatrixXd::Identity(nu, nu) - L * Pu).inverse();
  u0_ = W * c0v;
  u_by_q_ = W * L * Pq;
  u_by_v_ = W * L * Pv;
  u_by_a_ = W * L * Pa;

  const Index m = G.rows();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G.transpose());
  const Eigen::MatrixXd Q = qr.householderQ();
  T_ = Q.rightCols(n - m);
  const Eigen::MatrixXd Mr = T_.transpose() * (M - B * u_by_a_) * T_;
  const Eigen::MatrixXd Dr = T_.transpose() * (C - B * u_by_v_) * T_;
  const Eigen::MatrixXd Kr = T_.transpose() * (K - B * u_by_q_) * T_;
  const Eigen::VectorXd fr = T_.transpose() * B * u0_;
  const Index r = n - m;
  // Energy coordinates keep the first-order matrix nearly normal, so its eigen-decomposition
  // is accurate to ε·|λ|max (in ξ, ξ̇ it is not: entries span ω_max² ≈ 1e12 and the high modes'
  // tiny real parts come out with the wrong sign). Φ: the open-loop constrained modes,
  // TᵀKT Φ = TᵀMT Φ Ω², ΦᵀTᵀMTΦ = I (TᵀKT is definite: a rigid rotation violates the
  // contact); the control law is a low-rank perturbation. z = (Ω η, η̇), ξ = Φη.
  const Eigen::MatrixXd Ms = T_.transpose() * M * T_, Ks = T_.transpose() * K * T_;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modal(Ks, Ms);
  if (modal.info() != Eigen::Success || modal.eigenvalues().minCoeff() <= 0.0)
    throw Error("LinearClosedLoop: the constrained stiffness is not positive definite");
  const Eigen::MatrixXd& Phi = modal.eigenvectors();
  const Eigen::VectorXd omega = modal.eigenvalues().cwiseSqrt();
  const Eigen::MatrixXd Mh = Phi.transpose() * Mr * Phi, Dh = Phi.transpose() * Dr * Phi;
  const Eigen::MatrixXd Kh = Phi.transpose() * Kr * Phi;
  const Eigen::PartialPivLU<Eigen::MatrixXd> Mlu(Mh);
  A_ = Eigen::MatrixXd::Zero(2 * r, 2 * r);
  A_.topRightCorner(r, r) = omega.asDiagonal();
  A_.bottomLeftCorner(r, r) = -Mlu.solve(Kh * omega.cwiseInverse().asDiagonal());
  A_.bottomRightCorner(r, r) = -Mlu.solve(Dh);
  b_ = Eigen::VectorXd::Zero(2 * r);
  b_.tail(r) = Mlu.solve(Phi.transpose() * fr);
  to_xi_ = Phi * omega.cwiseInverse().asDiagonal();
  to_xi_dot_ = Phi;
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(2 * r);

  if (filter_bandwidth > 0.0) {
    // s̈ + √2 ω ṡ + ω² s = ω² f(z), with f affine in z: probe it column by column.
    const double w = filter_bandwidth;
    const double f0 = sample(Eigen::VectorXd::Zero(2 * r)).contact_force;
    Eigen::RowVectorXd c(2 * r);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(2 * r);
    for (Index i = 0; i < 2 * r; ++i) {
      e[i] = 1.0;
      c[i] = sample(e).contact_force - f0;
      e[i] = 0.0;
    }
    Eigen::MatrixXd A(2 * r + 2, 2 * r + 2);
    A.setZero();
    A.topLeftCorner(2 * r, 2 * r) = A_;
    A(2 * r, 2 * r + 1) = 1.0;
    A(2 * r + 1, 2 * r) = -w * w;
    A(2 * r + 1, 2 * r + 1) = -std::sqrt(2.0) * w;
    A.block(2 * r + 1, 0, 1, 2 * r) = w * w * c;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * r + 2);
    b.head(2 * r) = b_;
    b[2 * r + 1] = w * w * f0;
    A_ = A;
    b_ = b;
    z0.conservativeResize(2 * r + 2);
    z0[2 * r] = f0;  // the filter starts at rest at the initial reading (z(0) = 0)
    z0[2 * r + 1] = 0.0;
  }
  z_inf_ = -A_.partialPivLu().solve(b_);

  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A_);
  if (eig.info() != Eigen::Success) throw Error("LinearClosedLoop: eigen-decomposition failed");
  lambda_ = eig.eigenvalues();
  V_ = eig.eigenvectors();
  coefficients_ = V_.partialPivLu().solve((z0 - z_inf_).cast<std::complex<double>>());
}

LinearClosedLoop::Sample LinearClosedLoop::sample(const Eigen::VectorXd& state) const
{
  const Index r = T_.cols();
  const Eigen::VectorXd z = state.head(2 * r);
  const Eigen::VectorXd zdot = A_.topLeftCorner(2 * r, 2 * r) * z + b_.head(2 * r);
  const Eigen::VectorXd q = T_ * (to_xi_ * z.head(r)), v = T_ * (to_xi_dot_ * z.tail(r));
  const Eigen::VectorXd a = T_ * (to_xi_dot_ * zdot.tail(r));
  const Eigen::VectorXd u = u0_ + u_by_q_ * q + u_by_v_ * v + u_by_a_ * a;
  const Eigen::MatrixXd G(system_.G);
  Eigen::VectorXd force = system_.M * a + system_.K * q - system_.B * u;
  if (system_.C.nonZeros() > 0) force += system_.C * v;
  const Eigen::VectorXd lambda = (G * G.transpose()).ldlt().solve(G * force);
  Sample s;
  for (const auto& term : system_.channel(control::Channel::theta).terms)
    if (term.part == dae::Part::q) s.theta += term.coefficient * q[term.index];
  s.contact_force = -lambda[0];
  s.hub_torque = u[Index(control::Actuator::hub_torque)];
  s.contact_force_filtered = state.size() > 2 * r ? state[2 * r] : 0.0;
  return s;
}

LinearClosedLoop::Sample LinearClosedLoop::from_rest(double t) const
{
  const Eigen::VectorXcd modal = coefficients_.array() * (lambda_.array() * t).exp();
  const Eigen::VectorXd z = z_inf_ + (V_ * modal).real();
  return sample(z);
}

LinearClosedLoop::Sample LinearClosedLoop::equilibrium() const { return sample(z_inf_); }

}  // namespace flexarm::analysis
