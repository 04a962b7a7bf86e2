#include "flexarm/analysis/statics.hpp"

#include <Eigen/SparseLU>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

double DesiredState::w(double r) const
{
  return (3 * arm.length * r * r - r * r * r) * contact_force_d / (6 * arm.bending_stiffness);
}
double DesiredState::slope(double r) const
{
  return (6 * arm.length * r - 3 * r * r) * contact_force_d / (6 * arm.bending_stiffness);
}
double DesiredState::phi(double r) const
{
  return arm.tip.contact_offset * r * contact_force_d / arm.torsional_stiffness;
}

DesiredState desired_state(const model::MoritaArm& arm, double f_d)
{
  const double L = arm.length, EI = arm.bending_stiffness, GJ = arm.torsional_stiffness;
  const double lz = arm.tip.contact_offset;
  DesiredState d;
  d.arm = arm;
  d.contact_force_d = f_d;
  const double h0 = GJ * L * L + 3 * EI * lz * lz;
  d.theta_d = h0 / (3 * EI * GJ) * f_d;
  d.root_moment_d = L * f_d;     // EI w_d''(0) = EI · 6L f_d / (6EI)
  d.torsion_moment_d = lz * f_d; // GJ φ_d'(0)
  d.w_tip_d = d.w(L);
  d.phi_tip_d = d.phi(L);
  return d;
}

StaticSolution fe_static_solve(const assembly::MoritaDiscretization& disc, double f_d)
{
  using Sparse = Eigen::SparseMatrix<double>;
  const auto& S = disc.system;
  const Eigen::Index n = S.n_dofs();
  const Eigen::Index tau = n;  // unknowns (q, τ); equations (K q − Bτ = Gᵀλ_d, G q = 0)
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index j = 0; j < S.K.outerSize(); ++j)
    for (Sparse::InnerIterator it(S.K, j); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
  for (Eigen::Index i = 0; i < n; ++i) {
    const double b = S.B(i, Eigen::Index(control::Actuator::hub_torque));
    if (b != 0.0) t.emplace_back(i, tau, -b);
  }
  for (Eigen::Index j = 0; j < S.G.outerSize(); ++j)
    for (Sparse::InnerIterator it(S.G, j); it; ++it) t.emplace_back(n, it.col(), it.value());
  Sparse A(n + 1, n + 1);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  const double lambda_d = -f_d;
  for (Eigen::Index j = 0; j < S.G.outerSize(); ++j)
    for (Sparse::InnerIterator it(S.G, j); it; ++it) rhs[it.col()] += it.value() * lambda_d;
  Eigen::SparseLU<Sparse> lu(A);
  if (lu.info() != Eigen::Success) throw Error("fe_static_solve: singular static system");
  const Eigen::VectorXd x = lu.solve(rhs);

  StaticSolution s;
  s.q = x.head(n);
  s.hub_torque = x[tau];
  const auto& d = disc.dofs;
  s.theta = s.q[assembly::MoritaDofMap::theta];
  s.w_tip = s.q[d.w(d.n_elements)];
  s.phi_tip = s.q[d.phi(d.n_elements)];
  auto read = [&](control::Channel c) {
    double v = 0.0;
    for (const auto& term : S.channel(c).terms)
      if (term.part == dae::Part::q) v += term.coefficient * s.q[term.index];
    return v;
  };
  s.root_moment_gauge = read(control::Channel::root_moment_gauge);
  s.torsion_moment = read(control::Channel::torsion_moment);
  s.contact_force = f_d;
  return s;
}

}  // namespace flexarm::analysis
