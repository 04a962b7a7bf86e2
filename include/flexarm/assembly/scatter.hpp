#pragma once
/// @file Scatter of fixed-size element matrices into global sparse triplets.
#include <array>
#include <vector>

#include <Eigen/SparseCore>

#include "flexarm/fe/element_traits.hpp"

namespace flexarm::assembly {

using Triplets = std::vector<Eigen::Triplet<double>>;
/// Global index of each element dof; −1 marks a clamped dof (skipped).
template <class Element>
using ElementDofs = std::array<Eigen::Index, fe::ElementTraits<Element>::n_dofs>;

/// Adds scale · local into `out` at `dofs`.
template <class Element>
void scatter_add(Triplets& out, const typename Element::Matrix& local, const ElementDofs<Element>& dofs,
                 double scale = 1.0)
{
  static_assert(fe::is_element_v<Element>, "see flexarm/fe/element_traits.hpp");
  constexpr int n = fe::ElementTraits<Element>::n_dofs;
  for (int i = 0; i < n; ++i) {
    if (dofs[i] < 0) continue;
    for (int j = 0; j < n; ++j)
      if (dofs[j] >= 0) out.emplace_back(dofs[i], dofs[j], scale * local(i, j));
  }
}

/// An n × m sparse matrix from triplets (duplicates summed).
inline Eigen::SparseMatrix<double> from_triplets(Eigen::Index n, Eigen::Index m, const Triplets& t)
{
  Eigen::SparseMatrix<double> A(n, m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// Adds the symmetric pair (i, j), (j, i) with value `value` (once on the diagonal).
inline void add_symmetric(Triplets& out, Eigen::Index i, Eigen::Index j, double value)
{
  out.emplace_back(i, j, value);
  if (i != j) out.emplace_back(j, i, value);
}

}  // namespace flexarm::assembly
