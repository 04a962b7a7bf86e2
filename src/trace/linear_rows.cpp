#include "flexarm/trace/linear_rows.hpp"

#include <cmath>
#include <random>

#include "flexarm/error.hpp"

namespace flexarm::trace {

namespace {

/// A fixed pseudo-random state for the affinity checks.
Eigen::VectorXd probe_state(Eigen::Index n)
{
  std::mt19937 generator(20021);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd z(n);
  for (Eigen::Index i = 0; i < n; ++i) z[i] = uniform(generator);
  return z;
}

}  // namespace

LinearRows::LinearRows(const analysis::LtiClosedLoop& loop, const dae::ClosedLoopDae& dae,
                       const std::vector<Column>& columns)
    : loop_(loop), dae_(dae), columns_(columns)
{
  const Eigen::Index n = loop.size();
  for (std::size_t j = 0; j < columns.size(); ++j) {
    switch (columns[j].form) {
      case Column::Form::affine: affine_.push_back(j); break;
      case Column::Form::energy: energies_.push_back(j); break;
      case Column::Form::general: general_.push_back(j); break;
    }
  }
  // C column by column: the affine columns at z = e_i, less their values at z = 0.
  affine_by_z_.resize(Eigen::Index(affine_.size()), n);
  affine_constant_.resize(Eigen::Index(affine_.size()));
  form_dae_state(Eigen::VectorXd::Zero(n));
  for (std::size_t k = 0; k < affine_.size(); ++k)
    affine_constant_[Eigen::Index(k)] = columns[affine_[k]].value(dae, y_, yp_);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    e[i] = 1.0;
    form_dae_state(e);
    for (std::size_t k = 0; k < affine_.size(); ++k)
      affine_by_z_(Eigen::Index(k), i) = columns[affine_[k]].value(dae, y_, yp_) - affine_constant_[Eigen::Index(k)];
    e[i] = 0.0;
  }
  affine_values_.resize(Eigen::Index(affine_.size()));
  update_disturbance();
}

void LinearRows::update_disturbance(bool check)
{
  const Eigen::Index n = loop_.size();
  form_dae_state(Eigen::VectorXd::Zero(n));
  for (std::size_t k = 0; k < affine_.size(); ++k)
    affine_constant_[Eigen::Index(k)] = columns_[affine_[k]].value(dae_, y_, yp_);
  if (!check) return;

  // Every column that claims a form, against its value from (y, ẏ) at a state away from zero.
  const Eigen::VectorXd z = probe_state(n);
  std::vector<double> row;
  evaluate(0.0, z, row);
  form_dae_state(z);
  for (std::size_t j = 0; j < columns_.size(); ++j) {
    if (columns_[j].form == Column::Form::general) continue;
    const double direct = columns_[j].value(dae_, y_, yp_), mapped = row[j + 1];
    if (!(std::abs(direct - mapped) <= 1e-8 * (std::abs(direct) + std::abs(mapped)) + 1e-12))
      throw Error("trace column " + columns_[j].name + " is declared " +
                  (columns_[j].form == Column::Form::affine ? "affine" : "an energy") + " but its value is not (" +
                  std::to_string(direct) + " from the state, " + std::to_string(mapped) + " from the form)");
  }
}

void LinearRows::form_dae_state(const Eigen::VectorXd& z) const
{
  analysis::to_dae(loop_, z, dae_.disturbance(), dae_.layout(), y_, yp_);
}

void LinearRows::evaluate(double t, const Eigen::VectorXd& z, std::vector<double>& row) const
{
  row.resize(columns_.size() + 1);
  row[0] = t;
  affine_values_.noalias() = affine_by_z_ * z;
  for (std::size_t k = 0; k < affine_.size(); ++k)
    row[affine_[k] + 1] = affine_values_[Eigen::Index(k)] + affine_constant_[Eigen::Index(k)];
  if (!energies_.empty()) {
    q_.noalias() = loop_.q_by_z * z.head(loop_.q_by_z.cols());
    v_.noalias() = loop_.v_by_z * z.segment(loop_.r, loop_.v_by_z.cols());
    for (std::size_t j : energies_) row[j + 1] = (*columns_[j].energy)(q_, v_);
  }
  if (general_.empty()) return;
  form_dae_state(z);
  for (std::size_t j : general_) row[j + 1] = columns_[j].value(dae_, y_, yp_);
}

}  // namespace flexarm::trace
