#pragma once
/// @file Trace rows straight from the state of the exact propagator.
#include <vector>

#include <Eigen/Core>

#include "flexarm/analysis/lti_closed_loop.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/trace/columns.hpp"

namespace flexarm::trace {

/// The trace columns as functions of the state z of an analysis::LtiClosedLoop, so that a
/// row costs O(n) per affine column instead of the several O(n·n_dofs) products of forming
/// the DAE's (y, ẏ) first. Affine columns (Column::Form::affine: affine in y, ẏ and
/// the disturbance d together) are one row of C z + c₀(d) each: C is found once by evaluating
/// the column at unit states, c₀ at each new d, and both are checked at a random state (a
/// column that is not affine throws Error).
/// Energies are evaluated at q = Qz, v = Vz, O(n·n_dofs): as ½zᵀHz − gᵀz + c with
/// H = QᵀW_qQ + VᵀW_vV they would cost as much and lose digits to the cancellation in W_qQ
/// (K's entries are ω_max² times its smooth modes' energies). Other columns are evaluated
/// from (y, ẏ) as in trace::evaluate.
class LinearRows {
 public:
  /// `loop` and `dae` (the same closed loop, whose disturbance is the current one) and
  /// `columns` must outlive this.
  LinearRows(const analysis::LtiClosedLoop& loop, const dae::ClosedLoopDae& dae, const std::vector<Column>& columns);

  /// The DAE's disturbance changed (a new interval), or the loop's constant part (a sampled
  /// law's held command): the affine columns' constants follow. `check`: verify every
  /// column's declared form again at a random state (it costs a few times the update).
  void update_disturbance(bool check = true);

  /// The affine columns' constants, found by the caller (by superposition: a sampled law's held
  /// command moves them linearly), in the order of affine_columns().
  void set_affine_constant(const Eigen::VectorXd& c) { affine_constant_ = c; }

  /// row = (t, columns at z); `row` is resized once and then reused.
  void evaluate(double t, const Eigen::VectorXd& z, std::vector<double>& row) const;

  /// The affine columns as C z + c₀ at the current disturbance: their indices in `columns`,
  /// C (one row each) and c₀ (for comparisons with other LTI tools, bench/).
  [[nodiscard]] const std::vector<std::size_t>& affine_columns() const { return affine_; }
  [[nodiscard]] const Eigen::MatrixXd& affine_by_z() const { return affine_by_z_; }
  [[nodiscard]] const Eigen::VectorXd& affine_constant() const { return affine_constant_; }

 private:
  /// The DAE's (y, ẏ) at z under the current disturbance, into y_, yp_.
  void form_dae_state(const Eigen::VectorXd& z) const;

  const analysis::LtiClosedLoop& loop_;
  const dae::ClosedLoopDae& dae_;
  const std::vector<Column>& columns_;
  std::vector<std::size_t> affine_, general_;  ///< column indices
  Eigen::MatrixXd affine_by_z_;                ///< one row per affine column
  Eigen::VectorXd affine_constant_;            ///< c₀ at the current disturbance
  std::vector<std::size_t> energies_;          ///< from q = loop_.q_by_z z.head(·), v = loop_.v_by_z z.segment(r, ·)
  mutable Eigen::VectorXd affine_values_, y_, yp_, q_, v_;
};

}  // namespace flexarm::trace
