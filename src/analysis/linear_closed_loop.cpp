#include "flexarm/analysis/linear_closed_loop.hpp"

#include <Eigen/Dense>

#include "flexarm/analysis/null_space.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

LinearClosedLoop::LinearClosedLoop(const dae::MechanicalSystem& system, const control::Controller& controller,
                                   const dae::OutputFilter& filter)
    : system_(system)
{
  if (controller.n_states() != 0) throw Error("LinearClosedLoop: the controller must be stateless");
  const Index n = system.n_dofs(), na = system.n_actuators();
  const Eigen::MatrixXd M(system.M), K(system.K), G(system.G);
  const Eigen::MatrixXd C = system.C.nonZeros() > 0 ? Eigen::MatrixXd(system.C) : Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd& B = system.B;

  // The controller's readings m = Pq q + Pv v + Pa a + Pu u, and its commands u = S c.
  const std::vector<std::string> names = controller.readings(), commanded = controller.actuators();
  const Index nk = Index(names.size()), nc = Index(commanded.size());
  Eigen::MatrixXd Pq = Eigen::MatrixXd::Zero(nk, n), Pv = Pq, Pa = Pq, Pu = Eigen::MatrixXd::Zero(nk, na);
  std::vector<bool> reads_multiplier(std::size_t(nk), false);
  for (Index k = 0; k < nk; ++k)
    for (const auto& term : system.reading(names[std::size_t(k)]).functional.terms) {
      switch (term.part) {
        case dae::Part::q: Pq(k, term.index) += term.coefficient; break;
        case dae::Part::v: Pv(k, term.index) += term.coefficient; break;
        case dae::Part::a: Pa(k, term.index) += term.coefficient; break;
        case dae::Part::input: Pu(k, term.index) += term.coefficient; break;
        case dae::Part::multiplier: reads_multiplier[std::size_t(k)] = true; break;
      }
    }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(na, nc);
  for (Index j = 0; j < nc; ++j) S(system.actuator(commanded[std::size_t(j)]), j) = 1.0;
  const Eigen::VectorXd zero_m = Eigen::VectorXd::Zero(nk), no_states(0);
  control::Linearization lin;
  lin.resize(nc, nk, 0);
  controller.linearize(0.0, zero_m, no_states, lin);
  const Eigen::MatrixXd& L = lin.command_by_reading;
  for (Index k = 0; k < nk; ++k)
    if (reads_multiplier[std::size_t(k)] && L.col(k).cwiseAbs().maxCoeff() > 0.0)
      throw Error("LinearClosedLoop: the controller reads a constraint multiplier (" + names[std::size_t(k)] +
                  "), which this reduction eliminates");
  Eigen::VectorXd c0(nc);
  controller.command(0.0, zero_m, no_states, c0);

  // u = W S (c0 + L Pq q + L Pv v + L Pa a), W = (I − S L Pu)⁻¹.
  const Eigen::MatrixXd W = (Eigen::MatrixXd::Identity(na, na) - S * L * Pu).inverse();
  u0_ = W * S * c0;
  u_by_q_ = W * S * L * Pq;
  u_by_v_ = W * S * L * Pv;
  u_by_a_ = W * S * L * Pa;

  const Index m = G.rows();
  T_ = null_space(G);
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

  if (filter.bandwidth > 0.0) {
    // s̈ + √2 ω ṡ + ω² s = ω² f(z), with f affine in z: probe it column by column.
    const double w = filter.bandwidth;
    const dae::Functional& input = system.reading(filter.reading).functional;
    const double f0 = read(input, state(Eigen::VectorXd::Zero(2 * r)));
    Eigen::RowVectorXd c(2 * r);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(2 * r);
    for (Index i = 0; i < 2 * r; ++i) {
      e[i] = 1.0;
      c[i] = read(input, state(e)) - f0;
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

LinearClosedLoop::State LinearClosedLoop::state(const Eigen::VectorXd& full) const
{
  const Index r = T_.cols();
  const Eigen::VectorXd z = full.head(2 * r);
  const Eigen::VectorXd zdot = A_.topLeftCorner(2 * r, 2 * r) * z + b_.head(2 * r);
  State s;
  s.q = T_ * (to_xi_ * z.head(r));
  s.v = T_ * (to_xi_dot_ * z.tail(r));
  s.a = T_ * (to_xi_dot_ * zdot.tail(r));
  s.u = u0_ + u_by_q_ * s.q + u_by_v_ * s.v + u_by_a_ * s.a;
  const Eigen::MatrixXd G(system_.G);
  Eigen::VectorXd force = system_.M * s.a + system_.K * s.q - system_.B * s.u;
  if (system_.C.nonZeros() > 0) force += system_.C * s.v;
  s.lambda = (G * G.transpose()).ldlt().solve(G * force);
  s.filtered = full.size() > 2 * r ? full[2 * r] : 0.0;
  return s;
}

double LinearClosedLoop::read(const dae::Functional& f, const State& s)
{
  double value = 0.0;
  for (const auto& term : f.terms) {
    switch (term.part) {
      case dae::Part::q: value += term.coefficient * s.q[term.index]; break;
      case dae::Part::v: value += term.coefficient * s.v[term.index]; break;
      case dae::Part::a: value += term.coefficient * s.a[term.index]; break;
      case dae::Part::input: value += term.coefficient * s.u[term.index]; break;
      case dae::Part::multiplier: value += term.coefficient * s.lambda[term.index]; break;
    }
  }
  return value;
}

LinearClosedLoop::State LinearClosedLoop::from_rest(double t) const
{
  const Eigen::VectorXcd modal = coefficients_.array() * (lambda_.array() * t).exp();
  const Eigen::VectorXd z = z_inf_ + (V_ * modal).real();
  return state(z);
}

LinearClosedLoop::State LinearClosedLoop::equilibrium() const { return state(z_inf_); }

}  // namespace flexarm::analysis
