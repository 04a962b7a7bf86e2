#pragma once
/// @file Orthonormal basis of the null space of a constraint matrix.
#include <Eigen/Core>

namespace flexarm::analysis {

/// T with orthonormal columns spanning null(G), G of full row rank m ≤ n: the last n − m
/// columns of Q in Gᵀ = QR (Householder). Dense: meant for verification sizes.
[[nodiscard]] Eigen::MatrixXd null_space(const Eigen::MatrixXd& G);

}  // namespace flexarm::analysis
