#include "flexarm/analysis/reduction.hpp"

#include <algorithm>

#include <Eigen/Dense>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

Eigen::MatrixXd craig_bampton_basis(const dae::MechanicalSystem& S, const std::vector<Index>& boundary, int modes,
                                    const Eigen::MatrixXd& loads)
{
  const Index n = S.n_dofs();
  std::vector<Index> interior;
  for (Index i = 0; i < n; ++i)
    if (std::find(boundary.begin(), boundary.end(), i) == boundary.end()) interior.push_back(i);
  const Index ni = Index(interior.size()), nb = Index(boundary.size());
  if (modes < 0 || modes > ni) throw ConfigError("craig_bampton_basis: the interior has " + std::to_string(ni) + " modes");
  if (loads.rows() != n) throw Error("craig_bampton_basis: loads must have one row per coordinate");
  const Eigen::MatrixXd Mf(S.M), Kf(S.K);
  const Eigen::MatrixXd Mii = Mf(interior, interior), Kii = Kf(interior, interior), Kib = Kf(interior, boundary);
  const Eigen::LLT<Eigen::MatrixXd> kii(Kii);
  if (kii.info() != Eigen::Success) throw Error("craig_bampton_basis: the interior stiffness is not positive definite");

  // Fixed-boundary modes, M-orthonormal (the generalised solver returns them so).
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kii, Mii);
  if (eig.info() != Eigen::Success) throw Error("craig_bampton_basis: eigensolver failed");
  const Eigen::MatrixXd Phi = eig.eigenvectors().leftCols(modes);

  // Attachment shapes, M-orthogonal to the kept modes and to each other; dropped when spanned.
  std::vector<Eigen::VectorXd> attachment;
  const Eigen::MatrixXd Fi = loads(interior, Eigen::indexing::all);
  for (Index j = 0; j < Fi.cols(); ++j) {
    Eigen::VectorXd x = kii.solve(Fi.col(j));
    const double size = std::sqrt(x.dot(Mii * x));
    if (!(size > 0.0)) continue;
    x -= Phi * (Phi.transpose() * (Mii * x));
    for (const auto& a : attachment) x -= a * a.dot(Mii * x);
    const double rest = std::sqrt(std::max(0.0, x.dot(Mii * x)));
    if (rest <= 1e-10 * size) continue;  // already in the span
    attachment.push_back(x / rest);
  }

  const Index m = nb + Index(attachment.size()) + modes;
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(n, m);
  const Eigen::MatrixXd boundary_response = -kii.solve(Kib);
  for (Index j = 0; j < nb; ++j) {
    V(boundary[std::size_t(j)], j) = 1.0;
    V(interior, Eigen::indexing::all).col(j) = boundary_response.col(j);
  }
  for (std::size_t j = 0; j < attachment.size(); ++j)
    V(interior, Eigen::indexing::all).col(nb + Index(j)) = attachment[j];
  V(interior, Eigen::indexing::all).rightCols(modes) = Phi;
  return V;
}

dae::Functional project(const dae::Functional& f, const Eigen::MatrixXd& V)
{
  const Index n = V.rows(), m = V.cols();
  Eigen::VectorXd cq = Eigen::VectorXd::Zero(n), cv = cq, ca = cq;
  dae::Functional out;
  for (const auto& t : f.terms) {
    switch (t.part) {
      case dae::Part::q: cq[t.index] += t.coefficient; break;
      case dae::Part::v: cv[t.index] += t.coefficient; break;
      case dae::Part::a: ca[t.index] += t.coefficient; break;
      case dae::Part::input:
      case dae::Part::multiplier: out.terms.push_back(t); break;
    }
  }
  for (const auto& [part, c] : {std::pair{dae::Part::q, &cq}, std::pair{dae::Part::v, &cv}, std::pair{dae::Part::a, &ca}}) {
    if (c->cwiseAbs().maxCoeff() == 0.0) continue;
    const Eigen::VectorXd r = V.transpose() * *c;
    for (Index j = 0; j < m; ++j)
      if (r[j] != 0.0) out.add(part, j, r[j]);
  }
  return out;
}

dae::MechanicalSystem project(const dae::MechanicalSystem& S, const Eigen::MatrixXd& V)
{
  if (V.rows() != S.n_dofs()) throw Error("project: V must have one row per coordinate");
  dae::MechanicalSystem r;
  const Eigen::MatrixXd M(S.M), K(S.K), G(S.G);
  auto symmetric = [&](const Eigen::MatrixXd& A) -> Eigen::SparseMatrix<double> {
    const Eigen::MatrixXd P = V.transpose() * A * V;
    return Eigen::MatrixXd(0.5 * (P + P.transpose())).sparseView();  // symmetric to the last bit
  };
  r.M = symmetric(M);
  r.K = symmetric(K);
  if (S.C.nonZeros() > 0) r.C = symmetric(Eigen::MatrixXd(S.C));
  else r.C.resize(V.cols(), V.cols());
  r.B = V.transpose() * S.B;
  r.G = (G * V).sparseView();
  r.actuators = S.actuators;
  for (const auto& s : S.readings) r.readings.push_back({s.name, s.unit, project(s.functional, V)});
  return r;
}

}  // namespace flexarm::analysis
