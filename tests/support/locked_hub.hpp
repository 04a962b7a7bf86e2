#pragma once
// The damped eigenvalues of an arm with its hub coordinate locked and its constraints
// enforced: an independent check of damping models (dense, small systems only).
#include <Eigen/Dense>

#include "flexarm/dae/mechanical_system.hpp"

namespace test_support {

/// Eigenvalues of M_r η̈ + C_r η̇ + K_r η = 0 on null(G) without coordinate 0 (the hub).
inline Eigen::VectorXcd locked_hub_eigenvalues(const flexarm::dae::MechanicalSystem& S)
{
  const Eigen::Index n = S.n_dofs() - 1;
  const Eigen::MatrixXd M = Eigen::MatrixXd(S.M).bottomRightCorner(n, n),
                        K = Eigen::MatrixXd(S.K).bottomRightCorner(n, n),
                        C = Eigen::MatrixXd(S.C).bottomRightCorner(n, n), G = Eigen::MatrixXd(S.G).rightCols(n);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G.transpose());
  const Eigen::MatrixXd T = Eigen::MatrixXd(qr.householderQ()).rightCols(n - G.rows());
  const Eigen::MatrixXd Mr = T.transpose() * M * T, Kr = T.transpose() * K * T, Cr = T.transpose() * C * T;
  const Eigen::Index r = T.cols();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * r, 2 * r);
  A.topRightCorner(r, r).setIdentity();
  A.bottomLeftCorner(r, r) = -Mr.ldlt().solve(Kr);
  A.bottomRightCorner(r, r) = -Mr.ldlt().solve(Cr);
  return Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
}

}  // namespace test_support
