#pragma once
/// @file The one abstract interface between a DAE and the integrator: F(t, y, ẏ) = 0.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flexarm::dae {

/// Compressed-sparse-column pattern of the iteration matrix ∂F/∂y + c_j ∂F/∂ẏ, fixed for a
/// whole run so that the sparse LU's symbolic factorisation is computed once.
struct JacobianPattern {
  Eigen::Index n = 0;
  std::vector<std::int64_t> col_ptr;    ///< n + 1 entries
  std::vector<std::int64_t> row_index;  ///< nnz entries, sorted within each column
  [[nodiscard]] std::size_t nnz() const { return row_index.size(); }
};

/// A fully implicit DAE F(t, y, ẏ) = 0 in the form SUNDIALS IDA solves.
class ResidualProblem {
 public:
  using ConstVector = Eigen::Ref<const Eigen::VectorXd>;
  using Vector = Eigen::Ref<Eigen::VectorXd>;

  virtual ~ResidualProblem() = default;
  [[nodiscard]] virtual Eigen::Index size() const = 0;
  /// r = F(t, y, ẏ). Pure: depends only on its arguments and on data the caller sets
  /// between integration intervals.
  virtual void residual(double t, const ConstVector& y, const ConstVector& yp, Vector r) const = 0;
  [[nodiscard]] virtual const JacobianPattern& jacobian_pattern() const = 0;
  /// Values of ∂F/∂y + c_j ∂F/∂ẏ in jacobian_pattern() order.
  virtual void jacobian_values(double t, double cj, const ConstVector& y, const ConstVector& yp,
                               double* values) const = 0;
  /// 1 for a differential component, 0 for an algebraic one (kept out of the error test).
  [[nodiscard]] virtual Eigen::VectorXd differential_ids() const = 0;
  /// What component i of y is, for messages (e.g. "v[3] (velocity)").
  [[nodiscard]] virtual std::string component_name(Eigen::Index i) const
  {
    return "component " + std::to_string(i) + " of the state";
  }
};

}  // namespace flexarm::dae
