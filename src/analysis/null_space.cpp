#include "flexarm/analysis/null_space.hpp"

#include <Eigen/QR>

namespace flexarm::analysis {

Eigen::MatrixXd null_space(const Eigen::MatrixXd& G)
{
  const Eigen::Index n = G.cols(), m = G.rows();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G.transpose());
  const Eigen::MatrixXd Q = qr.householderQ();
  return Q.rightCols(n - m);
}

}  // namespace flexarm::analysis
