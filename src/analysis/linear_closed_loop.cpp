#include "flexarm/analysis/linear_closed_loop.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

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
  u_by_d_ = W * S * L * Pu;  // the readings see the applied input u + d

  const Index m = G.rows();
  T_ = null_space(G);
  gram_.compute(G * G.transpose());
  const Eigen::MatrixXd Mr = T_.transpose() * (M - B * u_by_a_) * T_;
  const Eigen::MatrixXd Dr = T_.transpose() * (C - B * u_by_v_) * T_;
  const Eigen::MatrixXd Kr = T_.transpose() * (K - B * u_by_q_) * T_;
  const Eigen::VectorXd fr = T_.transpose() * B * u0_;
  const Eigen::MatrixXd Er = T_.transpose() * B * (Eigen::MatrixXd::Identity(na, na) + u_by_d_);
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
  E_ = Eigen::MatrixXd::Zero(2 * r, na);
  E_.bottomRows(r) = Mlu.solve(Phi.transpose() * Er);
  q_by_z_ = T_ * (Phi * omega.cwiseInverse().asDiagonal());
  v_by_z_ = T_ * Phi;

  if (filter.bandwidth > 0.0) {
    // s̈ + √2 ω ṡ + ω² s = ω² f(z, d), with f affine in (z, d): probe it column by column.
    const double w = filter.bandwidth;
    const dae::Functional& input = system.reading(filter.reading).functional;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(2 * r), d = Eigen::VectorXd::Zero(na);
    filter_f0_ = read(input, state(e, d));
    filter_by_z_.resize(2 * r);
    for (Index i = 0; i < 2 * r; ++i) {
      e[i] = 1.0;
      filter_by_z_[i] = read(input, state(e, d)) - filter_f0_;
      e[i] = 0.0;
    }
    filter_by_d_.resize(na);
    for (Index j = 0; j < na; ++j) {
      d[j] = 1.0;
      filter_by_d_[j] = read(input, state(e, d)) - filter_f0_;
      d[j] = 0.0;
    }
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * r + 2, 2 * r + 2);
    A.topLeftCorner(2 * r, 2 * r) = A_;
    A(2 * r, 2 * r + 1) = 1.0;
    A(2 * r + 1, 2 * r) = -w * w;
    A(2 * r + 1, 2 * r + 1) = -std::sqrt(2.0) * w;
    A.block(2 * r + 1, 0, 1, 2 * r) = w * w * filter_by_z_;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * r + 2);
    b.head(2 * r) = b_;
    b[2 * r + 1] = w * w * filter_f0_;
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(2 * r + 2, na);
    E.topRows(2 * r) = E_;
    E.row(2 * r + 1) = w * w * filter_by_d_;
    A_ = A;
    b_ = b;
    E_ = E;
    filtered_ = true;
  }
}

Eigen::VectorXd LinearClosedLoop::rest(const Eigen::VectorXd& d) const
{
  Eigen::VectorXd z = Eigen::VectorXd::Zero(A_.rows());
  if (filtered_) z[z.size() - 2] = filter_f0_ + filter_by_d_.dot(d);  // at rest at the initial reading
  return z;
}

Eigen::VectorXd LinearClosedLoop::equilibrium(const Eigen::VectorXd& d) const
{
  return -A_.partialPivLu().solve(b_ + E_ * d);
}

LinearClosedLoop::Step LinearClosedLoop::step(double h) const
{
  const Index n = A_.rows(), m = 1 + E_.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = h * A_;
  augmented.block(0, n, n, 1) = h * b_;
  augmented.topRightCorner(n, m - 1) = h * E_;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

void LinearClosedLoop::decompose() const
{
  if (decomposed_) return;
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(E_.cols());
  z_inf_ = equilibrium(d);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A_);
  if (eig.info() != Eigen::Success) throw Error("LinearClosedLoop: eigen-decomposition failed");
  lambda_ = eig.eigenvalues();
  V_ = eig.eigenvectors();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(V_);
  decomposed_ = true;  // the eigenvalues stand; only from_rest needs a well-conditioned basis
  rcond_ = lu.rcond();
  coefficients_ = lu.solve((rest(d) - z_inf_).cast<std::complex<double>>());
}

const Eigen::VectorXcd& LinearClosedLoop::eigenvalues() const
{
  decompose();
  return lambda_;
}

LinearClosedLoop::State LinearClosedLoop::state(const Eigen::VectorXd& full, const Eigen::VectorXd& d) const
{
  const Index r = T_.cols();
  const Eigen::VectorXd z = full.head(2 * r);
  // Only η̈ (the lower half of ż) is needed; the filter's rows do not feed the mechanics.
  const Eigen::VectorXd eta_ddot = A_.block(r, 0, r, 2 * r) * z + b_.segment(r, r) + E_.middleRows(r, r) * d;
  State s;
  s.q = q_by_z_ * z.head(r);
  s.v = v_by_z_ * z.tail(r);
  s.a = v_by_z_ * eta_ddot;
  s.u = u0_ + u_by_q_ * s.q + u_by_v_ * s.v + u_by_a_ * s.a + u_by_d_ * d;
  s.d = d;
  Eigen::VectorXd force = system_.M * s.a + system_.K * s.q - system_.B * (s.u + d);
  if (system_.C.nonZeros() > 0) force += system_.C * s.v;
  s.lambda = gram_.solve(system_.G * force);
  s.filtered = full.size() > 2 * r ? full[2 * r] : 0.0;
  return s;
}

void LinearClosedLoop::to_dae(const Eigen::VectorXd& z, const Eigen::VectorXd& d, const dae::StateLayout& L,
                              Eigen::VectorXd& y, Eigen::VectorXd& yp) const
{
  if (L.n_states != 0 || L.n_q != system_.n_dofs() || (L.n_filter > 0) != filtered_)
    throw Error("LinearClosedLoop::to_dae: the DAE's layout does not match this closed loop");
  const State s = state(z, d);
  y = Eigen::VectorXd::Zero(L.size());
  yp = Eigen::VectorXd::Zero(L.size());
  y.segment(L.q(), L.n_q) = s.q;
  y.segment(L.v(), L.n_q) = s.v;
  y.segment(L.u(), L.n_inputs) = s.u;
  y.segment(L.lambda(), L.n_constraints) = s.lambda;
  yp.segment(L.q(), L.n_q) = s.v;
  yp.segment(L.v(), L.n_q) = s.a;
  if (filtered_) {
    const Index f = z.size() - 2;
    const Eigen::VectorXd zdot = A_.bottomRows(2) * z + b_.tail(2) + E_.bottomRows(2) * d;
    y.segment(L.s(), 2) = z.segment(f, 2);
    yp.segment(L.s(), 2) = zdot;
  }
}

double LinearClosedLoop::read(const dae::Functional& f, const State& s)
{
  return dae::evaluate(f, s.q, s.v, s.a, s.u + s.d, s.lambda);  // readings see the applied input
}

LinearClosedLoop::State LinearClosedLoop::from_rest(double t) const
{
  decompose();
  // A nearly defective A has a nearly singular eigenvector basis: then only step() is exact.
  if (!(rcond_ > 1e-12))
    throw Error("LinearClosedLoop::from_rest: the eigenvector basis is ill-conditioned (rcond " +
                std::to_string(rcond_) + "); propagate with step() instead");
  const Eigen::VectorXcd modal = coefficients_.array() * (lambda_.array() * t).exp();
  const Eigen::VectorXd z = z_inf_ + (V_ * modal).real();
  return state(z, Eigen::VectorXd::Zero(E_.cols()));
}

LinearClosedLoop::State LinearClosedLoop::equilibrium() const
{
  decompose();
  return state(z_inf_, Eigen::VectorXd::Zero(E_.cols()));
}

}  // namespace flexarm::analysis
