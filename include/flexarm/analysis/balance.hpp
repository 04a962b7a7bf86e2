#pragma once
/// @file Diagonal balancing of a square matrix (Parlett–Reinsch): the similarity S⁻¹ B S that
/// equilibrates its rows and columns, for eigenvalues and exponentials of matrices whose
/// entries span many orders of magnitude (a beam's field matrix mixes 1, 1/EI and ρω²).
#include <cmath>

#include <Eigen/Core>

namespace flexarm::analysis {

/// S⁻¹ B S with S = diag(d), d powers of two (the similarity is exact, and B's eigenvalues are
/// its eigenvalues, e^{S⁻¹BS} = S⁻¹ e^B S): each row's and column's off-diagonal absolute sums
/// are brought within a factor 4 of each other, swept until no sweep shrinks their sum by 5 %.
/// An eigensolver's error is of the order ε‖S⁻¹BS‖ rather than ε‖B‖, which for a field matrix
/// at high frequency is the difference between its wavenumber and noise. Real or complex B.
template <class Derived>
[[nodiscard]] typename Derived::PlainObject balance(const Eigen::MatrixBase<Derived>& B, Eigen::VectorXd& d)
{
  const Eigen::Index n = B.rows();
  d = Eigen::VectorXd::Ones(n);
  typename Derived::PlainObject C = B;
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = C.col(i).cwiseAbs().sum() - std::abs(C(i, i)), r = C.row(i).cwiseAbs().sum() - std::abs(C(i, i));
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      while (c * f * 4 < r / f && f < 1e150) f *= 2;
      while (c * f > 4 * r / f && f > 1e-150) f /= 2;
      if (f != 1.0 && c * f + r / f < 0.95 * (c + r)) {
        C.col(i) *= f;
        C.row(i) /= f;
        d[i] *= f;
        changed = true;
      }
    }
  }
  return C;
}

}  // namespace flexarm::analysis
