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
  if (modal.info() != Eigen::Success || !modal.eigenvectors().allFinite())
    throw NumericalError("the closed loop: the eigensolver of the constrained arm failed");
  // Eigenvalues are known to about ε·ω_max² absolutely: below 100ε·ω_max² a mode is rigid as
  // far as double precision can tell, and zero is as good a value as the solver's.
  const double top = std::max(modal.eigenvalues().maxCoeff(), 0.0);
  const double rigid = 100 * std::numeric_limits<double>::epsilon() * top;
  if (!(top > 0.0) || modal.eigenvalues().minCoeff() < -1e-9 * top)
    throw NumericalError(
        "the closed loop: the constrained stiffness is not positive semi-definite to double precision");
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
  for (Index i = 0; i < r; ++i)
    sigma[i] = std::sqrt(omega2[i] > 0.0 ? omega2[i] : std::max(std::abs(Keta(i, i)), rigid));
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

  nz_ = nz;
  if (filter.bandwidth > 0.0) {
    // The instrument s̈ + √2 ω ṡ + ω² s = ω² f reads f = f0 + c z + g d, affine in (z, d):
    // probe it column by column about z = 0. Its states are x = (s, ṡ/ω), so that the block
    // ẋ = ω (F̂ x + (0, f)), F̂ = [0 1; −1 −√2], grows like ω and not ω².
    omega_ = filter.bandwidth;
    const dae::Functional& input = system.reading(filter.reading).functional;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(nz), d = Eigen::VectorXd::Zero(na);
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
    filtered_ = true;
  }
}

Eigen::VectorXd LinearClosedLoop::rest_mechanics() const
{
  Eigen::VectorXd z = Eigen::VectorXd::Zero(2 * r_ + nw_);
  if (nw_ > 0) z.segment(r_, nw_) = w0_;  // the motions at their start
  return z;
}

double LinearClosedLoop::filter_input(const Eigen::VectorXd& z, const Eigen::VectorXd& d) const
{
  return filter_f0_ + filter_by_z_.dot(z.head(nz_)) + filter_by_d_.dot(d);
}

Eigen::VectorXd LinearClosedLoop::rest(const Eigen::VectorXd& d) const
{
  Eigen::VectorXd z = Eigen::VectorXd::Zero(size());
  z.head(nz_) = rest_mechanics();
  if (filtered_) z[nz_] = filter_input(z, d);  // at rest at the initial reading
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
  Eigen::VectorXd z = Eigen::VectorXd::Zero(size());
  z.head(nz_) = -lu.solve(f);
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::VectorXd residual(nz_);
    for (Index i = 0; i < nz_; ++i) {
      long double sum = f[i];
      for (Index j = 0; j < nz_; ++j) sum += static_cast<long double>(A_(i, j)) * z[j];
      residual[i] = double(sum);
    }
    z.head(nz_) -= lu.solve(residual);
  }
  if (filtered_) z[nz_] = filter_input(z, d);  // the instrument at rest at the static reading
  return z;
}

Eigen::VectorXd LinearClosedLoop::rate(const Eigen::VectorXd& z, const Eigen::VectorXd& d) const
{
  Eigen::VectorXd zdot(size());
  zdot.head(nz_) = A_ * z.head(nz_) + (b_ + E_ * d);
  if (filtered_) {
    const double x1 = z[nz_], x2 = z[nz_ + 1];
    zdot[nz_] = omega_ * x2;
    zdot[nz_ + 1] = omega_ * (filter_input(z, d) - x1 - dae::OutputFilter::two_zeta() * x2);
  }
  return zdot;
}

double LinearClosedLoop::roundoff_drift(double horizon) const
{
  return std::numeric_limits<double>::epsilon() * A_.cwiseAbs().colwise().sum().maxCoeff() * horizon;
}

void LinearClosedLoop::nudge(Eigen::VectorXd& z, double delta, const Eigen::VectorXd& d) const
{
  const Eigen::VectorXd zdot = rate(z, d);
  z.head(nz_) += delta * zdot.head(nz_);
  // ẋ = ω(…) carries ω times the round-off of x₂ = ṡ/ω: only a slow filter may take it.
  if (filtered_ && omega_ * std::abs(delta) <= 1e-8) z.tail(2) += delta * zdot.tail(2);
}

Eigen::MatrixXd LinearClosedLoop::system_matrix() const
{
  if (!filtered_) return A_;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(size(), size());
  A.topLeftCorner(nz_, nz_) = A_;
  A(nz_, nz_ + 1) = omega_;
  A(nz_ + 1, nz_) = -omega_;
  A(nz_ + 1, nz_ + 1) = -dae::OutputFilter::two_zeta() * omega_;
  A.block(nz_ + 1, 0, 1, nz_) = omega_ * filter_by_z_;
  return A;
}

Eigen::VectorXd LinearClosedLoop::forcing(const Eigen::VectorXd& d) const
{
  return rate(Eigen::VectorXd::Zero(size()), d);
}

namespace {

/// l·e^{N} for a few rows l and ‖N‖₁ ≲ 3, by the Taylor series (terms until they stop
/// counting).
Eigen::MatrixXd rows_times_exp(const Eigen::MatrixXd& l, const Eigen::MatrixXd& N)
{
  Eigen::MatrixXd sum = l, term = l;
  for (int k = 1; k <= 60; ++k) {
    term = term * N / double(k);
    sum += term;
    if (term.cwiseAbs().maxCoeff() <= 0x1p-60 * sum.cwiseAbs().maxCoeff()) break;
  }
  return sum;
}

/// The level s of Eigen's scaling and squaring of a matrix with 1-norm `norm`: e^{N} is its
/// Padé approximant at N/2^s, squared s times (MatrixExponential.h's rule, so that
/// (2^{−s}N).exp() squared s times is bit for bit N.exp()).
int eigen_squarings(double norm)
{
  if (norm < 2.097847961257068) return 0;
  int s = 0;
  std::frexp(norm / 5.371920351148152, &s);
  return std::max(s, 0);
}

}  // namespace

LinearClosedLoop::Step LinearClosedLoop::step(double h) const
{
  const Index n = nz_, m = 1 + E_.cols(), nm = n + m;
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(nm, nm);
  augmented.topLeftCorner(n, n) = h * A_;
  augmented.block(0, n, n, 1) = h * b_;
  augmented.topRightCorner(n, m - 1) = h * E_;
  if (!filtered_) {
    const Eigen::MatrixXd e = augmented.exp();
    return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
  }
  // With the instrument, e^{[N 0; K F]} = [e^N 0; X e^F] (N the mechanics above, K its input
  // row, F its own block, all times h). One exponential of the whole matrix would scale and
  // square the mechanics as often as the instrument's ωh asks, and an instrument much faster
  // than the arm then spoils the arm (measured: ω = 1e8 rad/s moved θ(0.2 s) from 0.088 to
  // 0.025 rad). Here e^N is the mechanics' own exponential, untouched by the instrument, and
  // the instrument's rows follow the squaring from a level fine enough for both blocks:
  // X ← X e^N + e^F X, e^F ← (e^F)², with e^N at the finer levels applied to X by its series.
  const int sN = eigen_squarings(augmented.cwiseAbs().colwise().sum().maxCoeff());
  const double wh = omega_ * h;
  const Eigen::Matrix2d Fhat{{0.0, 1.0}, {-1.0, -dae::OutputFilter::two_zeta()}};
  Eigen::RowVectorXd input = Eigen::RowVectorXd::Zero(nm);  // f = input · (z, 1, d)
  input.head(n) = filter_by_z_;
  input[n] = filter_f0_;
  input.tail(m - 1) = filter_by_d_;
  // The finest level: both ‖N/2^s‖₁ and ‖F/2^s‖₁ at most 1/2, where the rows [X Φ_F] of the
  // whole exponential are a short series.
  int s = sN;
  const double normN = augmented.cwiseAbs().colwise().sum().maxCoeff(),
               normF = (1.0 + dae::OutputFilter::two_zeta()) * wh;
  while (std::ldexp(std::max(normN, normF), -s) > 0.5) ++s;
  const double tau = std::ldexp(1.0, -s);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, nm), xterm = X;
  Eigen::Matrix2d Phi = Eigen::Matrix2d::Identity(), yterm = Phi;
  for (int k = 1; k <= 60; ++k) {
    xterm = (xterm * augmented * tau + yterm.col(1) * input * (wh * tau)) / double(k);
    yterm = yterm * Fhat * (wh * tau) / double(k);
    X += xterm;
    Phi += yterm;
    if (xterm.cwiseAbs().maxCoeff() <= 0x1p-60 * X.cwiseAbs().maxCoeff() &&
        yterm.cwiseAbs().maxCoeff() <= 0x1p-60 * Phi.cwiseAbs().maxCoeff())
      break;
  }
  Eigen::MatrixXd E = (std::ldexp(1.0, -sN) * augmented).exp();  // e^{N/2^sN}: Eigen's own Padé
  for (int level = s - 1; level >= 0; --level) {
    const Eigen::MatrixXd Xe = level + 1 > sN ? rows_times_exp(X, std::ldexp(1.0, -(level + 1)) * augmented)
                                              : Eigen::MatrixXd(X * E);
    X = Xe + Phi * X;
    Phi = Phi * Phi;
    if (level + 1 <= sN) E *= E;  // now e^{N/2^level}
  }
  Step out;
  out.phi = Eigen::MatrixXd::Zero(n + 2, n + 2);
  out.phi.topLeftCorner(n, n) = E.topLeftCorner(n, n);
  out.phi.bottomLeftCorner(2, n) = X.leftCols(n);
  out.phi.bottomRightCorner(2, 2) = Phi;
  out.gamma = Eigen::MatrixXd::Zero(n + 2, m);
  out.gamma.topRows(n) = E.topRightCorner(n, m);
  out.gamma.bottomRows(2) = X.rightCols(m);
  return out;
}

void LinearClosedLoop::decompose() const
{
  if (decomposed_) return;
  // The instrument's poles are ω(−1 ± i)/√2, exactly; an eigenvector (v, u) of the whole
  // matrix over a mechanical one (λ, v) has (λ − ωF̂) u = ω (0, c v).
  const std::complex<double> pole = dae::OutputFilter::pole(omega_);
  auto with_instrument = [&](const Eigen::VectorXcd& mechanical) {
    if (!filtered_) return mechanical;
    Eigen::VectorXcd all(mechanical.size() + 2);
    all << mechanical, pole, std::conj(pole);
    return all;
  };
  if (nw_ > 0) {  // the closed loop's own spectrum: A without the exosystem's rows and columns
    std::vector<Index> keep;
    for (Index i = 0; i < A_.rows(); ++i)
      if (i < r_ || i >= r_ + nw_) keep.push_back(i);
    Eigen::MatrixXd Ac(Index(keep.size()), Index(keep.size()));
    for (std::size_t i = 0; i < keep.size(); ++i)
      for (std::size_t j = 0; j < keep.size(); ++j) Ac(Index(i), Index(j)) = A_(keep[i], keep[j]);
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(Ac, false);
    if (eig.info() != Eigen::Success) throw NumericalError("the closed loop's eigen-decomposition failed");
    lambda_ = with_instrument(eig.eigenvalues());
    errors_ = Eigen::VectorXd::Constant(lambda_.size(), std::numeric_limits<double>::infinity());
    if (filtered_) errors_.tail(2).setZero();
    decomposed_ = true;
    rcond_ = 0.0;  // from_rest does not apply to a driven loop
    return;
  }
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(E_.cols());
  z_inf_ = equilibrium(d);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A_);
  if (eig.info() != Eigen::Success) throw NumericalError("the closed loop's eigen-decomposition failed");
  lambda_ = with_instrument(eig.eigenvalues());
  V_ = Eigen::MatrixXcd::Zero(size(), size());
  V_.topLeftCorner(nz_, nz_) = eig.eigenvectors();
  if (filtered_) {
    for (Index i = 0; i < nz_; ++i) {  // u = (1, λ/ω) c v / (1 + √2 λ/ω + (λ/ω)²)
      const std::complex<double> l = lambda_[i] / omega_,
                                 cv = filter_by_z_.cast<std::complex<double>>().dot(V_.col(i).head(nz_));
      const std::complex<double> u1 = cv / (1.0 + dae::OutputFilter::two_zeta() * l + l * l);
      V_(nz_, i) = u1;
      V_(nz_ + 1, i) = l * u1;
    }
    for (Index j = 0; j < 2; ++j) {  // F̂ w = (p/ω) w: w = (1, p/ω)
      V_(nz_, nz_ + j) = 1.0;
      V_(nz_ + 1, nz_ + j) = lambda_[nz_ + j] / omega_;
    }
  }
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(V_);
  decomposed_ = true;  // the eigenvalues stand; only from_rest needs a well-conditioned basis
  rcond_ = lu.rcond();
  coefficients_ = lu.solve((rest(d) - z_inf_).cast<std::complex<double>>());
  // The rows of V⁻¹ are the left eigenvectors scaled to yᴴx = 1 (the mechanical ones are
  // zero on the filter's states), so each condition is ‖x‖‖y‖ over the mechanics.
  const Eigen::MatrixXcd left = lu.inverse();
  // The eigensolver's backward error, with margin: a random perturbation of ε‖A‖_F and the
  // two solves' own round-off moved eigenvalues by up to 4.3 times ε‖A‖_F times the condition.
  const double backward = 10.0 * std::numeric_limits<double>::epsilon() * A_.norm();
  errors_ = Eigen::VectorXd::Zero(size());
  for (Index i = 0; i < nz_; ++i) {
    const double condition = V_.col(i).head(nz_).norm() * left.row(i).head(nz_).norm();
    errors_[i] = std::isfinite(condition) ? backward * condition : std::numeric_limits<double>::infinity();
  }
}

const Eigen::VectorXd& LinearClosedLoop::eigenvalue_errors() const
{
  decompose();
  return errors_;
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
  if (filtered_) {  // (s, ṡ) = (x₁, ω x₂), (ṡ, s̈) = ω ẋ
    const Eigen::VectorXd zdot = rate(z, d);
    y[L.s()] = z[nz_];
    y[L.s() + 1] = omega_ * z[nz_ + 1];
    yp.segment(L.s(), 2) = omega_ * zdot.tail(2);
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

Eigen::VectorXcd LinearClosedLoop::residues(const dae::Functional& reading) const
{
  decompose();
  if (nw_ > 0 || !(rcond_ > 1e-12)) return {};
  // The reading is affine in z: its row R from the unit states, then r = (R V) ∘ V⁻¹(z(0) − z∞).
  const Eigen::VectorXd d = Eigen::VectorXd::Zero(E_.cols());
  Eigen::VectorXd e = Eigen::VectorXd::Zero(size());
  const double at_zero = read(reading, state(e, d));
  Eigen::RowVectorXcd row(size());
  for (Index j = 0; j < size(); ++j) {
    e[j] = 1.0;
    row[j] = read(reading, state(e, d)) - at_zero;
    e[j] = 0.0;
  }
  return (row * V_).transpose().cwiseProduct(coefficients_);
}

ClosedLoopSpectrum closed_loop_spectrum(const dae::MechanicalSystem& system, const control::Controller& controller,
                                        const dae::OutputFilter& filter)
{
  dae::MechanicalSystem homogeneous = system;
  homogeneous.motions.clear();
  const LinearClosedLoop loop(homogeneous, controller, filter);
  const Eigen::VectorXcd& lambda = loop.eigenvalues();
  const Eigen::VectorXd& error = loop.eigenvalue_errors();
  ClosedLoopSpectrum out;
  out.states = loop.size();
  out.abscissa = out.abscissa_low = out.abscissa_high = -std::numeric_limits<double>::infinity();
  // The instrument's two poles come last (LinearClosedLoop: the filter's states follow z).
  const Index instrument = filter.bandwidth > 0.0 ? lambda.size() - 2 : lambda.size();
  const Eigen::Index response = system.find_reading(filter.reading);
  const Eigen::VectorXcd residues = response >= 0 ? loop.residues(system.readings[std::size_t(response)].functional)
                                                  : Eigen::VectorXcd();
  std::vector<Index> listed;
  for (Index i = 0; i < lambda.size(); ++i) {
    const auto l = lambda[i];
    out.abscissa = std::max(out.abscissa, l.real());
    out.abscissa_low = std::max(out.abscissa_low, l.real() - error[i]);
    out.abscissa_high = std::max(out.abscissa_high, l.real() + error[i]);
    if (error[i] > 0.0) out.largest = std::max(out.largest, std::abs(l));  // the filter's exact poles aside
    if (l.imag() >= 0.0) listed.push_back(i);
  }
  std::sort(listed.begin(), listed.end(), [&](Index a, Index b) {
    return lambda[a].imag() != lambda[b].imag() ? lambda[a].imag() < lambda[b].imag()
                                                : lambda[a].real() > lambda[b].real();
  });
  for (const Index i : listed) {
    out.eigenvalues.push_back(lambda[i]);
    out.errors.push_back(error[i]);
    out.sources.emplace_back(i >= instrument ? "instrument" : "arm");
    if (residues.size() > 0) out.amplitudes.push_back((lambda[i].imag() > 0.0 ? 2.0 : 1.0) * std::abs(residues[i]));
  }
  if (residues.size() > 0) {
    out.response = filter.reading;
    out.response_final = LinearClosedLoop::read(system.readings[std::size_t(response)].functional, loop.equilibrium());
    out.response_start = out.response_final + residues.sum().real();
  }
  return out;
}

SettlingEstimate settling_estimate(const ClosedLoopSpectrum& s, double band)
{
  SettlingEstimate out;
  out.time = std::numeric_limits<double>::quiet_NaN();
  const double limit = band * std::abs(s.response_final);
  if (s.amplitudes.empty() || !(limit > 0.0)) return out;
  // A term whose real part round-off cannot tell from 0 (|re| within its bound) stays: it takes
  // its amplitude out of the band; one that grows beyond its bound never settles.
  double floor = 0.0;
  std::vector<bool> decays(s.amplitudes.size(), false);
  for (std::size_t k = 0; k < s.amplitudes.size(); ++k) {
    if (!(s.amplitudes[k] > 0.0)) continue;
    const double re = s.eigenvalues[k].real(), bound = k < s.errors.size() ? s.errors[k] : 0.0;
    if (re > bound) return out;
    decays[k] = re < -bound;
    if (!decays[k]) floor += s.amplitudes[k];
  }
  const double band_left = limit - floor;
  if (!(band_left > 0.0)) return out;
  const auto envelope = [&](double t) {
    double e = 0.0;
    for (std::size_t k = 0; k < s.amplitudes.size(); ++k)
      if (decays[k]) e += s.amplitudes[k] * std::exp(s.eigenvalues[k].real() * t);
    return e;
  };
  double low = 0.0, high = 1.0;
  if (envelope(0.0) <= band_left) {
    high = 0.0;
  } else {
    while (envelope(high) > band_left) {
      low = high;
      high *= 2.0;
      if (!std::isfinite(high) || high > 1e300) return out;
    }
    for (int i = 0; i < 200 && high - low > 1e-12 * high; ++i) {
      const double mid = 0.5 * (low + high);
      (envelope(mid) > band_left ? low : high) = mid;
    }
  }
  out.time = high;
  const double total = envelope(high) + floor;
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < s.amplitudes.size(); ++k)
    if (s.amplitudes[k] > 0.0) order.push_back(k);
  const auto term = [&](std::size_t k) {
    return decays[k] ? s.amplitudes[k] * std::exp(s.eigenvalues[k].real() * high) : s.amplitudes[k];
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return term(a) > term(b); });
  double covered = 0.0;
  for (const std::size_t k : order) {  // the terms that make up 90 % of E there, at most 5
    if (covered >= 0.9 * total || out.dominant.size() == 5) break;
    out.dominant.push_back(k);
    out.shares.push_back(total > 0.0 ? term(k) / total : 0.0);
    covered += term(k);
  }
  return out;
}

}  // namespace flexarm::analysis
