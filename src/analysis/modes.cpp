#include "flexarm/analysis/modes.hpp"

#include <Eigen/Dense>

#include "flexarm/error.hpp"

namespace flexarm::analysis {

std::vector<double> locked_motor_frequencies(const assembly::MoritaDiscretization& disc, int count)
{
  const auto& S = disc.system;
  const Eigen::Index n = S.n_dofs() - 1;  // drop θ (index 0)
  const Eigen::MatrixXd M = Eigen::MatrixXd(S.M).bottomRightCorner(n, n);
  const Eigen::MatrixXd K = Eigen::MatrixXd(S.K).bottomRightCorner(n, n);
  const Eigen::MatrixXd G = Eigen::MatrixXd(S.G).rightCols(n);
  // Orthonormal basis of null(G): the last n − m columns of Q in Gᵀ = QR.
  const Eigen::Index m = G.rows();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G.transpose());
  const Eigen::MatrixXd Q = qr.householderQ();
  const Eigen::MatrixXd T = Q.rightCols(n - m);
  const Eigen::MatrixXd Kr = T.transpose() * K * T, Mr = T.transpose() * M * T;
  // Solve M x = (1/ω²) K x (K is positive definite with θ locked): the lowest frequencies
  // are then the largest eigenvalues, which a Cholesky-based solver gets to full relative
  // precision (K x = ω² M x would lose about λ_max/λ_min · ε in them).
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mr, Kr, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) throw Error("locked_motor_frequencies: eigensolver failed");
  std::vector<double> omega;
  const Eigen::VectorXd& mu = eig.eigenvalues();  // ascending: 1/ω² descending at the end
  for (Eigen::Index i = mu.size() - 1; i >= 0 && int(omega.size()) < count; --i)
    omega.push_back(1.0 / std::sqrt(mu[i]));
  return omega;
}

}  // namespace flexarm::analysis
