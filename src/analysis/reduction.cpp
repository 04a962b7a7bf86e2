#include "flexarm/analysis/reduction.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

using Index = Eigen::Index;

namespace {

using Sparse = Eigen::SparseMatrix<double>;

/// A(rows, cols) of a sparse matrix, `position[i]` the new index of old index i (−1: dropped).
Sparse select(const Sparse& A, const std::vector<Index>& row_position, Index rows,
              const std::vector<Index>& col_position, Index cols)
{
  std::vector<Eigen::Triplet<double>> t;
  for (Index j = 0; j < A.outerSize(); ++j)
    for (Sparse::InnerIterator it(A, j); it; ++it)
      if (row_position[std::size_t(it.row())] >= 0 && col_position[std::size_t(it.col())] >= 0)
        t.emplace_back(row_position[std::size_t(it.row())], col_position[std::size_t(it.col())], it.value());
  Sparse out(rows, cols);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

/// The dense generalised solver's `count` lowest modes.
Eigen::MatrixXd dense_lowest_modes(const Sparse& K, const Sparse& M, int count)
{
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig{Eigen::MatrixXd(K), Eigen::MatrixXd(M)};
  if (eig.info() != Eigen::Success || !eig.eigenvectors().allFinite())
    throw NumericalError("the modal basis: the eigensolver of the arm with its hubs held failed");
  return eig.eigenvectors().leftCols(count);
}

/// The `count` lowest modes by shift-invert Lanczos and Rayleigh–Ritz, or nothing where either
/// fails (Spectra's tridiagonal solver fails, for one, on a mass matrix whose entries span
/// ten orders of magnitude: a tip body 1e9 times the mass of an element).
std::optional<Eigen::MatrixXd> lanczos_lowest_modes(const Sparse& K, const Sparse& M, int count)
{
  const Index n = K.rows();
  using Op = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  using BOp = Spectra::SparseSymMatProd<double>;
  try {
    Op op(K, M);
    BOp bop(M);
    const Index nev = count, ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> lanczos(op, bop, nev, ncv, 0.0);
    lanczos.init();
    lanczos.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12);
    if (lanczos.info() != Spectra::CompInfo::Successful) return std::nullopt;
    const Eigen::MatrixXd X = lanczos.eigenvectors();
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(X.transpose() * (K * X),
                                                                         X.transpose() * (M * X));
    if (ritz.info() != Eigen::Success) return std::nullopt;
    Eigen::MatrixXd modes = X * ritz.eigenvectors();
    if (!modes.allFinite()) return std::nullopt;
    return modes;
  } catch (const std::runtime_error&) {  // Spectra throws where an inner factorisation or eigensolver fails
    return std::nullopt;
  }
}

/// The `count` lowest modes of K φ = ω² M φ (K, M symmetric positive definite), M-orthonormal,
/// ascending. Large problems: shift-invert Lanczos at σ = 0 (Spectra), then Rayleigh–Ritz in
/// the converged subspace so that the modes are M-orthonormal to round-off; small ones, most
/// of the spectrum, or where Lanczos fails on a problem the dense solver still takes: the
/// dense generalised solver.
Eigen::MatrixXd lowest_modes(const Sparse& K, const Sparse& M, int count)
{
  const Index n = K.rows();
  if (count == 0) return Eigen::MatrixXd(n, 0);
  if (n <= 200 || 3 * Index(count) + 40 >= n) return dense_lowest_modes(K, M, count);
  if (auto modes = lanczos_lowest_modes(K, M, count)) return *std::move(modes);
  if (n <= 4000) return dense_lowest_modes(K, M, count);
  throw NumericalError("the modal basis: shift-invert Lanczos did not converge for the " + std::to_string(count) +
                       " lowest modes of the arm with its hubs held");
}

}  // namespace

Eigen::MatrixXd craig_bampton_basis(const dae::MechanicalSystem& S, const std::vector<Index>& boundary, int modes,
                                    const Eigen::MatrixXd& loads)
{
  const Index n = S.n_dofs();
  std::vector<Index> interior, interior_position(std::size_t(n), -1), boundary_position(std::size_t(n), -1);
  for (Index j = 0; j < Index(boundary.size()); ++j) boundary_position[std::size_t(boundary[std::size_t(j)])] = j;
  for (Index i = 0; i < n; ++i)
    if (boundary_position[std::size_t(i)] < 0) {
      interior_position[std::size_t(i)] = Index(interior.size());
      interior.push_back(i);
    }
  const Index ni = Index(interior.size()), nb = Index(boundary.size());
  if (modes < 0 || modes > ni)
    throw ConfigError("craig_bampton_basis: the interior has " + std::to_string(ni) + " modes");
  if (loads.rows() != n) throw Error("craig_bampton_basis: loads must have one row per coordinate");
  const Sparse Mii = select(S.M, interior_position, ni, interior_position, ni);
  const Sparse Kii = select(S.K, interior_position, ni, interior_position, ni);
  const Sparse Kib = select(S.K, interior_position, ni, boundary_position, nb);
  const Eigen::SimplicialLDLT<Sparse> kii(Kii);
  if (kii.info() != Eigen::Success || !(kii.vectorD().minCoeff() > 0.0))
    throw NumericalError("the modal basis: the arm's stiffness with its hubs held is not positive definite to double "
                         "precision");

  // Fixed-boundary modes, M-orthonormal.
  const Eigen::MatrixXd Phi = lowest_modes(Kii, Mii, modes);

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
  const Eigen::MatrixXd boundary_response = -kii.solve(Eigen::MatrixXd(Kib));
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
  for (const auto& [part, c] :
       {std::pair{dae::Part::q, &cq}, std::pair{dae::Part::v, &cv}, std::pair{dae::Part::a, &ca}}) {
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
  // VᵀAV in extended precision: K's entries are about ω_max² times the stiffness of a smooth
  // shape, so K V loses log10(‖K‖ / k_shape) ≈ 6 digits to cancellation in double (the
  // reduced statics were exact only to 1e-10 at N = 64); long double keeps 3 more.
  using Extended = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const Extended Ve = V.cast<long double>();
  auto symmetric = [&](const Eigen::SparseMatrix<double>& A) -> Eigen::SparseMatrix<double> {
    const Extended P = Ve.transpose() * (A.cast<long double>() * Ve);  // O(nnz·m + n·m²): no dense n × n
    return Eigen::MatrixXd((0.5L * (P + P.transpose())).cast<double>()).sparseView();  // symmetric to the last bit
  };
  r.M = symmetric(S.M);
  r.K = symmetric(S.K);
  if (S.C.nonZeros() > 0) r.C = symmetric(S.C);
  else r.C.resize(V.cols(), V.cols());
  r.B = V.transpose() * S.B;
  r.G = Eigen::MatrixXd(S.G * V).sparseView();
  r.actuators = S.actuators;
  r.motions = S.motions;
  r.contact_row = S.contact_row;
  r.approach_coordinate = S.approach_coordinate;  // the hub coordinates keep their indices in V
  for (const auto& s : S.readings) r.readings.push_back({s.name, s.unit, project(s.functional, V)});
  return r;
}

}  // namespace flexarm::analysis
