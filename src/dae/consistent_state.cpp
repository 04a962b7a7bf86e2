// dae::ClosedLoopDae's consistent states: the Newton solve that makes (y, ẏ) satisfy every
// equation at a time, the initial state from rest or the equilibrium, and the static state.
#include "flexarm/dae/closed_loop_dae.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>
#include <Eigen/SparseLU>

#include "flexarm/error.hpp"

namespace flexarm::dae {

using Index = Eigen::Index;
using Triplet = Eigen::Triplet<double>;
using Sparse = Eigen::SparseMatrix<double>;

namespace {

/// Sparse LU of a row- and column-equilibrated matrix: the arm's masses span eight decades
/// (torsion elements ~1e-7 kg·m², the hub ~1 kg·m²), which without scaling leaves the
/// saddle-point solves with relative errors near 1e-7.
class ScaledLu {
 public:
  ScaledLu(Sparse A, double t, const char* what)
  {
    row_ = Eigen::VectorXd::Zero(A.rows());
    col_ = Eigen::VectorXd::Zero(A.cols());
    for (Index j = 0; j < A.outerSize(); ++j)
      for (Sparse::InnerIterator it(A, j); it; ++it) row_[it.row()] = std::max(row_[it.row()], std::abs(it.value()));
    row_ = row_.unaryExpr([](double v) { return v > 0.0 ? 1.0 / v : 1.0; });
    for (Index j = 0; j < A.outerSize(); ++j)
      for (Sparse::InnerIterator it(A, j); it; ++it) col_[j] = std::max(col_[j], std::abs(row_[it.row()] * it.value()));
    col_ = col_.unaryExpr([](double v) { return v > 0.0 ? 1.0 / v : 1.0; });
    A = row_.asDiagonal() * A * col_.asDiagonal();
    lu_.compute(A);
    if (lu_.info() != Eigen::Success)
      throw SolverError(t, std::string(what) + ": the linear system is singular (" + lu_.lastErrorMessage() + ")");
  }
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::VectorXd& b)
  {
    return col_.asDiagonal() * lu_.solve(Eigen::VectorXd(row_.asDiagonal() * b));
  }

 private:
  Eigen::VectorXd row_, col_;
  Eigen::SparseLU<Sparse> lu_;
};

/// Newton stops when the step is negligible, or when it has stopped shrinking at the level of
/// round-off. That level is not small: v̇ = M⁻¹(Bu + Gᵀλ − Kq) cancels forces of order
/// ‖Kq‖ ≈ 1e3 N against masses down to 1e-7 kg, so its last digits are noise near 1e-7
/// relative. A linear law converges in the first step; the later ones only show that floor.
bool converged(double step, double last_step, double scale)
{
  if (step <= 1e-12 * scale) return true;
  return step > 0.25 * last_step && step <= 1e-5 * scale;
}

}  // namespace

void ClosedLoopDae::make_consistent(double t, Vector y, Vector yp) const
{
  const StateLayout& L = layout_;
  const Index n = L.n_q, ns = L.n_states + L.n_filter, nu = L.n_inputs, nc = L.n_constraints;
  y.segment(L.mu(), nc).setZero();
  yp.segment(L.q(), n) = y.segment(L.v(), n);
  yp.segment(L.u(), nu).setZero();
  yp.segment(L.lambda(), 2 * nc).setZero();

  // Unknowns z = (v̇, ẋ, ṡ, u, λ); equations: v, x, s and u rows, and G v̇ = 0.
  const Index nz = n + ns + nu + nc;
  auto unknown_of_column = [&](Index col, bool in_yp) -> Index {
    if (in_yp && col >= L.v() && col < L.u()) return col - L.v();             // v̇, ẋ, ṡ
    if (!in_yp && col >= L.u() && col < L.mu()) return col - L.u() + n + ns;  // u, λ
    return -1;
  };
  auto equation_of_row = [&](Index row) -> Index {
    return row >= L.v() && row < L.lambda() ? row - L.v() : -1;  // v, x, s, u rows
  };
  Eigen::VectorXd r(L.size());
  double last_step = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 20; ++iteration) {
    Sparse Jy, Jyp;
    jacobian_parts(t, y, yp, Jy, Jyp);
    std::vector<Triplet> tr;
    for (const auto* J : {&Jy, &Jyp}) {
      const bool in_yp = J == &Jyp;
      for (Index j = 0; j < J->outerSize(); ++j)
        for (Sparse::InnerIterator it(*J, j); it; ++it) {
          const Index e = equation_of_row(it.row()), z = unknown_of_column(j, in_yp);
          if (e >= 0 && z >= 0 && it.value() != 0.0) tr.emplace_back(e, z, it.value());
        }
    }
    const Index law_row = contact_by_law() ? system_.contact_row : -1;  // λ_c by the contact's law
    for (Index j = 0; j < system_.G.outerSize(); ++j)
      for (Sparse::InnerIterator it(system_.G, j); it; ++it)
        if (it.row() != law_row) tr.emplace_back(n + ns + nu + it.row(), j, it.value());
    if (law_row >= 0) tr.emplace_back(n + ns + nu + law_row, n + ns + nu + law_row, 1.0);
    Sparse A(nz, nz);
    A.setFromTriplets(tr.begin(), tr.end());
    residual(t, y, yp, r);
    Eigen::VectorXd f(nz);
    f.head(n + ns + nu) = r.segment(L.v(), n + ns + nu);
    f.tail(nc) = system_.G * yp.segment(L.v(), n);
    for (std::size_t k = 0; k < system_.motions.size(); ++k)  // G v̇ = g̈(t)
      if (system_.motions[k]) f[n + ns + nu + Index(k)] -= system_.motions[k]->acceleration(t);
    if (law_row >= 0) f[n + ns + nu + law_row] = r[L.lambda() + law_row];

    ScaledLu lu(std::move(A), t, "consistent initial conditions");
    const Eigen::VectorXd dz = lu.solve(f);
    yp.segment(L.v(), n + ns) -= dz.head(n + ns);
    y.segment(L.u(), nu + nc) -= dz.tail(nu + nc);
    const double scale = 1.0 + yp.segment(L.v(), n + ns).norm() + y.segment(L.u(), nu + nc).norm();
    const double step = dz.norm();
    if (converged(step, last_step, scale)) return;
    last_step = step;
  }
  throw SolverError(t, newton_failure("consistent initial conditions", t));
}

void ClosedLoopDae::initial_state(double t, Vector y, Vector yp) const
{
  y.setZero();
  yp.setZero();
  if (layout_.n_states > 0) controller_.initial_states(y.segment(layout_.x(), layout_.n_states));
  if (system_.has_motions()) {
    // At rest but where the motions start: the least-kinetic-energy q and v with G q = g(t),
    // G v = ġ(t) (q = M⁻¹Gᵀ(GM⁻¹Gᵀ)⁻¹g); zero when the motions start at rest at zero.
    const Index n = layout_.n_q, nc = layout_.n_constraints;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nc), gdot = g;
    for (std::size_t k = 0; k < system_.motions.size(); ++k)
      if (system_.motions[k]) {
        g[Index(k)] = system_.motions[k]->value(t);
        gdot[Index(k)] = system_.motions[k]->rate(t);
      }
    if (g.norm() > 0.0 || gdot.norm() > 0.0) {
      const Eigen::SparseLU<Sparse> mass(system_.M);
      const Eigen::MatrixXd MinvGt = mass.solve(Eigen::MatrixXd(system_.G.transpose()));
      const Eigen::MatrixXd S = Eigen::MatrixXd(system_.G) * MinvGt;
      const Eigen::PartialPivLU<Eigen::MatrixXd> Slu(S);
      y.segment(layout_.q(), n) = MinvGt * Slu.solve(g);
      y.segment(layout_.v(), n) = MinvGt * Slu.solve(gdot);
    }
  }
  make_consistent(t, y, yp);
  if (layout_.n_filter > 0) {  // the filter starts at rest at the initial reading
    y[layout_.s()] = read(*filter_input_, y, yp);
    make_consistent(t, y, yp);
  }
}

Eigen::VectorXd ClosedLoopDae::steady_state(double t) const
{
  if (system_.has_motions())
    throw ConfigError("a steady state needs time-independent constraints: this model has a prescribed motion "
                      "(start from rest instead)");
  const Index N = layout_.size();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(N), yp = Eigen::VectorXd::Zero(N), r(N);
  if (layout_.n_states > 0) controller_.initial_states(y.segment(layout_.x(), layout_.n_states));
  double last_step = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 50; ++iteration) {
    Sparse J = structure_;
    jacobian_values(t, 0.0, y, yp, J.valuePtr());
    residual(t, y, yp, r);
    ScaledLu lu(std::move(J), t, "steady state");
    const Eigen::VectorXd dy = lu.solve(r);
    y -= dy;
    const double step = dy.norm(), scale = 1.0 + y.norm();
    if (converged(step, last_step, scale)) return y;
    last_step = step;
  }
  throw SolverError(t, newton_failure("steady state", t));
}

}  // namespace flexarm::dae
