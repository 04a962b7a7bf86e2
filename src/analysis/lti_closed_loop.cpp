#include "flexarm/analysis/lti_closed_loop.hpp"

#include <Eigen/LU>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

namespace {

/// The filter's input f at (z, d).
double filter_input(const LtiClosedLoop& loop, const Eigen::VectorXd& z, const Eigen::VectorXd& d)
{
  const LtiClosedLoop::Instrument& x = loop.instrument;
  return x.f0 + x.by_z.dot(z.head(loop.n_mechanics())) + x.by_d.dot(d);
}

}  // namespace

LtiClosedLoop::State state(const LtiClosedLoop& loop, const Eigen::VectorXd& full, const Eigen::VectorXd& d)
{
  const Index r = loop.r, nw = loop.nw, nz = 2 * r + nw, z2 = r + nw;
  const Eigen::VectorXd z = full.head(nz);
  // Only η̈ (the rows of ż for η̇) is needed; the filter's rows do not feed the mechanics.
  const Eigen::VectorXd eta_ddot = loop.A.block(z2, 0, r, nz) * z + loop.b.segment(z2, r) +
                                   loop.E.middleRows(z2, r) * d;
  LtiClosedLoop::State s;
  s.q = loop.q_by_z * z.head(r + nw);
  s.v = loop.v_by_z * z.segment(r, nw + r);
  s.a = loop.v_by_z.rightCols(r) * eta_ddot;
  if (nw > 0) s.a += loop.a_by_w * z.segment(r, nw);
  s.u = loop.u0 + loop.u_by_z * z + loop.u_by_d * d;
  s.d = d;
  const LtiClosedLoop::Multipliers& m = loop.multipliers;
  Eigen::VectorXd force = m.M * s.a + m.K * s.q - m.B * (s.u + d);
  if (m.C.nonZeros() > 0) force += m.C * s.v;
  s.lambda = m.gram.solve(m.G * force);
  s.filtered = full.size() > nz ? full[nz] : 0.0;
  return s;
}

double read(const dae::Functional& reading, const LtiClosedLoop::State& s)
{
  return dae::evaluate(reading, s.q, s.v, s.a, s.u + s.d, s.lambda);  // readings see the applied input
}

void to_dae(const LtiClosedLoop& loop, const Eigen::VectorXd& z, const Eigen::VectorXd& d, const dae::StateLayout& L,
            Eigen::VectorXd& y, Eigen::VectorXd& yp)
{
  if (L.n_states != 0 || L.n_q != loop.q_by_z.rows() || (L.n_filter > 0) != loop.instrument.active())
    throw Error("to_dae: the DAE's layout does not match this closed loop");
  const LtiClosedLoop::State s = state(loop, z, d);
  y = Eigen::VectorXd::Zero(L.size());
  yp = Eigen::VectorXd::Zero(L.size());
  y.segment(L.q(), L.n_q) = s.q;
  y.segment(L.v(), L.n_q) = s.v;
  y.segment(L.u(), L.n_inputs) = s.u;
  const LtiClosedLoop::LawRow& law = loop.law_row;
  if (law.row < 0) {
    y.segment(L.lambda(), L.n_constraints) = s.lambda;
  } else {  // the loop's multipliers are the other rows
    if (s.lambda.size() + 1 != L.n_constraints) throw Error("to_dae: the DAE's layout does not match this closed loop");
    y.segment(L.lambda(), law.row) = s.lambda.head(law.row);
    y[L.lambda() + law.row] = law.by_q.dot(s.q) + law.by_v.dot(s.v);
    y.segment(L.lambda() + law.row + 1, L.n_constraints - law.row - 1) = s.lambda.tail(L.n_constraints - law.row - 1);
  }
  yp.segment(L.q(), L.n_q) = s.v;
  yp.segment(L.v(), L.n_q) = s.a;
  if (loop.instrument.active()) {  // (s, ṡ) = (x₁, ω x₂), (ṡ, s̈) = ω ẋ
    const Index nz = loop.n_mechanics();
    const double omega = loop.instrument.omega;
    const Eigen::VectorXd zdot = rate(loop, z, d);
    y[L.s()] = z[nz];
    y[L.s() + 1] = omega * z[nz + 1];
    yp.segment(L.s(), 2) = omega * zdot.tail(2);
  }
}

Eigen::VectorXd rest(const LtiClosedLoop& loop, const Eigen::VectorXd& d)
{
  Eigen::VectorXd z = Eigen::VectorXd::Zero(loop.size());
  if (loop.nw > 0) z.segment(loop.r, loop.nw) = loop.w0;                           // the motions at their start
  if (loop.instrument.active()) z[loop.n_mechanics()] = filter_input(loop, z, d);  // at rest at the initial reading
  return z;
}

Eigen::VectorXd equilibrium(const LtiClosedLoop& loop, const Eigen::VectorXd& d)
{
  if (loop.driven())
    throw ConfigError("a loop driven by a prescribed motion has no equilibrium: start from rest (initial.state: rest)");
  // One step of iterative refinement with the residual in long double: A spans the modes'
  // frequencies and the hub loops' (10⁵ to 1 rad/s), and a contact force is a small
  // difference of stiff positions, so the plain solve loses digits the refinement restores.
  const Index nz = loop.n_mechanics();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(loop.A);
  const Eigen::VectorXd f = loop.b + loop.E * d;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(loop.size());
  z.head(nz) = -lu.solve(f);
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::VectorXd residual(nz);
    for (Index i = 0; i < nz; ++i) {
      long double sum = f[i];
      for (Index j = 0; j < nz; ++j) sum += static_cast<long double>(loop.A(i, j)) * z[j];
      residual[i] = double(sum);
    }
    z.head(nz) -= lu.solve(residual);
  }
  if (loop.instrument.active()) z[nz] = filter_input(loop, z, d);  // the instrument at rest at the static reading
  return z;
}

Eigen::VectorXd rate(const LtiClosedLoop& loop, const Eigen::VectorXd& z, const Eigen::VectorXd& d)
{
  const Index nz = loop.n_mechanics();
  Eigen::VectorXd zdot(loop.size());
  zdot.head(nz) = loop.A * z.head(nz) + (loop.b + loop.E * d);
  if (loop.instrument.active()) {
    const double x1 = z[nz], x2 = z[nz + 1], omega = loop.instrument.omega;
    zdot[nz] = omega * x2;
    zdot[nz + 1] = omega * (filter_input(loop, z, d) - x1 - dae::OutputFilter::two_zeta() * x2);
  }
  return zdot;
}

Eigen::MatrixXd system_matrix(const LtiClosedLoop& loop)
{
  if (!loop.instrument.active()) return loop.A;
  const Index nz = loop.n_mechanics();
  const double omega = loop.instrument.omega;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(loop.size(), loop.size());
  A.topLeftCorner(nz, nz) = loop.A;
  A(nz, nz + 1) = omega;
  A(nz + 1, nz) = -omega;
  A(nz + 1, nz + 1) = -dae::OutputFilter::two_zeta() * omega;
  A.block(nz + 1, 0, 1, nz) = omega * loop.instrument.by_z;
  return A;
}

Eigen::VectorXd forcing(const LtiClosedLoop& loop, const Eigen::VectorXd& d)
{
  return rate(loop, Eigen::VectorXd::Zero(loop.size()), d);
}

}  // namespace flexarm::analysis
