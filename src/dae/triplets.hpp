#pragma once
// Sparse-matrix assembly from triplets, shared by the closed loop's Jacobian pattern and its
// consistent-state solves (internal to src/dae).
#include <vector>

#include <Eigen/SparseCore>

namespace flexarm::dae {

/// Appends `scale`·A (or its transpose) with its entries shifted by (row0, col0).
inline void append(std::vector<Eigen::Triplet<double>>& out, const Eigen::SparseMatrix<double>& A, Eigen::Index row0,
                   Eigen::Index col0, double scale = 1.0, bool transpose = false)
{
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
      const Eigen::Index r = transpose ? it.col() : it.row();
      const Eigen::Index c = transpose ? it.row() : it.col();
      out.emplace_back(row0 + r, col0 + c, scale * it.value());
    }
}

}  // namespace flexarm::dae
