#include "flexarm/analysis/dynamic_stiffness.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <map>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <unsupported/Eigen/MatrixFunctions>

#include "flexarm/analysis/balance.hpp"
#include "flexarm/error.hpp"

namespace flexarm::analysis {

template <class Real>
Dense<Real> dynamic_stiffness(const MemberField& f, double a)
{
  // A basis of solutions y_j(ξ) = v_j e^{λ_j(ξ − ξ_j)} on ξ = x/a ∈ [0, 1] from the eigenpairs
  // of A a, with ξ_j = 1 for a growing exponential and 0 otherwise, so that no entry exceeds
  // one: a stiff shear (κGA ≫ EI/a², waves e^{±x√(K/EI)}) does not overflow. The end
  // stiffness F U⁻¹ does not depend on the basis. A defective A (a double root, e.g. at the
  // cutoff frequency) falls back to the transfer matrix e^{A a}. (The balancing's powers of two
  // are exact in either precision.)
  using C = std::complex<Real>;
  using Complex = Eigen::Matrix<C, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::Index k = f.displacement.rows(), n = 2 * k;
  Eigen::VectorXd d;
  const Dense<Real> B = balance(f.A * a, d).template cast<Real>();
  const Eigen::EigenSolver<Dense<Real>> eig(B);
  Complex Y0(n, n), Y1(n, n);
  bool basis = eig.info() == Eigen::Success;
  if (basis) {
    const Complex V = d.cast<C>().asDiagonal() * eig.eigenvectors();
    const Eigen::Matrix<C, Eigen::Dynamic, 1> lambda = eig.eigenvalues();
    for (Eigen::Index j = 0; j < n; ++j) {
      const bool grows = lambda[j].real() > 0.0;
      Y0.col(j) = V.col(j) * (grows ? std::exp(-lambda[j]) : C(1.0));
      Y1.col(j) = V.col(j) * (grows ? C(1.0) : std::exp(lambda[j]));
    }
    const Eigen::JacobiSVD<Complex> svd(Y0);
    basis = svd.singularValues()(n - 1) > Real(1e-11) * svd.singularValues()(0);
  }
  if (!basis) {
    Y0 = Complex::Identity(n, n);
    Y1 = (d.cast<Real>().asDiagonal() * B.exp() * d.cwiseInverse().cast<Real>().asDiagonal()).template cast<C>();
  }
  Complex U(n, n), F(n, n);
  U << f.displacement.cast<C>() * Y0, f.displacement.cast<C>() * Y1;
  F << -f.force.cast<C>() * Y0, f.force.cast<C>() * Y1;
  const Dense<Real> D = U.transpose().partialPivLu().solve(F.transpose()).transpose().real();  // F U⁻¹
  return Real(0.5) * (D + D.transpose());
}

template <class Real>
Dense<Real> chain(const Dense<Real>& member, int members, bool clamped_first)
{
  const Eigen::Index k = member.rows() / 2, first = clamped_first ? 1 : 0, n = k * (members + 1 - first);
  Dense<Real> D = Dense<Real>::Zero(n, n);
  for (int e = 0; e < members; ++e) {
    // Member e joins node e (clamped for e = 0 if asked) and node e + 1; node j's dofs at (j − first)k.
    const Eigen::Index right = (Eigen::Index(e) + 1 - first) * k;
    D.block(right, right, k, k) += member.bottomRightCorner(k, k);
    if (e == 0 && clamped_first) continue;
    const Eigen::Index left = right - k;
    D.block(left, left, k, k) += member.topLeftCorner(k, k);
    D.block(left, right, k, k) += member.topRightCorner(k, k);
    D.block(right, left, k, k) += member.bottomLeftCorner(k, k);
  }
  return D;
}

template Dense<double> dynamic_stiffness<double>(const MemberField&, double);
template Dense<long double> dynamic_stiffness<long double>(const MemberField&, double);
template Dense<double> chain<double>(const Dense<double>&, int, bool);
template Dense<long double> chain<long double>(const Dense<long double>&, int, bool);

int negative_eigenvalues(const Eigen::MatrixXd& S)
{
  // The eigenvalues themselves, not an LDLᵀ's pivots: Eigen's LDLT has 1 × 1 pivots only,
  // which is not backward stable on indefinite matrices (the count could be wrong).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) throw Error("negative_eigenvalues: the eigensolver failed");
  return int((eig.eigenvalues().array() < 0.0).count());
}

int determinant_sign(const Eigen::MatrixXd& S)
{
  // Sparse LU with partial pivoting (backward stable; a chain of members is banded): the sign of
  // det P·L·U without forming the product, which would overflow.
  const Eigen::SparseMatrix<double> A = S.sparseView();
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) return 0;  // a zero pivot: singular
  return int(lu.signDeterminant());
}

double polish_root(const std::function<Dense<long double>(double)>& stiffness, double root)
{
  // det S at root(1 ± h) as a sign and log |det|, by sparse LU in long double.
  constexpr double h = 1e-12;
  struct Signed {
    int sign;
    long double log_abs;
  };
  const auto det = [&](double w) -> Signed {
    const Eigen::SparseMatrix<long double> A = stiffness(w).sparseView();
    Eigen::SparseLU<Eigen::SparseMatrix<long double>> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success) return {0, 0.0L};
    return {int(lu.signDeterminant()), lu.logAbsDeterminant()};
  };
  const double lo = root * (1 - h), hi = root * (1 + h);
  const Signed a = det(lo), b = det(hi);
  if (a.sign == 0 || b.sign == 0 || a.sign == b.sign) return root;
  // The secant's zero: lo + (hi − lo)·det(lo)/(det(lo) − det(hi)), with det(hi)/det(lo) < 0.
  const long double ratio = std::exp(b.log_abs - a.log_abs);
  return double((long double)lo + ((long double)hi - (long double)lo) / (1.0L + ratio));
}

std::vector<double> roots_by_count(const std::function<int(double)>& below, int count, double scale,
                                   const std::function<double(double, double)>& refine)
{
  if (!(scale > 0.0)) throw Error("roots_by_count: the scale must be > 0");
  std::vector<double> roots;
  if (count <= 0) return roots;
  // Every count evaluated, kept: each root's bracket starts from all that the search for the
  // earlier ones learnt (a count costs a dense eigenvalue problem that grows with ω).
  std::map<double, int> counted;
  auto count_at = [&](double w) {
    const auto it = counted.find(w);
    return it != counted.end() ? it->second : counted.emplace(w, below(w)).first->second;
  };
  // Rigid motions (ω = 0) are counted at a frequency far below every elastic one but high
  // enough that their −ω²·inertia stands above the dynamic stiffness's round-off.
  const int rigid = std::min(count, count_at(1e-4 * scale));
  roots.assign(std::size_t(rigid), 0.0);
  if (rigid == count) return roots;
  double high = scale;
  while (count_at(high) < count) {
    high *= 2;
    if (!std::isfinite(high)) throw Error("roots_by_count: the count never reaches " + std::to_string(count));
  }
  constexpr double resolution = 4 * std::numeric_limits<double>::epsilon();
  double low = rigid > 0 ? 1e-4 * scale : 0.0;  // below(low) < k for the next root k
  for (int k = rigid + 1; k <= count; ++k) {
    // The tightest bracket the counts so far give: below(a) < k <= below(b).
    double a = low, b = high;
    for (auto it = counted.lower_bound(low); it != counted.end(); ++it) {
      if (it->second < k) a = std::max(a, it->first);
      else {
        b = it->first;
        break;
      }
    }
    // With a refinement, the count only isolates the root (below(a) = k − 1, below(b) = k: one
    // simple root in (a, b]), and the refinement finds it there; failing that, the count
    // brackets it to a relative 1e-7, widened by as much (the count's own rounding), for the
    // refinement to try again; failing that too (a double root), the count's jump to 4ε.
    double root = std::numeric_limits<double>::quiet_NaN();
    bool isolated_tried = false, narrow_tried = false;
    while (b - a > resolution * b) {
      if (refine && !isolated_tried && count_at(b) == k && count_at(a) == k - 1) {
        isolated_tried = true;
        root = refine(a, b);
        if (std::isfinite(root)) break;
      }
      if (refine && !narrow_tried && b - a <= 1e-7 * b) {
        narrow_tried = true;
        root = refine(std::max(low, a - 1e-7 * b), b + 1e-7 * b);
        if (std::isfinite(root)) break;
      }
      const double m = 0.5 * (a + b);
      if (m <= a || m >= b) break;
      (count_at(m) < k ? a : b) = m;
    }
    roots.push_back(std::isfinite(root) ? root : b);
    low = a;  // the next root lies at or above this one
  }
  return roots;
}

}  // namespace flexarm::analysis
