#pragma once
/// @file Exact dynamic stiffness of uniform members and the Wittrick–Williams count: how many
/// natural frequencies of a continuum model lie below ω, so that no root is missed or counted
/// twice (a sign scan of a characteristic function can step over a close pair).
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace flexarm::analysis {

/// A uniform member's harmonic field at one frequency: its state y(x) (k displacements and as
/// many derivatives) obeys y' = A y; the section's k displacement dofs are `displacement`·y and
/// the internal forces conjugate to them (the boundary terms of the energy's variation,
/// [force·y · δ(displacement·y)] from 0 to a) are `force`·y.
struct MemberField {
  Eigen::MatrixXd A;             ///< 2k × 2k
  Eigen::MatrixXd displacement;  ///< k × 2k
  Eigen::MatrixXd force;         ///< k × 2k
};

/// A dense matrix in double, or in long double where a root is polished (polish_root).
template <class Real>
using Dense = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;

/// The exact dynamic stiffness of the member over length a: the 2k × 2k symmetric matrix that
/// maps the end displacements (d(0), d(a)) of the harmonic solution through them to its end
/// forces (−force·y(0), force·y(a)). From the transfer matrix e^{Aa}: keep a short enough that
/// the member's own clamped frequencies lie above ω (then its entries are well conditioned).
/// Computed in Real (double or long double) from the field's double entries.
template <class Real = double>
[[nodiscard]] Dense<Real> dynamic_stiffness(const MemberField& field, double a);

/// m equal members end to end: the stiffness on the nodes 1..m (node 0 at x = 0 clamped), or
/// on 0..m with `clamped_first` false, node by node (k dofs each).
template <class Real>
[[nodiscard]] Dense<Real> chain(const Dense<Real>& member, int members, bool clamped_first = true);

/// The number of negative eigenvalues of a symmetric matrix.
[[nodiscard]] int negative_eigenvalues(const Eigen::MatrixXd& symmetric);

/// The sign of det S (+1, −1; 0 if a pivot vanishes), by sparse LU with partial pivoting: between
/// its members' poles a dynamic stiffness's determinant changes sign at each simple root.
[[nodiscard]] int determinant_sign(const Eigen::MatrixXd& S);

/// A simple root of det S(ω) known to a few hundred ulps (`root`, e.g. a sign change of
/// determinant_sign), polished: the secant of det S in long double through root(1 ± 1e-12),
/// where det S is linear to 1e-24 and its value accurate to 1e-6 (its error ε_ld‖S‖ against
/// the smallest eigenvalue's 1e-12‖S‖), so the result is the root rounded to double. `root`
/// itself where det S does not change sign there (a double root, or none that close).
[[nodiscard]] double polish_root(const std::function<Dense<long double>(double)>& stiffness, double root);

/// The `count` lowest roots of a counting function: below(ω) = the number of natural
/// frequencies below ω, a nondecreasing step function (Wittrick–Williams: J₀ + the negative
/// eigenvalues of the exact dynamic stiffness). Each root is the bisection limit of a jump of
/// below() (to a relative 4ε; a double root is returned twice), or, with `refine`, refine(a, b)
/// locates it once the count has isolated it in (a, b] (e.g. a sign change of a characteristic
/// function, which can be more precise than the count), else in the count's 1e-7 bracket (NaN:
/// keep the count's). Every count is kept for the later roots' brackets.
/// `scale` > 0: a frequency of the order of the first root, where the search starts; modes
/// counted below 1e-4·scale are rigid motions, returned as 0.
[[nodiscard]] std::vector<double> roots_by_count(const std::function<int(double)>& below, int count, double scale,
                                                 const std::function<double(double, double)>& refine = {});

}  // namespace flexarm::analysis
