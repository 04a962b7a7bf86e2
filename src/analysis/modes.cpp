#include "flexarm/analysis/modes.hpp"

#include <algorithm>

#include <Eigen/Dense>

#include "flexarm/analysis/null_space.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

namespace {

/// M, K and G on the coordinates not in `locked`, and those coordinates.
struct FreePart {
  std::vector<Eigen::Index> free;
  Eigen::MatrixXd M, K, G;

  FreePart(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked)
  {
    for (Eigen::Index i = 0; i < S.n_dofs(); ++i)
      if (std::find(locked.begin(), locked.end(), i) == locked.end()) free.push_back(i);
    const Eigen::MatrixXd Mf(S.M), Kf(S.K), Gf(S.G);
    M = Mf(free, free);
    K = Kf(free, free);
    G = Gf(Eigen::indexing::all, free);
  }
};

}  // namespace

std::vector<double> constrained_modes(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked,
                                      int count)
{
  const FreePart p(S, locked);
  const Eigen::MatrixXd T = null_space(p.G);
  const Eigen::MatrixXd Kr = T.transpose() * p.K * T, Mr = T.transpose() * p.M * T;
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

Eigen::MatrixXd modal_damping(const dae::MechanicalSystem& S, const std::vector<Eigen::Index>& locked, double zeta)
{
  if (!(zeta >= 0.0)) throw ConfigError("modal_damping: the damping ratio must be >= 0");
  const FreePart p(S, locked);
  const Eigen::MatrixXd T = null_space(p.G);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(T.transpose() * p.K * T, T.transpose() * p.M * T);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0.0)
    throw Error("modal_damping: the constrained stiffness is not positive definite");
  const Eigen::MatrixXd MTPhi = p.M * T * eig.eigenvectors();
  const Eigen::VectorXd two_zeta_omega = 2.0 * zeta * eig.eigenvalues().cwiseSqrt();
  const Eigen::MatrixXd c = MTPhi * two_zeta_omega.asDiagonal() * MTPhi.transpose();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(S.n_dofs(), S.n_dofs());
  C(p.free, p.free) = 0.5 * (c + c.transpose());  // symmetric to the last bit
  return C;
}

}  // namespace flexarm::analysis
