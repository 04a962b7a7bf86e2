// dae::ClosedLoopDae's Jacobian: its sparsity pattern, fixed at construction (the DAE's
// constant blocks and the controller rows' reserved columns), and its values per call.
#include "flexarm/dae/closed_loop_dae.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "flexarm/error.hpp"
#include "triplets.hpp"

namespace flexarm::dae {

using Index = Eigen::Index;
using Triplet = Eigen::Triplet<double>;
using Sparse = Eigen::SparseMatrix<double>;

namespace {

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

/// The column of y (or, second true, of ẏ) that a functional's term reads.
std::pair<Index, bool> column_of(const StateLayout& L, const Functional::Term& term)
{
  switch (term.part) {
    case Part::q: return {L.q() + term.index, false};
    case Part::v: return {L.v() + term.index, false};
    case Part::a: return {L.v() + term.index, true};
    case Part::input: return {L.u() + term.index, false};
    case Part::multiplier: return {L.lambda() + term.index, false};
  }
  return {0, false};
}

/// Entries of ∂F/∂y and ∂F/∂ẏ.
struct Terms {
  std::vector<Triplet> y, yp;
};

/// The mechanics' rows, q̇ − v + Gᵀμ, M v̇ + C v + K q − B u − Gᵀλ, the command and state
/// rows' own diagonals, and the constraints G q, G v: constant.
void mechanics_terms(const MechanicalSystem& system, const StateLayout& L, Terms& t)
{
  const Index n = L.n_q;
  for (Index i = 0; i < n; ++i) {
    t.yp.emplace_back(L.q() + i, L.q() + i, 1.0);  // q̇
    t.y.emplace_back(L.q() + i, L.v() + i, -1.0);  // −v
  }
  append(t.y, system.G, L.q(), L.mu(), 1.0, /*transpose=*/true);  // +Gᵀμ
  append(t.y, system.K, L.v(), L.q());
  if (system.C.nonZeros() > 0) append(t.y, system.C, L.v(), L.v());
  append(t.yp, system.M, L.v(), L.v());
  for (Index a = 0; a < L.n_inputs; ++a)
    for (Index i = 0; i < n; ++i)
      if (system.B(i, a) != 0.0) t.y.emplace_back(L.v() + i, L.u() + a, -system.B(i, a));
  append(t.y, system.G, L.v(), L.lambda(), -1.0, /*transpose=*/true);  // −Gᵀλ
  for (Index a = 0; a < L.n_inputs; ++a) t.y.emplace_back(L.u() + a, L.u() + a, 1.0);
  for (Index s = 0; s < L.n_states; ++s) t.yp.emplace_back(L.x() + s, L.x() + s, 1.0);
  append(t.y, system.G, L.lambda(), L.q());
  append(t.y, system.G, L.mu(), L.v());
}

/// The instrument's rows, ṡ₁ − s₂ = 0 and ṡ₂ + 2ζω s₂ + ω² s₁ − ω² m = 0: constant.
void filter_terms(double w, const Functional& input, const StateLayout& L, Terms& t)
{
  const Index s1 = L.s(), s2 = L.s() + 1;
  t.yp.emplace_back(s1, s1, 1.0);
  t.y.emplace_back(s1, s2, -1.0);
  t.yp.emplace_back(s2, s2, 1.0);
  t.y.emplace_back(s2, s2, OutputFilter::two_zeta() * w);
  t.y.emplace_back(s2, s1, w * w);
  for (const auto& term : input.terms) {
    const auto [col, in_yp] = column_of(L, term);
    (in_yp ? t.yp : t.y).emplace_back(s2, col, -w * w * term.coefficient);
  }
}

/// The controller's rows r (u rows, then x rows): their row of the DAE, and whether a command
/// drives it (the u row of an actuator no command drives is u = 0).
Index controller_row(const StateLayout& L, Index r) { return r < L.n_inputs ? L.u() + r : L.x() + (r - L.n_inputs); }
bool driven(const StateLayout& L, const std::vector<Index>& command_of_actuator, Index r)
{
  return r >= L.n_inputs || command_of_actuator[std::size_t(r)] >= 0;
}

/// The controller rows may depend on the readings' columns and on every state. The pattern
/// reserves the columns of every reading the model declares, not only the bound ones: one
/// pattern per model whichever controller is bound, and so one sparse-LU ordering (a handful
/// of structural zeros; pruning them changes traces at the round-off level).
std::vector<Triplet> reserved_controller_terms(const MechanicalSystem& system, const StateLayout& L,
                                               const std::vector<Index>& command_of_actuator)
{
  std::vector<Triplet> reserved;
  for (Index r = 0; r < L.n_inputs + L.n_states; ++r) {
    if (!driven(L, command_of_actuator, r)) continue;
    for (const auto& reading : system.readings)
      for (const auto& term : reading.functional.terms)
        reserved.emplace_back(controller_row(L, r), column_of(L, term).first, 0.0);
    for (Index s = 0; s < L.n_states; ++s) reserved.emplace_back(controller_row(L, r), L.x() + s, 0.0);
  }
  return reserved;
}

/// The contact row's entries of ∂F/∂y in a mode held by a law: λ_c + k G_c q + c G_c v = 0
/// and μ_c = 0 (k = c = 0: open). `y` is the rigid closed mode's; the result replaces its
/// λ_c and μ_c rows.
std::vector<Triplet> contact_law_terms(const std::vector<Triplet>& y, const MechanicalSystem& system,
                                       const StateLayout& L, double k, double c)
{
  const Index lc = L.lambda() + system.contact_row, mc = L.mu() + system.contact_row;
  std::vector<Triplet> out;
  for (const auto& e : y)
    if (e.row() != lc && e.row() != mc) out.push_back(e);
  out.emplace_back(lc, lc, 1.0);
  out.emplace_back(mc, mc, 1.0);
  for (Index j = 0; j < system.G.outerSize(); ++j)
    for (Sparse::InnerIterator it(system.G, j); it; ++it)
      if (it.row() == system.contact_row) {
        out.emplace_back(lc, L.q() + j, k * it.value());
        out.emplace_back(lc, L.v() + j, c * it.value());
      }
  return out;
}

}  // namespace

void ClosedLoopDae::build_jacobian_pattern()
{
  const StateLayout& L = layout_;
  Terms constant;
  mechanics_terms(system_, L, constant);
  if (L.n_filter > 0) filter_terms(filter_.bandwidth, *filter_input_, L, constant);
  std::vector<Triplet> reserved = reserved_controller_terms(system_, L, command_of_actuator_);
  if (!contact_.unilateral) {
    fix_pattern(constant.y, constant.yp, reserved);
    index_controller_slots();
    return;
  }
  // One pattern for every mode: the union of their entries.
  const std::vector<Triplet> open = contact_law_terms(constant.y, system_, L, 0.0, 0.0);
  const std::vector<Triplet> closed =
      contact_.surface.rigid()
          ? constant.y
          : contact_law_terms(constant.y, system_, L, contact_.surface.stiffness, contact_.surface.damping);
  for (const auto* mode : std::initializer_list<const std::vector<Triplet>*>{&open, &closed, &constant.y})
    for (const auto& e : *mode) reserved.emplace_back(e.row(), e.col(), 0.0);
  fix_pattern(closed, constant.yp, reserved);
  values_y_closed_ = values_y_;
  values_y_open_ = on_pattern(structure_, open);
  index_controller_slots();
}


void ClosedLoopDae::fix_pattern(const std::vector<Triplet>& y, const std::vector<Triplet>& yp,
                                const std::vector<Triplet>& reserved)
{
  const Index N = layout_.size();
  std::vector<Triplet> all;
  all.reserve(y.size() + yp.size() + reserved.size());
  for (const auto* t : {&y, &yp, &reserved})
    for (const auto& e : *t) all.emplace_back(e.row(), e.col(), 1.0);
  structure_.resize(N, N);
  structure_.setFromTriplets(all.begin(), all.end());
  structure_.makeCompressed();
  values_y_ = on_pattern(structure_, y);
  values_yp_ = on_pattern(structure_, yp);
  pattern_.n = N;
  pattern_.col_ptr.assign(structure_.outerIndexPtr(), structure_.outerIndexPtr() + N + 1);
  pattern_.row_index.assign(structure_.innerIndexPtr(), structure_.innerIndexPtr() + structure_.nonZeros());
}

void ClosedLoopDae::index_controller_slots()
{
  const StateLayout& L = layout_;
  const Index n_ctrl_rows = L.n_inputs + L.n_states;
  reading_entries_.assign(std::size_t(n_ctrl_rows), std::vector<std::vector<Entry>>(readings_.size()));
  state_slots_.assign(std::size_t(n_ctrl_rows), std::vector<std::int64_t>(std::size_t(L.n_states)));
  for (Index r = 0; r < n_ctrl_rows; ++r) {
    if (!driven(L, command_of_actuator_, r)) continue;
    const Index row = controller_row(L, r);
    for (std::size_t k = 0; k < readings_.size(); ++k)
      for (const auto& term : system_.readings[std::size_t(readings_[k])].functional.terms) {
        const auto [col, in_yp] = column_of(L, term);
        reading_entries_[std::size_t(r)][k].push_back(
            {slot_of(structure_, row, col), in_yp ? 0.0 : term.coefficient, in_yp ? term.coefficient : 0.0});
      }
    for (Index s = 0; s < L.n_states; ++s)
      state_slots_[std::size_t(r)][std::size_t(s)] = slot_of(structure_, row, L.x() + s);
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
      const double s = is_input ? lin.command_by_reading(row, Index(k)) : lin.rate_by_reading(row, Index(k));
      if (s == 0.0) continue;
      for (const Entry& e : reading_entries_[std::size_t(r)][k]) values[e.slot] -= s * (e.by_y + cj * e.by_yp);
    }
    for (Index s = 0; s < L.n_states; ++s) {
      const double d = is_input ? lin.command_by_state(row, s) : lin.rate_by_state(row, s);
      values[state_slots_[std::size_t(r)][std::size_t(s)]] -= d;
    }
  }
}

void ClosedLoopDae::jacobian_parts(double t, const ConstVector& y, const ConstVector& yp, Sparse& dF_dy,
                                   Sparse& dF_dyp) const
{
  dF_dy = structure_;
  dF_dyp = structure_;
  jacobian_values(t, 0.0, y, yp, dF_dy.valuePtr());
  jacobian_values(t, 1.0, y, yp, dF_dyp.valuePtr());
  const auto nnz = std::size_t(structure_.nonZeros());
  for (std::size_t k = 0; k < nnz; ++k) dF_dyp.valuePtr()[k] -= dF_dy.valuePtr()[k];
}

}  // namespace flexarm::dae
