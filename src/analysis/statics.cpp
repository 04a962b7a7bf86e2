#include "flexarm/analysis/statics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/SparseLU>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

double StaticSolution::read(const dae::Functional& f, const Eigen::VectorXd& lambda) const
{
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(q.size());  // v = v̇ = 0
  return dae::evaluate(f, q, rest, rest, u, lambda);
}

StaticSolution static_solve(const dae::MechanicalSystem& S, const Eigen::VectorXd& lambda,
                            const std::vector<Eigen::Index>& free_actuators, const std::vector<HeldCoordinate>& held)
{
  using Sparse = Eigen::SparseMatrix<double>;
  const Eigen::Index n = S.n_dofs(), nf = Eigen::Index(free_actuators.size()), nc = S.n_constraints();
  const Eigen::Index nh = Eigen::Index(held.size());
  if (lambda.size() != nc) throw Error("static_solve: one multiplier per constraint");
  // Unknowns (q, u_free); equations K q − B_free u_free = Gᵀλ, G q = 0, q_held = value.
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index j = 0; j < S.K.outerSize(); ++j)
    for (Sparse::InnerIterator it(S.K, j); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
  for (Eigen::Index k = 0; k < nf; ++k)
    for (Eigen::Index i = 0; i < n; ++i) {
      const double b = S.B(i, free_actuators[std::size_t(k)]);
      if (b != 0.0) t.emplace_back(i, n + k, -b);
    }
  for (Eigen::Index j = 0; j < S.G.outerSize(); ++j)
    for (Sparse::InnerIterator it(S.G, j); it; ++it) t.emplace_back(n + it.row(), it.col(), it.value());
  for (Eigen::Index k = 0; k < nh; ++k) {
    if (held[std::size_t(k)].index < 0 || held[std::size_t(k)].index >= n)
      throw Error("static_solve: held coordinate out of range");
    t.emplace_back(n + nc + k, held[std::size_t(k)].index, 1.0);
  }
  const Eigen::Index size = n + nc + nh;
  if (n + nf != size)
    throw Error("static_solve: as many free actuators as constraints and held coordinates are needed");
  Sparse A(size, size);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
  for (Eigen::Index j = 0; j < S.G.outerSize(); ++j)
    for (Sparse::InnerIterator it(S.G, j); it; ++it) rhs[it.col()] += it.value() * lambda[it.row()];
  for (Eigen::Index k = 0; k < nh; ++k) rhs[n + nc + k] = held[std::size_t(k)].value;
  Eigen::SparseLU<Sparse> lu(A);
  if (lu.info() != Eigen::Success) throw Error("static_solve: singular static system");
  Eigen::VectorXd x = lu.solve(rhs);
  // Every equation to its own round-off (componentwise backward error below 1e-12): a load
  // 1e100 times a held coordinate's value would otherwise leave that value lost in the
  // others' round-off (the slider at s_d = 0.1 m came out 0 under f_d = 1e100 N). An equation
  // with nothing on its right (a coordinate held at 0) has no digits of its own to lose: the
  // others' round-off, ε·Σ|A_ij|·max|x|, is as close as it can come. Iterative refinement
  // restores what the factorisation allows; where it does not, no static state is resolved
  // in double precision.
  const Sparse absA = A.cwiseAbs();
  const Eigen::VectorXd row_size = absA * Eigen::VectorXd::Ones(size);
  auto backward_error = [&](const Eigen::VectorXd& r) {
    const Eigen::VectorXd scale = absA * x.cwiseAbs() + rhs.cwiseAbs();
    const double floor = std::numeric_limits<double>::epsilon() * x.cwiseAbs().maxCoeff();
    double worst = 0.0;
    for (Eigen::Index i = 0; i < size; ++i) {
      if (rhs[i] == 0.0 && std::abs(r[i]) <= floor * row_size[i]) continue;
      if (r[i] != 0.0) worst = std::max(worst, scale[i] > 0.0 ? std::abs(r[i]) / scale[i] : HUGE_VAL);
    }
    return worst;
  };
  if (!x.allFinite()) throw NumericalError("the static state is not finite (its loads overflow double precision)");
  Eigen::VectorXd r = rhs - A * x;
  for (int pass = 0; pass < 3 && backward_error(r) > 1e-12; ++pass) {
    x += lu.solve(r);
    r = rhs - A * x;
  }
  if (!x.allFinite() || backward_error(r) > 1e-12) {
    char what[200];
    std::snprintf(what, sizeof what,
                  "the static state: its equations hold only to %.2g of their own size (its loads "
                  "and held values lie too many orders of magnitude apart)",
                  backward_error(r));
    throw NumericalError(what);
  }

  StaticSolution s;
  s.q = x.head(n);
  s.u = Eigen::VectorXd::Zero(S.n_actuators());
  for (Eigen::Index k = 0; k < nf; ++k) s.u[free_actuators[std::size_t(k)]] = x[n + k];
  return s;
}

}  // namespace flexarm::analysis
