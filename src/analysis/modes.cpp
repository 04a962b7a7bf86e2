#include "flexarm/analysis/modes.hpp"

#include <algorithm>

#include <Eigen/Dense>

#include "flexarm/analysis/null_space.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

std::vector<double> constrained_modes(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked,
                                      int count)
{
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < S.n_dofs(); ++i)
    if (std::find(locked.begin(), locked.end(), i) == locked.end()) free.push_back(i);
  const Eigen::MatrixXd Mf(S.M), Kf(S.K), Gf(S.G);
  const Eigen::MatrixXd M = Mf(free, free), K = Kf(free, free), G = Gf(Eigen::indexing::all, free);
  const Eigen::MatrixXd T = null_space(G);
  const Eigen::MatrixXd Kr = T.transpose() * K * T, Mr = T.transpose() * M * T;
  // Solve M x = (1/ω²) K x (K is positive definite once the rigid motions are locked): the
  // lowest frequencies are then the largest eigenvalues, which a Cholesky-based solver gets
  // to full relative precision (K x = ω² M x would lose about λ_max/λ_min · ε in them).
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mr, Kr, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) throw Error("constrained_modes: eigensolver failed (is K definite there?)");
  std::vector<double> omega;
  const Eigen::VectorXd& mu = eig.eigenvalues();  // ascending: 1/ω² descending at the end
  for (Eigen::Index i = mu.size() - 1; i >= 0 && int(omega.size()) < count; --i) omega.push_back(1.0 / std::sqrt(mu[i]));
  return omega;
}

}  // namespace flexarm::analysis
