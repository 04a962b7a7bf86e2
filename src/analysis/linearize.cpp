// linearize(): the LTI closed loop built in named steps, each a change of coordinates or the
// elimination of one unknown (docs/theory.md §6).
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/analysis/null_space.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

namespace {

using Index = Eigen::Index;

/// The system's matrices, dense.
struct Plant {
  Eigen::MatrixXd M, K, G, C;
  const Eigen::MatrixXd& B;
  explicit Plant(const dae::MechanicalSystem& system)
      : M(system.M),
        K(system.K),
        G(system.G),
        C(system.C.nonZeros() > 0 ? Eigen::MatrixXd(system.C)
                                  : Eigen::MatrixXd::Zero(system.n_dofs(), system.n_dofs())),
        B(system.B)
  {
  }
};

/// The controller bound to the system: its readings m = Pq q + Pv v + Pa a + Pu u, its
/// commands u = S c, and its law c = c0 + L m.
struct BoundLaw {
  Eigen::MatrixXd Pq, Pv, Pa, Pu, S, L;
  Eigen::VectorXd c0;
};

BoundLaw bind_law(const dae::MechanicalSystem& system, const control::Controller& controller)
{
  if (controller.n_states() != 0) throw Error("linearize: the controller must be stateless");
  const Index n = system.n_dofs(), na = system.n_actuators();
  const std::vector<std::string> names = controller.readings(), commanded = controller.actuators();
  const Index nk = Index(names.size()), nc = Index(commanded.size());
  BoundLaw law;
  law.Pq = Eigen::MatrixXd::Zero(nk, n);
  law.Pv = law.Pq;
  law.Pa = law.Pq;
  law.Pu = Eigen::MatrixXd::Zero(nk, na);
  std::vector<bool> reads_multiplier(std::size_t(nk), false);
  for (Index k = 0; k < nk; ++k)
    for (const auto& term : system.reading(names[std::size_t(k)]).functional.terms) {
      switch (term.part) {
        case dae::Part::q: law.Pq(k, term.index) += term.coefficient; break;
        case dae::Part::v: law.Pv(k, term.index) += term.coefficient; break;
        case dae::Part::a: law.Pa(k, term.index) += term.coefficient; break;
        case dae::Part::input: law.Pu(k, term.index) += term.coefficient; break;
        case dae::Part::multiplier: reads_multiplier[std::size_t(k)] = true; break;
      }
    }
  law.S = Eigen::MatrixXd::Zero(na, nc);
  for (Index j = 0; j < nc; ++j) law.S(system.actuator(commanded[std::size_t(j)]), j) = 1.0;
  const Eigen::VectorXd zero_m = Eigen::VectorXd::Zero(nk), no_states(0);
  control::Linearization lin;
  lin.resize(nc, nk, 0);
  controller.linearize(0.0, zero_m, no_states, lin);
  law.L = lin.command_by_reading;
  for (Index k = 0; k < nk; ++k)
    if (reads_multiplier[std::size_t(k)] && law.L.col(k).cwiseAbs().maxCoeff() > 0.0)
      throw Error("linearize: the controller reads a constraint multiplier (" + names[std::size_t(k)] +
                  "), which this reduction eliminates");
  law.c0.resize(nc);
  controller.command(0.0, zero_m, no_states, law.c0);
  return law;
}

/// Prescribed motions G q = g(t) as exosystem states w: ẇ = S w, g = C w, w(0) = w0.
struct Exosystem {
  Eigen::MatrixXd S, C;
  Eigen::VectorXd w0;
};

Exosystem exosystem(const dae::MechanicalSystem& system)
{
  std::vector<dae::Exosystem> exo;
  std::vector<Index> exo_row;
  for (std::size_t k = 0; k < system.motions.size(); ++k) {
    if (!system.motions[k]) continue;
    dae::Exosystem e;
    if (!system.motions[k]->exosystem(e))
      throw Error("linearize: the motion " + system.motions[k]->describe() +
                  " has no linear generator (exosystem); use IDA");
    if (e.c.cwiseAbs().maxCoeff() == 0.0) continue;  // g = 0: a locked coordinate
    exo.push_back(e);
    exo_row.push_back(Index(k));
  }
  Index nw = 0;
  for (const auto& e : exo) nw += e.S.rows();
  Exosystem out{Eigen::MatrixXd::Zero(nw, nw), Eigen::MatrixXd::Zero(system.n_constraints(), nw),
                Eigen::VectorXd::Zero(nw)};
  for (std::size_t j = 0, at = 0; j < exo.size(); at += std::size_t(exo[j].S.rows()), ++j) {
    const Index size = exo[j].S.rows(), first = Index(at);
    out.S.block(first, first, size, size) = exo[j].S;
    out.C.block(exo_row[j], first, 1, size) = exo[j].c;
    out.w0.segment(first, size) = exo[j].w0;
  }
  return out;
}

/// q = Tξ + Q_w w with G Q_w = C_g, so v = Tξ̇ + V_w w, a = Tξ̈ + A_w w.
struct ParticularSolution {
  Eigen::MatrixXd Qw, Vw, Aw;  ///< n × 0 without motions
};

/// The (nearly) static particular solution, argmin ½qᵀ(K + cM)q s.t. Gq = g with
/// c = 1e-8 ‖K‖/‖M‖: its elastic forces are the physical ones. (The least-squares Gᵀ(GGᵀ)⁻¹g
/// displaces the contact dof alone, K Q_w is then ~1e9 N per radian, and the matrix
/// exponential's scaling to that norm costs the exosystem 7 digits: measured.)
ParticularSolution particular_solution(const Plant& p, const Eigen::LDLT<Eigen::MatrixXd>& gram, const Exosystem& exo)
{
  const Index n = p.M.rows(), m = p.G.rows(), nw = exo.S.rows();
  Eigen::MatrixXd Qw = Eigen::MatrixXd::Zero(n, nw);
  if (nw > 0) {
    const double c = 1e-8 * p.K.norm() / p.M.norm();
    Eigen::MatrixXd saddle = Eigen::MatrixXd::Zero(n + m, n + m);
    saddle.topLeftCorner(n, n) = p.K + c * p.M;
    saddle.topRightCorner(n, m) = p.G.transpose();
    saddle.bottomLeftCorner(m, n) = p.G;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + m, nw);
    rhs.bottomRows(m) = exo.C;
    Qw = saddle.partialPivLu().solve(rhs).topRows(n);
    Qw += p.G.transpose() * gram.solve(exo.C - p.G * Qw);  // G Q_w = C_g to round-off, not to cond(saddle)·ε
  }
  const Eigen::MatrixXd Vw = Qw * exo.S, Aw = Vw * exo.S;
  return {Qw, Vw, Aw};
}

/// The open loop in modal coordinates: q = TΦη + Q_w w, ΦᵀTᵀMTΦ = I, so
/// η̈ = B_η(u + d) − C_η η̇ − K_Φ η − F_w w with K_Φ = ΦᵀTᵀKTΦ ≈ Ω².
struct ModalCoordinates {
  Eigen::MatrixXd TPhi;    ///< n × r
  Eigen::VectorXd omega2;  ///< Ω², 0 on a rigid mode
  double rigid = 0.0;      ///< below it an eigenvalue is 0 as far as double precision can tell
  Eigen::MatrixXd Kphi, Ceta, Beta, Fw;
};

/// A rigid mode's row and column of K_Φ are set to zero: on an arm that can turn about its
/// contact point (TᵀKT only semi-definite, the controller holds that mode) they would carry
/// ε·ω_max² of elastic energy, more than the controller's stiffness there (measured: 5e-7 of
/// the contact force). The elastic entries stay as computed: Ω² from the eigenvalues alone
/// moved Morita's 256-element arm by 4e-8 rad in θ.
ModalCoordinates modal_coordinates(const Plant& p, const Eigen::MatrixXd& T, const ParticularSolution& w)
{
  if (T.cols() == 0)
    throw NumericalError("the closed loop: its constraints leave no degree of freedom to move (solver.method: ida)");
  const Eigen::MatrixXd Ms = T.transpose() * p.M * T, Ks = T.transpose() * p.K * T;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modal(Ks, Ms);
  if (modal.info() != Eigen::Success || !modal.eigenvectors().allFinite())
    throw NumericalError("the closed loop: the eigensolver of the constrained arm failed");
  // Eigenvalues are known to about ε·ω_max² absolutely: below 100ε·ω_max² a mode is rigid as
  // far as double precision can tell, and zero is as good a value as the solver's.
  ModalCoordinates out;
  const double top = std::max(modal.eigenvalues().maxCoeff(), 0.0);
  out.rigid = 100 * std::numeric_limits<double>::epsilon() * top;
  if (!(top > 0.0) || modal.eigenvalues().minCoeff() < -1e-9 * top)
    throw NumericalError(
        "the closed loop: the constrained stiffness is not positive semi-definite to double precision");
  const Eigen::MatrixXd& Phi = modal.eigenvectors();
  const double rigid = out.rigid;
  out.omega2 = modal.eigenvalues().unaryExpr([rigid](double e) { return e > rigid ? e : 0.0; });
  // K_Φ as computed (its off-diagonal round-off matches Φ's), the rigid modes' rows and columns
  // exactly zero.
  out.Kphi = Phi.transpose() * Ks * Phi;
  for (Index i = 0; i < out.omega2.size(); ++i)
    if (out.omega2[i] == 0.0) {
      out.Kphi.row(i).setZero();
      out.Kphi.col(i).setZero();
    }
  out.TPhi = T * Phi;
  out.Ceta = out.TPhi.transpose() * p.C * out.TPhi;
  out.Beta = out.TPhi.transpose() * p.B;
  out.Fw = out.TPhi.transpose() * (p.M * w.Aw + p.C * w.Vw + p.K * w.Qw);
  return out;
}

/// The law solved for u: u = u0 + Uq η + Uv η̇ + Uw w + Ud d, and the closed loop's
/// η̈ = −K_η η − D_η η̇ − (F_w − B_η Uw) w + B_η(u0 + (I + Ud) d).
struct EliminatedLaw {
  Eigen::VectorXd u0;
  Eigen::MatrixXd Uq, Uv, Uw, Ud, Keta, Deta;
};

/// The law u = S(c0 + L(Pq q + Pv v + Pa a + Pu(u + d))) solved together with the dynamics:
/// η̈ is eliminated first, so that a law that reads the hub's own reaction (M s̈ − F_s, which
/// cancels F_s exactly and leaves I − S L Pu singular) is as well posed as it is physically.
/// W = I − S L Pu − S L Pa TΦ B_η.
EliminatedLaw eliminate_law(const BoundLaw& law, const ModalCoordinates& modal, const ParticularSolution& w)
{
  const Index na = law.S.rows(), nw = w.Qw.cols();
  const Eigen::MatrixXd SL = law.S * law.L;
  const Eigen::MatrixXd Pa_eta = SL * law.Pa * modal.TPhi;
  const Eigen::MatrixXd W = Eigen::MatrixXd::Identity(na, na) - SL * law.Pu - Pa_eta * modal.Beta;
  const Eigen::FullPivLU<Eigen::MatrixXd> Wlu(W);
  if (!Wlu.isInvertible())
    throw Error("linearize: the control law does not determine the actuator commands (an algebraic loop without a "
                "solution)");
  EliminatedLaw out;
  out.u0 = Wlu.solve(law.S * law.c0);
  out.Uq = Wlu.solve(SL * law.Pq * modal.TPhi - Pa_eta * modal.Kphi);
  out.Uv = Wlu.solve(SL * law.Pv * modal.TPhi - Pa_eta * modal.Ceta);
  // (Eigen's triangular solve of a zero-column right-hand side binds a null reference: UBSan.)
  out.Uw = nw > 0 ? Eigen::MatrixXd(Wlu.solve(SL * (law.Pq * w.Qw + law.Pv * w.Vw + law.Pa * w.Aw) - Pa_eta * modal.Fw))
                  : Eigen::MatrixXd(na, 0);
  out.Ud = Wlu.solve(SL * law.Pu + Pa_eta * modal.Beta);  // the readings see the applied input u + d
  out.Keta = modal.Kphi - modal.Beta * out.Uq;
  out.Deta = modal.Ceta - modal.Beta * out.Uv;
  return out;
}

/// z = (σ η, γw, η̇): the scale σ of each mode's coordinate and γ of the motions'.
struct EnergyScaling {
  Eigen::VectorXd sigma;
  double gamma = 1.0;
};

/// Energy coordinates z = (σ η, γw, η̇) keep the first-order matrix nearly normal, so its
/// eigen-decomposition is accurate to ε·|λ|max (in ξ, ξ̇ it is not: entries span ω_max² ≈ 1e12
/// and the high modes' tiny real parts come out with the wrong sign); the control law is a
/// low-rank perturbation. σ = Ω, and on a rigid mode (any positive σ is exact there) the
/// square root of its closed-loop stiffness, which puts its energy on the others' footing.
/// The exosystem states sit between the halves, so that q and v are maps of contiguous
/// segments of z. z holds γw: the motion's forcing block is balanced against the elastic one
/// (the matrix exponential's scaling follows the largest block; an unbalanced forcing costs
/// digits).
EnergyScaling energy_coordinates(const ModalCoordinates& modal, const EliminatedLaw& law, const Exosystem& exo,
                                 LtiClosedLoop& loop)
{
  const Index r = modal.TPhi.cols(), nw = exo.S.rows(), na = law.u0.size();
  EnergyScaling scale;
  scale.sigma.resize(r);
  for (Index i = 0; i < r; ++i)
    scale.sigma[i] =
        std::sqrt(modal.omega2[i] > 0.0 ? modal.omega2[i] : std::max(std::abs(law.Keta(i, i)), modal.rigid));
  const Index nz = 2 * r + nw, z2 = r + nw;
  loop.r = r;
  loop.nw = nw;
  loop.A = Eigen::MatrixXd::Zero(nz, nz);
  loop.A.block(0, z2, r, r) = scale.sigma.asDiagonal();
  loop.A.block(z2, 0, r, r) = -law.Keta * scale.sigma.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd forcing_w = -(modal.Fw - modal.Beta * law.Uw);
  const double elastic = loop.A.block(z2, 0, r, r).norm();
  if (nw > 0 && forcing_w.norm() > elastic && elastic > 0.0) scale.gamma = forcing_w.norm() / elastic;
  loop.w0 = exo.w0;
  if (nw > 0) {
    loop.A.block(r, r, nw, nw) = exo.S;
    loop.A.block(z2, r, r, nw) = forcing_w / scale.gamma;
    loop.w0 *= scale.gamma;
  }
  loop.A.block(z2, z2, r, r) = -law.Deta;
  loop.b = Eigen::VectorXd::Zero(nz);
  loop.b.segment(z2, r) = modal.Beta * law.u0;
  loop.E = Eigen::MatrixXd::Zero(nz, na);
  loop.E.middleRows(z2, r) = modal.Beta * (Eigen::MatrixXd::Identity(na, na) + law.Ud);
  return scale;
}

/// q, v, v̇ and u as maps of z.
void state_maps(const ModalCoordinates& modal, const EliminatedLaw& law, const ParticularSolution& w,
                const EnergyScaling& scale, LtiClosedLoop& loop)
{
  const Index r = loop.r, nw = loop.nw, n = modal.TPhi.rows();
  loop.q_by_z = Eigen::MatrixXd::Zero(n, r + nw);
  loop.q_by_z.leftCols(r) = modal.TPhi * scale.sigma.cwiseInverse().asDiagonal();
  loop.v_by_z = Eigen::MatrixXd::Zero(n, nw + r);
  loop.v_by_z.rightCols(r) = modal.TPhi;
  loop.u0 = law.u0;
  loop.u_by_z = Eigen::MatrixXd::Zero(law.u0.size(), loop.n_mechanics());
  loop.u_by_z.leftCols(r) = law.Uq * scale.sigma.cwiseInverse().asDiagonal();
  loop.u_by_z.rightCols(r) = law.Uv;
  loop.u_by_d = law.Ud;
  loop.a_by_w = Eigen::MatrixXd::Zero(n, nw);
  if (nw > 0) {
    loop.q_by_z.rightCols(nw) = w.Qw / scale.gamma;
    loop.v_by_z.leftCols(nw) = w.Vw / scale.gamma;
    loop.u_by_z.middleCols(r, nw) = law.Uw / scale.gamma;
    loop.a_by_w = w.Aw / scale.gamma;
  }
}

/// The instrument s̈ + √2 ω ṡ + ω² s = ω² f reads f = f0 + c z + g d, affine in (z, d): probed
/// column by column about z = 0. Its states are x = (s, ṡ/ω), so that the block
/// ẋ = ω (F̂ x + (0, f)), F̂ = [0 1; −1 −√2], grows like ω and not ω².
void append_filter(const dae::MechanicalSystem& system, const dae::OutputFilter& filter, LtiClosedLoop& loop)
{
  if (!(filter.bandwidth > 0.0)) return;
  const Index nz = loop.n_mechanics(), na = loop.E.cols();
  const dae::Functional& input = system.reading(filter.reading).functional;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(nz), d = Eigen::VectorXd::Zero(na);
  LtiClosedLoop::Instrument& x = loop.instrument;
  x.f0 = read(input, state(loop, e, d));
  x.by_z.resize(nz);
  for (Index i = 0; i < nz; ++i) {
    e[i] = 1.0;
    x.by_z[i] = read(input, state(loop, e, d)) - x.f0;
    e[i] = 0.0;
  }
  x.by_d.resize(na);
  for (Index j = 0; j < na; ++j) {
    d[j] = 1.0;
    x.by_d[j] = read(input, state(loop, e, d)) - x.f0;
    d[j] = 0.0;
  }
  x.omega = filter.bandwidth;
}

}  // namespace

LtiClosedLoop linearize(const dae::MechanicalSystem& system, const control::Controller& controller,
                        const dae::OutputFilter& filter)
{
  const BoundLaw law = bind_law(system, controller);
  const Plant plant(system);
  LtiClosedLoop loop;
  loop.multipliers = {system.M, system.C, system.K, system.G, system.B, {}};
  loop.multipliers.gram.compute(plant.G * plant.G.transpose());
  const Exosystem exo = exosystem(system);
  const ParticularSolution w = particular_solution(plant, loop.multipliers.gram, exo);
  const ModalCoordinates modal = modal_coordinates(plant, null_space(plant.G), w);
  const EliminatedLaw closed = eliminate_law(law, modal, w);
  state_maps(modal, closed, w, energy_coordinates(modal, closed, exo, loop), loop);
  append_filter(system, filter, loop);
  return loop;
}

}  // namespace flexarm::analysis
