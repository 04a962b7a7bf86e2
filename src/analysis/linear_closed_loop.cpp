#include "flexarm/analysis/linear_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

  const Index m = G.rows();
  T_ = null_space(G);
  gram_.compute(G * G.transpose());
  const Index r = n - m;
  r_ = r;
  const Eigen::MatrixXd Ms = T_.transpose() * M * T_, Ks = T_.transpose() * K * T_;

  // Prescribed motions G q = g(t) as exosystem states w (ẇ = S_w w, g = C_g w): q = Tξ + Q_w w
  // with a particular solution G Q_w = C_g, v = Tξ̇ + V_w w, a = Tξ̈ + A_w w.
  std::vector<dae::Exosystem> exo;
  std::vector<Index> exo_row;
  for (std::size_t k = 0; k < system.motions.size(); ++k) {
    if (!system.motions[k]) continue;
    dae::Exosystem e;
    if (!system.motions[k]->exosystem(e))
      throw Error("LinearClosedLoop: the motion " + system.motions[k]->describe() +
                  " has no linear generator (exosystem); use IDA");
    if (e.c.cwiseAbs().maxCoeff() == 0.0) continue;  // g = 0: a locked coordinate
    exo.push_back(e);
    exo_row.push_back(Index(k));
  }
  nw_ = 0;
  for (const auto& e : exo) nw_ += e.S.rows();
  const Index nw = nw_;
  Eigen::MatrixXd Sw = Eigen::MatrixXd::Zero(nw, nw), Cg = Eigen::MatrixXd::Zero(m, nw);
  w0_ = Eigen::VectorXd::Zero(nw);
  for (std::size_t j = 0, at = 0; j < exo.size(); at += std::size_t(exo[j].S.rows()), ++j) {
    const Index size = exo[j].S.rows(), first = Index(at);
    Sw.block(first, first, size, size) = exo[j].S;
    Cg.block(exo_row[j], first, 1, size) = exo[j].c;
    w0_.segment(first, size) = exo[j].w0;
  }
  // The particular solution is the (nearly) static one, argmin ½qᵀ(K + cM)q s.t. Gq = g with
  // c = 1e-8 ‖K‖/‖M‖: its elastic forces are the physical ones. (The least-squares Gᵀ(GGᵀ)⁻¹g
  // displaces the contact dof alone, K Q_w is then ~1e9 N per radian, and the matrix
  // exponential's scaling to that norm costs the exosystem 7 digits: measured.)
  Eigen::MatrixXd Qw = Eigen::MatrixXd::Zero(n, nw);
  if (nw > 0) {
    const double c = 1e-8 * K.norm() / M.norm();
    Eigen::MatrixXd saddle = Eigen::MatrixXd::Zero(n + m, n + m);
    saddle.topLeftCorner(n, n) = K + c * M;
    saddle.topRightCorner(n, m) = G.transpose();
    saddle.bottomLeftCorner(m, n) = G;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + m, nw);
    rhs.bottomRows(m) = Cg;
    Qw = saddle.partialPivLu().solve(rhs).topRows(n);
    Qw += G.transpose() * gram_.solve(Cg - G * Qw);  // G Q_w = C_g to round-off, not to cond(saddle)·ε
  }
  const Eigen::MatrixXd Vw = Qw * Sw, Aw = Vw * Sw;  // n × 0 without motions

  // Modal coordinates of the open loop first: q = Tξ, ξ = Φη with TᵀKTΦ = TᵀMTΦΩ²,
  // ΦᵀTᵀMTΦ = I, so η̈ = B_η(u + d) − C_η η̇ − ΦᵀKΦ η − F_w w with ΦᵀKΦ ≈ Ω². A rigid mode's
  // row and column of ΦᵀKΦ are set to zero: on an arm that can turn about its contact point
  // (TᵀKT only semi-definite, the controller holds that mode) they would carry ε·ω_max² of
  // elastic energy, more than the controller's stiffness there (measured: 5e-7 of the contact
  // force). The elastic entries stay as computed: Ω² from the eigenvalues alone moved Morita's
  // 256-element arm by 4e-8 rad in θ.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modal(Ks, Ms);
  if (modal.info() != Eigen::Success) throw Error("LinearClosedLoop: the constrained modes failed");
  // Eigenvalues are known to about ε·ω_max² absolutely: below 100ε·ω_max² a mode is rigid as
  // far as double precision can tell, and zero is as good a value as the solver's.
  const double top = std::max(modal.eigenvalues().maxCoeff(), 0.0);
  const double rigid = 100 * std::numeric_limits<double>::epsilon() * top;
  if (!(top > 0.0) || modal.eigenvalues().minCoeff() < -1e-9 * top)
    throw Error("LinearClosedLoop: the constrained stiffness is not positive semi-definite");
  const Eigen::MatrixXd& Phi = modal.eigenvectors();
  const Eigen::VectorXd omega2 = modal.eigenvalues().unaryExpr([rigid](double e) { return e > rigid ? e : 0.0; });
  // ΦᵀKΦ as computed (its off-diagonal round-off matches Φ's), with the rigid modes' rows and
  // columns exactly zero.
  Eigen::MatrixXd Kphi = Phi.transpose() * Ks * Phi;
  for (Index i = 0; i < r; ++i)
    if (omega2[i] == 0.0) {
      Kphi.row(i).setZero();
      Kphi.col(i).setZero();
    }
  const Eigen::MatrixXd TPhi = T_ * Phi;
  const Eigen::MatrixXd Ceta = TPhi.transpose() * C * TPhi, Beta = TPhi.transpose() * B;
  const Eigen::MatrixXd Fw = TPhi.transpose() * (M * Aw + C * Vw + K * Qw);

  // The law u = S(c0 + L(Pq q + Pv v + Pa a + Pu(u + d))) solved together with the dynamics:
  // η̈ is eliminated first, so that a law that reads the hub's own reaction (M s̈ − F_s, which
  // cancels F_s exactly and leaves I − S L Pu singular) is as well posed as it is physically.
  // W = I − S L Pu − S L Pa TΦ B_η.
  const Eigen::MatrixXd SL = S * L;
  const Eigen::MatrixXd Pa_eta = SL * Pa * TPhi;
  const Eigen::MatrixXd W = Eigen::MatrixXd::Identity(na, na) - SL * Pu - Pa_eta * Beta;
  const Eigen::FullPivLU<Eigen::MatrixXd> Wlu(W);
  if (!Wlu.isInvertible())
    throw Error("LinearClosedLoop: the control law does not determine the actuator commands (an algebraic loop "
                "without a solution)");
  u0_ = Wlu.solve(S * c0);
  const Eigen::MatrixXd Uq = Wlu.solve(SL * Pq * TPhi - Pa_eta * Kphi);
  const Eigen::MatrixXd Uv = Wlu.solve(SL * Pv * TPhi - Pa_eta * Ceta);
  // (Eigen's triangular solve of a zero-column right-hand side binds a null reference: UBSan.)
  const Eigen::MatrixXd Uw = nw > 0 ? Eigen::MatrixXd(Wlu.solve(SL * (Pq * Qw + Pv * Vw + Pa * Aw) - Pa_eta * Fw))
                                    : Eigen::MatrixXd(na, 0);
  u_by_d_ = Wlu.solve(SL * Pu + Pa_eta * Beta);  // the readings see the applied input u + d
  const Eigen::MatrixXd Keta = Kphi - Beta * Uq;
  const Eigen::MatrixXd Deta = Ceta - Beta * Uv;

  // Energy coordinates z = (σ η, w, η̇) keep the first-order matrix nearly normal, so its
  // eigen-decomposition is accurate to ε·|λ|max (in ξ, ξ̇ it is not: entries span ω_max² ≈ 1e12
  // and the high modes' tiny real parts come out with the wrong sign); the control law is a
  // low-rank perturbation. σ = Ω, and on a rigid mode (any positive σ is exact there) the
  // square root of its closed-loop stiffness, which puts its energy on the others' footing.
  // The exosystem states w sit between the halves, so that q and v are maps of contiguous
  // segments of z (q_map, v_map).
  Eigen::VectorXd sigma(r);
  for (Index i = 0; i < r; ++i) sigma[i] = std::sqrt(omega2[i] > 0.0 ? omega2[i] : std::max(std::abs(Keta(i, i)), rigid));
  const Index nz = 2 * r + nw, z2 = r + nw;
  A_ = Eigen::MatrixXd::Zero(nz, nz);
  A_.block(0, z2, r, r) = sigma.asDiagonal();
  A_.block(z2, 0, r, r) = -Keta * sigma.cwiseInverse().asDiagonal();
  // z holds γw: the motion's forcing block is balanced against the elastic one (the matrix
  // exponential's scaling follows the largest block; an unbalanced forcing costs digits).
  const Eigen::MatrixXd forcing_w = -(Fw - Beta * Uw);
  const double elastic = A_.block(z2, 0, r, r).norm();
  const double gamma = nw > 0 && forcing_w.norm() > elastic && elastic > 0.0 ? forcing_w.norm() / elastic : 1.0;
  if (nw > 0) {
    A_.block(r, r, nw, nw) = Sw;
    A_.block(z2, r, r, nw) = forcing_w / gamma;
    w0_ *= gamma;
  }
  A_.block(z2, z2, r, r) = -Deta;
  b_ = Eigen::VectorXd::Zero(nz);
  b_.segment(z2, r) = Beta * u0_;
  E_ = Eigen::MatrixXd::Zero(nz, na);
  E_.middleRows(z2, r) = Beta * (Eigen::MatrixXd::Identity(na, na) + u_by_d_);
  q_by_z_ = Eigen::MatrixXd::Zero(n, r + nw);
  q_by_z_.leftCols(r) = TPhi * sigma.cwiseInverse().asDiagonal();
  v_by_z_ = Eigen::MatrixXd::Zero(n, nw + r);
  v_by_z_.rightCols(r) = TPhi;
  u_by_z_ = Eigen::MatrixXd::Zero(na, nz);
  u_by_z_.leftCols(r) = Uq * sigma.cwiseInverse().asDiagonal();
  u_by_z_.rightCols(r) = Uv;
  a_by_w_ = Eigen::MatrixXd::Zero(n, nw);
  if (nw > 0) {
    q_by_z_.rightCols(nw) = Qw / gamma;
    v_by_z_.leftCols(nw) = Vw / gamma;
    u_by_z_.middleCols(r, nw) = Uw / gamma;
    a_by_w_ = Aw / gamma;
  }

  if (filter.bandwidth > 0.0) {
    // s̈ + √2 ω ṡ + ω² s = ω² f(z, d), with f affine in (z, d): probe it column by column.
    const double w = filter.bandwidth;
    const dae::Functional& input = system.reading(filter.reading).functional;
    Eigen::VectorXd e = rest_mechanics(), d = Eigen::VectorXd::Zero(na);
    // Probed about z = 0 (f affine): the constant part at z = 0, then each unit column.
    e.setZero();
    filter_f0_ = read(input, state(e, d));
    filter_by_z_.resize(nz);
    for (Index i = 0; i < nz; ++i) {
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
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nz + 2, nz + 2);
    A.topLeftCorner(nz, nz) = A_;
    A(nz, nz + 1) = 1.0;
    A(nz + 1, nz) = -w * w;
    A(nz + 1, nz + 1) = -std::sqrt(2.0) * w;
    A.block(nz + 1, 0, 1, nz) = w * w * filter_by_z_;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(nz + 2);
    b.head(nz) = b_;
    b[nz + 1] = w * w * filter_f0_;
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(nz + 2, na);
    E.topRows(nz) = E_;
    E.row(nz + 1) = w * w * filter_by_d_;
    A_ = A;
    b_ = b;
    E_ = E;
    filtered_ = true;
  }
}

Eigen::VectorXd LinearClosedLoop::rest_mechanics() const
{
  Eigen::VectorXd z = Eigen::VectorXd::Zero(2 * r_ + nw_);
  if (nw_ > 0) z.segment(r_, nw_) = w0_;  // the motions at their start
  return z;
}

Eigen::VectorXd LinearClosedLoop::rest(const Eigen::VectorXd& d) const
{
  Eigen::VectorXd z = Eigen::VectorXd::Zero(A_.rows());
  z.head(2 * r_ + nw_) = rest_mechanics();
  if (filtered_) {  // at rest at the initial reading
    z[z.size() - 2] = filter_f0_ + filter_by_z_.dot(rest_mechanics()) + filter_by_d_.dot(d);
  }
  return z;
}

Eigen::VectorXd LinearClosedLoop::equilibrium(const Eigen::VectorXd& d) const
{
  if (nw_ > 0)
    throw ConfigError("a loop driven by a prescribed motion has no equilibrium: start from rest (initial.state: rest)");
  // One step of iterative refinement with the residual in long double: A spans the modes'
  // frequencies and the hub loops' (10⁵ to 1 rad/s), and a contact force is a small
  // difference of stiff positions, so the plain solve loses digits the refinement restores.
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A_);
  const Eigen::VectorXd f = b_ + E_ * d;
  Eigen::VectorXd z = -lu.solve(f);
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::VectorXd residual(z.size());
    for (Index i = 0; i < A_.rows(); ++i) {
      long double sum = f[i];
      for (Index j = 0; j < A_.cols(); ++j) sum += static_cast<long double>(A_(i, j)) * z[j];
      residual[i] = double(sum);
    }
    z -= lu.solve(residual);
  }
  return z;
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
  if (nw_ > 0) {  // the closed loop's own spectrum: A without the exosystem's rows and columns
    std::vector<Index> keep;
    for (Index i = 0; i < A_.rows(); ++i)
      if (i < r_ || i >= r_ + nw_) keep.push_back(i);
    Eigen::MatrixXd Ac(Index(keep.size()), Index(keep.size()));
    for (std::size_t i = 0; i < keep.size(); ++i)
      for (std::size_t j = 0; j < keep.size(); ++j) Ac(Index(i), Index(j)) = A_(keep[i], keep[j]);
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(Ac, false);
    if (eig.info() != Eigen::Success) throw Error("LinearClosedLoop: eigen-decomposition failed");
    lambda_ = eig.eigenvalues();
    decomposed_ = true;
    rcond_ = 0.0;  // from_rest does not apply to a driven loop
    return;
  }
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
  const Index r = r_, nw = nw_, nz = 2 * r + nw, z2 = r + nw;
  const Eigen::VectorXd z = full.head(nz);
  // Only η̈ (the rows of ż for η̇) is needed; the filter's rows do not feed the mechanics.
  const Eigen::VectorXd eta_ddot = A_.block(z2, 0, r, nz) * z + b_.segment(z2, r) + E_.middleRows(z2, r) * d;
  State s;
  s.q = q_by_z_ * z.head(r + nw);
  s.v = v_by_z_ * z.segment(r, nw + r);
  s.a = v_by_z_.rightCols(r) * eta_ddot;
  if (nw > 0) s.a += a_by_w_ * z.segment(r, nw);
  s.u = u0_ + u_by_z_ * z + u_by_d_ * d;
  s.d = d;
  Eigen::VectorXd force = system_.M * s.a + system_.K * s.q - system_.B * (s.u + d);
  if (system_.C.nonZeros() > 0) force += system_.C * s.v;
  s.lambda = gram_.solve(system_.G * force);
  s.filtered = full.size() > nz ? full[nz] : 0.0;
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

ClosedLoopSpectrum closed_loop_spectrum(const dae::MechanicalSystem& system, const control::Controller& controller,
                                        const dae::OutputFilter& filter)
{
  dae::MechanicalSystem homogeneous = system;
  homogeneous.motions.clear();
  const LinearClosedLoop loop(homogeneous, controller, filter);
  ClosedLoopSpectrum out;
  out.states = loop.size();
  out.abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& l : loop.eigenvalues()) {
    out.abscissa = std::max(out.abscissa, l.real());
    out.largest = std::max(out.largest, std::abs(l));
    if (l.imag() >= 0.0) out.eigenvalues.push_back(l);
  }
  std::sort(out.eigenvalues.begin(), out.eigenvalues.end(), [](auto a, auto b) {
    return a.imag() != b.imag() ? a.imag() < b.imag() : a.real() > b.real();
  });
  return out;
}

}  // namespace flexarm::analysis
