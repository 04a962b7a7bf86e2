#include "flexarm/analysis/modes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include "flexarm/analysis/null_space.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

namespace {

/// M, K and G on the coordinates not in `locked`, and those coordinates.
struct FreePart {
  std::vector<Eigen::Index> free;
  Eigen::MatrixXd M, K, G;

  FreePart(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked)
  {
    for (Eigen::Index i = 0; i < S.n_dofs(); ++i)
      if (std::find(locked.begin(), locked.end(), i) == locked.end()) free.push_back(i);
    const Eigen::MatrixXd Mf(S.M), Kf(S.K), Gf(S.G);
    M = Mf(free, free);
    K = Kf(free, free);
    G = Gf(Eigen::indexing::all, free);
  }
};

using Sparse = Eigen::SparseMatrix<double>;

/// The rows of G, then one row e_iᵀ per locked coordinate that no row of G holds alone
/// already (a locked drive's row): the homogeneous constraints of the modes.
Sparse constraint_rows(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked)
{
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index c = 0; c < S.G.outerSize(); ++c)
    for (Sparse::InnerIterator it(S.G, c); it; ++it)
      if (it.value() != 0.0) t.emplace_back(it.row(), it.col(), it.value());
  Eigen::Index rows = S.G.rows();
  const std::vector<Eigen::Index> held = held_by_constraints(S, locked);
  for (const Eigen::Index i : locked)
    if (std::find(held.begin(), held.end(), i) == held.end()) t.emplace_back(rows++, i, 1.0);
  Sparse C(rows, S.n_dofs());
  C.setFromTriplets(t.begin(), t.end());
  return C;
}

/// How many rigid motions the constraints C leave: K's zero rows Z (coordinates no strain
/// touches) moved with the others held, dim null(C restricted to Z).
Eigen::Index rigid_motions(const Sparse& K, const Sparse& C)
{
  std::vector<Eigen::Index> zero;
  for (Eigen::Index j = 0; j < K.outerSize(); ++j) {
    bool any = false;
    for (Sparse::InnerIterator it(K, j); it && !any; ++it) any = it.value() != 0.0;
    if (!any) zero.push_back(j);
  }
  if (zero.empty()) return 0;
  const Eigen::MatrixXd CZ = Eigen::MatrixXd(C)(Eigen::indexing::all, zero);
  return Eigen::Index(zero.size()) - Eigen::FullPivLU<Eigen::MatrixXd>(CZ).rank();
}

/// A shift α > 0 far below the stiffest mode and far above K's round-off, for a K that is only
/// semi-definite on the constraints: K + αM is then definite and the low modes keep their digits.
double stiffness_shift(const Sparse& K, const Sparse& M)
{
  double ratio = 0.0;
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    if (M.coeff(i, i) > 0.0) ratio = std::max(ratio, K.coeff(i, i) / M.coeff(i, i));
  return 1e-8 * ratio;
}

/// A sparse basis T of null(C) by elimination: each row of C solved for one pivot coordinate
/// (partial pivoting on the few columns the rows touch), every other coordinate its own column.
/// T keeps K's sparsity up to the pivots' rows, so TᵀKT factorises as K does: Cholesky, not an
/// indefinite saddle-point LU (whose pivots, for K entries of 1e13 beside constraint entries
/// of 1, lose the low modes).
Sparse sparse_null_space(const Sparse& C, Eigen::Index n)
{
  std::vector<Eigen::Index> support;
  for (Eigen::Index j = 0; j < C.outerSize(); ++j)
    for (Sparse::InnerIterator it(C, j); it; ++it)
      if (std::find(support.begin(), support.end(), it.col()) == support.end()) support.push_back(it.col());
  std::sort(support.begin(), support.end());
  const Eigen::Index c = C.rows(), k = Eigen::Index(support.size());
  Eigen::MatrixXd R = Eigen::MatrixXd(C)(Eigen::indexing::all, support);  // c × k, reduced in place
  std::vector<Eigen::Index> pivot_of_row;
  std::vector<bool> is_pivot(std::size_t(k), false);
  for (Eigen::Index r = 0; r < c; ++r) {
    Eigen::Index col = -1;
    double best = 0.0;
    for (Eigen::Index j = 0; j < k; ++j)
      if (!is_pivot[std::size_t(j)] && std::abs(R(r, j)) > best) best = std::abs(R(r, j)), col = j;
    if (col < 0 || best <= 1e-12 * R.row(r).cwiseAbs().maxCoeff() || best == 0.0)
      throw Error("natural_modes: the constraint rows are dependent");
    R.row(r) /= R(r, col);
    for (Eigen::Index o = 0; o < c; ++o)
      if (o != r) R.row(o) -= R(o, col) * R.row(r);
    is_pivot[std::size_t(col)] = true;
    pivot_of_row.push_back(col);
  }
  // Columns of T: the coordinates that are not pivots, in order.
  std::vector<Eigen::Index> column(std::size_t(n), -1);
  Eigen::Index m = 0;
  std::vector<bool> pivot_coordinate(std::size_t(n), false);
  for (Eigen::Index r = 0; r < c; ++r)
    pivot_coordinate[std::size_t(support[std::size_t(pivot_of_row[std::size_t(r)])])] = true;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!pivot_coordinate[std::size_t(i)]) column[std::size_t(i)] = m++;
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < n; ++i)
    if (column[std::size_t(i)] >= 0) t.emplace_back(i, column[std::size_t(i)], 1.0);
  for (Eigen::Index r = 0; r < c; ++r) {  // x_pivot = −Σ R(r, j) x_j over the free support columns
    const Eigen::Index p = support[std::size_t(pivot_of_row[std::size_t(r)])];
    for (Eigen::Index j = 0; j < k; ++j)
      if (!is_pivot[std::size_t(j)] && R(r, j) != 0.0)
        t.emplace_back(p, column[std::size_t(support[std::size_t(j)])], -R(r, j));
  }
  Sparse T(n, m);
  T.setFromTriplets(t.begin(), t.end());
  return T;
}

NaturalModes dense_modes(const dae::MechanicalSystem& S, const Sparse& C, int count)
{
  const Eigen::Index n = S.n_dofs();
  const Sparse T = sparse_null_space(C, n);
  const Eigen::MatrixXd Mr(Sparse(T.transpose() * S.M * T));  // dense m × m only: no n × n copy
  Eigen::MatrixXd Kr(Sparse(T.transpose() * S.K * T));
  // M x = μ (K + αM) x: the lowest frequencies are the largest μ, which a Cholesky-based
  // solver gets to full relative precision (K x = ω² M x would lose λ_max/λ_min · ε in them).
  const double alpha = Eigen::LLT<Eigen::MatrixXd>(Kr).info() == Eigen::Success ? 0.0 : stiffness_shift(S.K, S.M);
  Kr += alpha * Mr;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mr, Kr);
  if (eig.info() != Eigen::Success) throw Error("natural_modes: eigensolver failed (is M definite?)");
  const Eigen::Index m = std::min<Eigen::Index>(count, T.cols());
  NaturalModes out;
  out.method = "dense";
  out.shift = alpha;
  out.omega.resize(m);
  out.shapes.resize(n, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Index k = T.cols() - 1 - j;  // μ ascending: 1/(ω² + α) descending at the end
    out.omega[j] = std::sqrt(std::max(0.0, 1.0 / eig.eigenvalues()[k] - alpha));
    const Eigen::VectorXd x = T * eig.eigenvectors().col(k);
    out.shapes.col(j) = x / std::sqrt(x.dot(S.M * x));
  }
  return out;
}

NaturalModes lanczos_modes(const dae::MechanicalSystem& S, const Sparse& C, int count)
{
  const Eigen::Index n = S.n_dofs();
  const Sparse T = sparse_null_space(C, n);
  const Sparse Kr = Sparse(T.transpose() * S.K * T), Mr = Sparse(T.transpose() * S.M * T);
  const Eigen::Index free = T.cols();
  const Eigen::Index nev = std::min<Eigen::Index>(count, free - 1);
  const Eigen::Index ncv = std::min(free, std::max(2 * nev + 1, nev + 20));
  // Shift-invert about 0, where the lowest modes are best separated (ν = 1/ω²); with rigid
  // modes K is singular there, and a small shift below zero keeps K − σM definite (the rigid
  // modes become the largest ν, the others nearly unchanged).
  const Eigen::SimplicialLDLT<Sparse> definite(Kr);
  const double sigma =
      definite.info() == Eigen::Success && definite.vectorD().minCoeff() > 0.0 ? 0.0 : -1e-4 * stiffness_shift(Kr, Mr);
  using Op = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  Op op(Kr, Mr);
  Spectra::SparseSymMatProd<double> bop(Mr);
  Spectra::SymGEigsShiftSolver<Op, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert> lanczos(
      op, bop, nev, ncv, sigma);
  lanczos.init();
  lanczos.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12);
  if (lanczos.info() != Spectra::CompInfo::Successful)
    throw Error("natural_modes: shift-invert Lanczos did not converge for the " + std::to_string(nev) +
                " lowest modes");
  // Rayleigh–Ritz in the converged subspace: M-orthonormal shapes whose Rayleigh quotients are
  // their ω² to round-off (Lanczos's tolerance is relative to the largest ν, a rigid mode's).
  const Eigen::MatrixXd V = lanczos.eigenvectors();
  const Eigen::MatrixXd KV = Kr * V, MV = Mr * V;
  const Eigen::MatrixXd Kv = V.transpose() * KV, Mv = V.transpose() * MV;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(0.5 * (Kv + Kv.transpose()),
                                                                       0.5 * (Mv + Mv.transpose()));
  if (ritz.info() != Eigen::Success) throw Error("natural_modes: the Rayleigh-Ritz step failed");
  const Eigen::MatrixXd X = T * (V * ritz.eigenvectors());  // ω² ascending
  NaturalModes out;
  out.method = "shift-invert Lanczos";
  out.shift = -sigma;
  out.omega.resize(nev);
  out.shapes.resize(n, nev);
  for (Eigen::Index j = 0; j < nev; ++j) {
    out.omega[j] = std::sqrt(std::max(0.0, ritz.eigenvalues()[j]));
    const Eigen::VectorXd x = X.col(j);
    out.shapes.col(j) = x / std::sqrt(x.dot(S.M * x));
  }
  return out;
}

}  // namespace

std::vector<Eigen::Index> held_by_constraints(const dae::MechanicalSystem& S,
                                              const std::vector<Eigen::Index>& candidates)
{
  std::vector<Eigen::Index> entries(std::size_t(S.G.rows()), 0);
  for (Eigen::Index c = 0; c < S.G.outerSize(); ++c)
    for (Sparse::InnerIterator it(S.G, c); it; ++it)
      if (it.value() != 0.0) ++entries[std::size_t(it.row())];
  std::vector<Eigen::Index> held;
  for (const Eigen::Index i : candidates) {
    bool alone = false;
    for (Sparse::InnerIterator it(S.G, i); it && !alone; ++it)
      alone = it.value() != 0.0 && entries[std::size_t(it.row())] == 1;
    if (alone) held.push_back(i);
  }
  return held;
}

ModesPlan plan_natural_modes(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked, int count,
                             EigenMethod method)
{
  if (count < 1) throw ConfigError("natural_modes: ask for at least one mode");
  ModesPlan p;
  const double n = double(S.n_dofs());
  p.coordinates = S.n_dofs() - constraint_rows(S, locked).rows();
  const Eigen::Index m = p.coordinates;
  p.method = method != EigenMethod::automatic                 ? method
             : m <= 1500 || 3 * Eigen::Index(count) + 40 >= m ? EigenMethod::dense
                                                              : EigenMethod::lanczos;
  // Measured on Morita's and Endo's arms, the slowest of them on a loaded 2-core machine
  // (docs/validation.md §11): the dense solver holds at most six m × m matrices (the reduced
  // pair, the Cholesky factor, the eigenvectors, workspace) and takes 6e-9 m³ s; Lanczos holds
  // about 4.4 n × ncv doubles (the Krylov basis, the Ritz step's products) and takes
  // 3.5e-6 n·ncv s (restarts included) plus, for many modes, the dense 6e-9 ncv³ s of its
  // projected problems.
  if (p.method == EigenMethod::dense) {
    p.modes = std::min<Eigen::Index>(count, m);
    p.memory_bytes = 6.0 * 8.0 * double(m) * double(m) + 200.0 * n;
    p.seconds = 6e-9 * double(m) * double(m) * double(m);
  } else {
    p.modes = std::max<Eigen::Index>(0, std::min<Eigen::Index>(count, m - 1));
    const double ncv = double(std::min(m, std::max(2 * p.modes + 1, p.modes + 20)));
    p.memory_bytes = 4.4 * 8.0 * n * ncv + 400.0 * n;
    p.seconds = 3.5e-6 * n * ncv + 6e-9 * ncv * ncv * ncv;
  }
  return p;
}

NaturalModes natural_modes(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked, int count,
                           EigenMethod method)
{
  const ModesPlan plan = plan_natural_modes(S, locked, count, method);
  const Sparse C = constraint_rows(S, locked);
  NaturalModes modes = plan.method == EigenMethod::dense ? dense_modes(S, C, count) : lanczos_modes(S, C, count);
  modes.rigid = std::min(rigid_motions(S.K, C), modes.omega.size());
  // One sign per shape: its largest entry positive (shapes are defined up to sign).
  for (Eigen::Index j = 0; j < modes.shapes.cols(); ++j) {
    Eigen::Index at = 0;
    modes.shapes.col(j).cwiseAbs().maxCoeff(&at);
    if (modes.shapes(at, j) < 0.0) modes.shapes.col(j) *= -1.0;
  }
  return modes;
}

Eigen::VectorXd frequency_roundoff(const NaturalModes& modes, const dae::MechanicalSystem& S, const FeMesh* mesh)
{
  const bool own = !mesh || mesh->K.size() == 0;
  const Sparse& K = own ? S.K : mesh->K;
  const Sparse& M = own ? S.M : mesh->M;
  // Σ |A_ij| |x_i| |x_j| over the stored entries.
  auto absolute_form = [](const Sparse& A, const Eigen::VectorXd& x) {
    double sum = 0.0;
    for (Eigen::Index c = 0; c < A.outerSize(); ++c)
      for (Sparse::InnerIterator it(A, c); it; ++it) sum += std::abs(it.value() * x[it.row()] * x[it.col()]);
    return sum;
  };
  constexpr double eps = std::numeric_limits<double>::epsilon();
  Eigen::VectorXd bound(modes.omega.size());
  for (Eigen::Index j = 0; j < modes.omega.size(); ++j) {
    const Eigen::VectorXd x = own || mesh->basis.size() == 0 ? Eigen::VectorXd(modes.shapes.col(j))
                                                             : Eigen::VectorXd(mesh->basis * modes.shapes.col(j));
    const double w = modes.omega[j], lambda = w * w;
    const double delta = eps * (absolute_form(K, x) + (lambda + modes.shift) * absolute_form(M, x));
    bound[j] = std::sqrt(lambda + delta) - w;
  }
  return bound;
}

std::vector<double> constrained_modes(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked,
                                      int count)
{
  const Eigen::VectorXd omega = natural_modes(S, locked, count, EigenMethod::dense).omega;
  return {omega.data(), omega.data() + omega.size()};
}

Eigen::MatrixXd modal_damping(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked, double zeta)
{
  if (!(zeta >= 0.0)) throw ConfigError("modal_damping: the damping ratio must be >= 0");
  const FreePart p(S, locked);
  const Eigen::MatrixXd T = null_space(p.G);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(T.transpose() * p.K * T, T.transpose() * p.M * T);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0.0)
    throw Error("modal_damping: the constrained stiffness is not positive definite");
  const Eigen::MatrixXd MTPhi = p.M * T * eig.eigenvectors();
  const Eigen::VectorXd two_zeta_omega = 2.0 * zeta * eig.eigenvalues().cwiseSqrt();
  const Eigen::MatrixXd c = MTPhi * two_zeta_omega.asDiagonal() * MTPhi.transpose();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(S.n_dofs(), S.n_dofs());
  C(p.free, p.free) = 0.5 * (c + c.transpose());  // symmetric to the last bit
  return C;
}

}  // namespace flexarm::analysis
