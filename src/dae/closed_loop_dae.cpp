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

/// Appends `scale`·A with its entries shifted by (row0, col0).
void append(std::vector<Triplet>& out, const Sparse& A, Index row0, Index col0, double scale = 1.0,
            bool transpose = false)
{
  for (Index j = 0; j < A.outerSize(); ++j)
    for (Sparse::InnerIterator it(A, j); it; ++it) {
      const Index r = transpose ? it.col() : it.row();
      const Index c = transpose ? it.row() : it.col();
      out.emplace_back(row0 + r, col0 + c, scale * it.value());
    }
}

/// The values of the triplets `t` laid on the pattern of `structure` (a superset of theirs).
std::vector<double> on_pattern(const Sparse& structure, const std::vector<Triplet>& t)
{
  Sparse A(structure.rows(), structure.cols());
  A.setFromTriplets(t.begin(), t.end());
  std::vector<double> values(std::size_t(structure.nonZeros()), 0.0);
  const auto* rows = structure.innerIndexPtr();
  for (Index j = 0; j < structure.outerSize(); ++j) {
    auto p = structure.outerIndexPtr()[j];
    for (Sparse::InnerIterator it(A, j); it; ++it) {
      while (rows[p] < it.row()) ++p;
      values[std::size_t(p)] = it.value();
    }
  }
  return values;
}

std::int64_t slot_of(const Sparse& structure, Index row, Index col)
{
  const auto* begin = structure.innerIndexPtr() + structure.outerIndexPtr()[col];
  const auto* end = structure.innerIndexPtr() + structure.outerIndexPtr()[col + 1];
  const auto* it = std::lower_bound(begin, end, int(row));
  if (it == end || *it != row) throw Error("ClosedLoopDae: Jacobian slot missing (internal error)");
  return it - structure.innerIndexPtr();
}

}  // namespace

ClosedLoopDae::ClosedLoopDae(const MechanicalSystem& system, const control::Controller& controller,
                             const OutputFilter& filter)
    : system_(system), controller_(controller), filter_(filter)
{
  if (!(filter.bandwidth >= 0.0)) throw Error("ClosedLoopDae: the filter bandwidth must be >= 0");
  if (system.B.rows() != system.n_dofs() || Index(system.actuators.size()) != system.B.cols())
    throw Error("ClosedLoopDae: B must be n_dofs x n_actuators, one column per declared actuator");
  // Bind by name, once: the residual and Jacobian only ever see indices.
  const std::string who = "controller " + controller.name();
  command_of_actuator_.assign(std::size_t(system.n_actuators()), -1);
  try {
    for (const auto& name : controller.readings()) {
      (void)system.reading(name);  // throws, naming the declared readings
      readings_.push_back(system.find_reading(name));
    }
    for (const auto& name : controller.actuators()) {
      const Index a = system.actuator(name);
      if (command_of_actuator_[std::size_t(a)] >= 0) throw ConfigError("actuator '" + name + "' is commanded twice");
      command_of_actuator_[std::size_t(a)] = Index(commands_.size());
      commands_.push_back(a);
    }
  } catch (const ConfigError& e) {
    throw ConfigError(who + ": " + e.what());
  }
  if (filter.bandwidth > 0.0) filter_input_ = &system.reading(filter.reading).functional;
  layout_.n_q = system.n_dofs();
  layout_.n_states = controller.n_states();
  layout_.n_filter = filter.bandwidth > 0.0 ? 2 : 0;
  layout_.n_inputs = system.n_actuators();
  layout_.n_constraints = system.n_constraints();
  disturbance_ = Eigen::VectorXd::Zero(system.n_actuators());
  m_.setZero(Index(readings_.size()));
  u_.setZero(Index(commands_.size()));
  g_.setZero(layout_.n_states);
  lin_.resize(Index(commands_.size()), Index(readings_.size()), layout_.n_states);
  const StateLayout& L = layout_;
  const Index n = L.n_q, N = L.size();

  std::vector<Triplet> ty, typ, tctrl;
  for (Index i = 0; i < n; ++i) {
    typ.emplace_back(L.q() + i, L.q() + i, 1.0);  // q̇
    ty.emplace_back(L.q() + i, L.v() + i, -1.0);  // −v
  }
  append(ty, system.G, L.q(), L.mu(), 1.0, /*transpose=*/true);  // +Gᵀμ
  append(ty, system.K, L.v(), L.q());
  if (system.C.nonZeros() > 0) append(ty, system.C, L.v(), L.v());
  append(typ, system.M, L.v(), L.v());
  for (Index a = 0; a < L.n_inputs; ++a)
    for (Index i = 0; i < n; ++i)
      if (system.B(i, a) != 0.0) ty.emplace_back(L.v() + i, L.u() + a, -system.B(i, a));
  append(ty, system.G, L.v(), L.lambda(), -1.0, /*transpose=*/true);  // −Gᵀλ
  for (Index a = 0; a < L.n_inputs; ++a) ty.emplace_back(L.u() + a, L.u() + a, 1.0);
  for (Index s = 0; s < L.n_states; ++s) typ.emplace_back(L.x() + s, L.x() + s, 1.0);
  append(ty, system.G, L.lambda(), L.q());
  append(ty, system.G, L.mu(), L.v());

  auto column_of = [&](const Functional::Term& term) -> std::pair<Index, bool> {  // (col, in ẏ)
    switch (term.part) {
      case Part::q: return {L.q() + term.index, false};
      case Part::v: return {L.v() + term.index, false};
      case Part::a: return {L.v() + term.index, true};
      case Part::input: return {L.u() + term.index, false};
      case Part::multiplier: return {L.lambda() + term.index, false};
    }
    return {0, false};
  };

  if (L.n_filter > 0) {  // ṡ₁ − s₂ = 0,  ṡ₂ + 2ζω s₂ + ω² s₁ − ω² m = 0
    const double w = filter.bandwidth;
    const Index s1 = L.s(), s2 = L.s() + 1;
    typ.emplace_back(s1, s1, 1.0);
    ty.emplace_back(s1, s2, -1.0);
    typ.emplace_back(s2, s2, 1.0);
    ty.emplace_back(s2, s2, OutputFilter::two_zeta() * w);
    ty.emplace_back(s2, s1, w * w);
    for (const auto& term : filter_input_->terms) {
      const auto [col, in_yp] = column_of(term);
      (in_yp ? typ : ty).emplace_back(s2, col, -w * w * term.coefficient);
    }
  }

  // Controller rows (u, then x) may depend on the readings' columns and on every state. The
  // pattern reserves the columns of every reading the model declares, not only the bound
  // ones: one pattern per model whichever controller is bound, and so one sparse-LU ordering
  // (a handful of structural zeros; pruning them changes traces at the round-off level).
  // The u row of an actuator no command drives is u = 0.
  const Index n_ctrl_rows = L.n_inputs + L.n_states;
  auto ctrl_row = [&](Index r) { return r < L.n_inputs ? L.u() + r : L.x() + (r - L.n_inputs); };
  auto driven = [&](Index r) { return r >= L.n_inputs || command_of_actuator_[std::size_t(r)] >= 0; };
  for (Index r = 0; r < n_ctrl_rows; ++r) {
    if (!driven(r)) continue;
    for (const auto& reading : system.readings)
      for (const auto& term : reading.functional.terms)
        tctrl.emplace_back(ctrl_row(r), column_of(term).first, 0.0);
    for (Index s = 0; s < L.n_states; ++s) tctrl.emplace_back(ctrl_row(r), L.x() + s, 0.0);
  }

  std::vector<Triplet> all;
  all.reserve(ty.size() + typ.size() + tctrl.size());
  for (const auto* t : {&ty, &typ, &tctrl})
    for (const auto& e : *t) all.emplace_back(e.row(), e.col(), 1.0);
  structure_.resize(N, N);
  structure_.setFromTriplets(all.begin(), all.end());
  structure_.makeCompressed();
  values_y_ = on_pattern(structure_, ty);
  values_yp_ = on_pattern(structure_, typ);

  pattern_.n = N;
  pattern_.col_ptr.assign(structure_.outerIndexPtr(), structure_.outerIndexPtr() + N + 1);
  pattern_.row_index.assign(structure_.innerIndexPtr(), structure_.innerIndexPtr() + structure_.nonZeros());

  reading_entries_.assign(std::size_t(n_ctrl_rows), std::vector<std::vector<Entry>>(readings_.size()));
  state_slots_.assign(std::size_t(n_ctrl_rows), std::vector<std::int64_t>(std::size_t(L.n_states)));
  for (Index r = 0; r < n_ctrl_rows; ++r) {
    if (!driven(r)) continue;
    for (std::size_t k = 0; k < readings_.size(); ++k)
      for (const auto& term : system.readings[std::size_t(readings_[k])].functional.terms) {
        const auto [col, in_yp] = column_of(term);
        reading_entries_[std::size_t(r)][k].push_back(
            {slot_of(structure_, ctrl_row(r), col), in_yp ? 0.0 : term.coefficient,
             in_yp ? term.coefficient : 0.0});
      }
    for (Index s = 0; s < L.n_states; ++s)
      state_slots_[std::size_t(r)][std::size_t(s)] = slot_of(structure_, ctrl_row(r), L.x() + s);
  }
}

void ClosedLoopDae::set_disturbance(const Eigen::VectorXd& d)
{
  if (d.size() != disturbance_.size()) throw Error("ClosedLoopDae: one disturbance per actuator");
  disturbance_ = d;
}

double ClosedLoopDae::read(const Functional& f, const ConstVector& y, const ConstVector& yp) const
{
  const StateLayout& L = layout_;
  double value = 0.0;
  for (const auto& term : f.terms) {
    double x = 0.0;
    switch (term.part) {
      case Part::q: x = y[L.q() + term.index]; break;
      case Part::v: x = y[L.v() + term.index]; break;
      case Part::a: x = yp[L.v() + term.index]; break;
      case Part::input: x = y[L.u() + term.index] + disturbance_[term.index]; break;
      case Part::multiplier: x = y[L.lambda() + term.index]; break;
    }
    value += term.coefficient * x;
  }
  return value;
}

void ClosedLoopDae::measure(const ConstVector& y, const ConstVector& yp) const
{
  for (std::size_t j = 0; j < readings_.size(); ++j) m_[Index(j)] = read(readings_[j], y, yp);
}

void ClosedLoopDae::residual(double t, const ConstVector& y, const ConstVector& yp, Vector r) const
{
  const StateLayout& L = layout_;
  const Index n = L.n_q, nc = L.n_constraints, ns = L.n_states, nu = L.n_inputs;
  const auto& S = system_;
  const auto q = y.segment(L.q(), n);
  const auto v = y.segment(L.v(), n);
  const auto x = y.segment(L.x(), ns);
  const auto u = y.segment(L.u(), nu);
  const auto lambda = y.segment(L.lambda(), nc);
  const auto mu = y.segment(L.mu(), nc);

  r.segment(L.q(), n) = yp.segment(L.q(), n) - v;
  r.segment(L.q(), n).noalias() += S.G.transpose() * mu;
  auto rv = r.segment(L.v(), n);
  rv.noalias() = S.M * yp.segment(L.v(), n);
  rv.noalias() += S.K * q;
  if (S.C.nonZeros() > 0) rv.noalias() += S.C * v;
  for (Index a = 0; a < nu; ++a)  // B(u + d), column by column: no temporary in the hot loop
    rv -= (u[a] + disturbance_[a]) * S.B.col(a);
  rv.noalias() -= S.G.transpose() * lambda;

  measure(y, yp);
  controller_.command(t, m_, x, u_);
  for (Index a = 0; a < nu; ++a) {
    const Index j = command_of_actuator_[std::size_t(a)];
    r[L.u() + a] = u[a] - (j >= 0 ? u_[j] : 0.0);
  }
  if (ns > 0) {
    controller_.state_rates(t, m_, x, g_);
    r.segment(L.x(), ns) = yp.segment(L.x(), ns) - g_;
  }
  if (L.n_filter > 0) {
    const double w = filter_.bandwidth, s1 = y[L.s()], s2 = y[L.s() + 1];
    r[L.s()] = yp[L.s()] - s2;
    r[L.s() + 1] = yp[L.s() + 1] + OutputFilter::two_zeta() * w * s2 + w * w * (s1 - read(*filter_input_, y, yp));
  }
  r.segment(L.lambda(), nc).noalias() = S.G * q;
  r.segment(L.mu(), nc).noalias() = S.G * v;
  for (std::size_t k = 0; k < S.motions.size(); ++k)  // G q = g(t), G v = ġ(t)
    if (S.motions[k]) {
      r[L.lambda() + Index(k)] -= S.motions[k]->value(t);
      r[L.mu() + Index(k)] -= S.motions[k]->rate(t);
    }
}

void ClosedLoopDae::jacobian_values(double t, double cj, const ConstVector& y, const ConstVector& yp,
                                    double* values) const
{
  const std::size_t nnz = values_y_.size();
  for (std::size_t k = 0; k < nnz; ++k) values[k] = values_y_[k] + cj * values_yp_[k];

  const StateLayout& L = layout_;
  measure(y, yp);
  controller_.linearize(t, m_, y.segment(L.x(), L.n_states), lin_);
  const control::Linearization& lin = lin_;
  const Index n_rows = L.n_inputs + L.n_states;
  for (Index r = 0; r < n_rows; ++r) {
    const bool is_input = r < L.n_inputs;
    const Index row = is_input ? command_of_actuator_[std::size_t(r)] : r - L.n_inputs;
    if (row < 0) continue;  // an actuator no command drives: u = 0, constant row
    for (std::size_t k = 0; k < readings_.size(); ++k) {
      const double s = is_input ? lin.command_by_reading(row, Index(k))
                                : lin.rate_by_reading(row, Index(k));
      if (s == 0.0) continue;
      for (const Entry& e : reading_entries_[std::size_t(r)][k])
        values[e.slot] -= s * (e.by_y + cj * e.by_yp);
    }
    for (Index s = 0; s < L.n_states; ++s) {
      const double d = is_input ? lin.command_by_state(row, s) : lin.rate_by_state(row, s);
      values[state_slots_[std::size_t(r)][std::size_t(s)]] -= d;
    }
  }
}

Eigen::VectorXd ClosedLoopDae::differential_ids() const
{
  const StateLayout& L = layout_;
  Eigen::VectorXd id = Eigen::VectorXd::Zero(L.size());
  id.segment(L.q(), 2 * L.n_q).setOnes();
  id.segment(L.x(), L.n_states + L.n_filter).setOnes();
  return id;
}

std::string ClosedLoopDae::newton_failure(const char* what, double t) const
{
  const std::string why = std::string(what) + ": Newton iteration did not converge";
  for (const auto& m : system_.motions) {
    if (!m) continue;
    const double g = m->value(t), rate = m->rate(t), acceleration = m->acceleration(t);
    if (!std::isfinite(g) || !std::isfinite(rate) || !std::isfinite(acceleration))
      return why + ": the prescribed motion " + m->describe() + " is not finite there (g = " + readable(g, 3) +
             ", dg/dt = " + readable(rate, 3) + ", d2g/dt2 = " + readable(acceleration, 3) +
             "): it changes faster than double precision can represent";
  }
  // A linear law converges in one Newton step (converged()); only a nonlinear one can fail
  // for want of continuity.
  if (!controller_.is_linear())
    return why + ": the controller " + controller_.name() + " is nonlinear; is it continuous at this state?";
  return why + " although the closed loop is linear: its equations are too badly scaled for double precision "
               "(an input far out of its range: a motion, a gain, a damping coefficient?)";
}

std::string ClosedLoopDae::component_name(Index i) const
{
  const StateLayout& L = layout_;
  struct Segment {
    Index end;
    const char *symbol, *meaning;
  };
  const Segment segments[] = {{L.v(), "q", "coordinate"},
                              {L.x(), "v", "velocity"},
                              {L.s(), "x", "controller state"},
                              {L.u(), "s", "force filter state"},
                              {L.lambda(), "u", "actuator command"},
                              {L.mu(), "lambda", "constraint multiplier"},
                              {L.size(), "mu", "constraint multiplier"}};
  Index first = 0;
  for (const Segment& p : segments) {
    if (i < p.end) return std::string(p.symbol) + "[" + std::to_string(i - first) + "] (" + p.meaning + ")";
    first = p.end;
  }
  return ResidualProblem::component_name(i);
}

void ClosedLoopDae::jacobian_parts(double t, const ConstVector& y, const ConstVector& yp,
                                   Sparse& dF_dy, Sparse& dF_dyp) const
{
  dF_dy = structure_;
  dF_dyp = structure_;
  jacobian_values(t, 0.0, y, yp, dF_dy.valuePtr());
  jacobian_values(t, 1.0, y, yp, dF_dyp.valuePtr());
  const auto nnz = std::size_t(structure_.nonZeros());
  for (std::size_t k = 0; k < nnz; ++k) dF_dyp.valuePtr()[k] -= dF_dy.valuePtr()[k];
}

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
    if (in_yp && col >= L.v() && col < L.u()) return col - L.v();  // v̇, ẋ, ṡ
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
    append(tr, system_.G, n + ns + nu, 0);
    Sparse A(nz, nz);
    A.setFromTriplets(tr.begin(), tr.end());
    residual(t, y, yp, r);
    Eigen::VectorXd f(nz);
    f.head(n + ns + nu) = r.segment(L.v(), n + ns + nu);
    f.tail(nc) = system_.G * yp.segment(L.v(), n);
    for (std::size_t k = 0; k < system_.motions.size(); ++k)  // G v̇ = g̈(t)
      if (system_.motions[k]) f[n + ns + nu + Index(k)] -= system_.motions[k]->acceleration(t);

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
