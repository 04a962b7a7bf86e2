#include "flexarm/analysis/dynamic_stiffness.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "flexarm/analysis/balance.hpp"
#include "flexarm/analysis/bisect.hpp"
#include "flexarm/math_constants.hpp"

using namespace flexarm;

namespace {

/// A counting function with roots at k² (k = 1, 2, …; 9 twice: a double root), and how often it
/// was called.
struct SquareCount {
  int calls = 0;
  int operator()(double w)
  {
    ++calls;
    int n = 0;
    for (int k = 1; double(k) * k < w; ++k) n += k == 3 ? 2 : 1;
    return n;
  }
};

}  // namespace

TEST_CASE("roots_by_count: each root isolated by the count, then refined; the counts are kept",
          "[analysis][dynamic_stiffness]")
{
  SquareCount count;
  // The characteristic function of the simple roots: sin(π√ω) changes sign at each k².
  const auto characteristic = [](double w) { return std::sin(flexarm::pi * std::sqrt(w)); };
  const auto refine = [&](double lo, double hi) { return analysis::sign_change_in(characteristic, lo, hi); };
  const int roots = 40;
  const std::vector<double> r = analysis::roots_by_count([&](double w) { return count(w); }, roots, 1.0, refine);
  REQUIRE(r.size() == std::size_t(roots));
  for (int i = 0, k = 1; i < roots; ++k) {
    for (int twice = 0; twice < (k == 3 ? 2 : 1) && i < roots; ++twice, ++i) {
      INFO("root " << i + 1);
      CHECK(r[std::size_t(i)] == Approx(double(k) * k).epsilon(1e-14));
    }
  }
  // The count only isolates each root (a few halvings between neighbours; the double root is
  // bracketed to 1e-7 and refined there): far fewer counts than bisecting every root to 1e-7
  // from the top of the range, 24 and more per root (67 here, 1.7 per root).
  INFO(count.calls << " counts");
  CHECK(count.calls <= 4 * roots);
}

TEST_CASE("balance: an exact similarity that brings a beam's field matrix's eigenvalues back",
          "[analysis][dynamic_stiffness]")
{
  // y' = A y for (w, w', M, Q) of a beam at s = iω: λ⁴ = ρω²/EI, |λ| = k. Unbalanced, the
  // entries span 1/EI to ρω² (2e14 at ω = 1e7) and an eigensolver's error ε‖A‖ swamps k.
  const double rho = 2.0, EI = 8.0;
  for (double w : {1e3, 1e7, 1e10}) {
    const double k = std::pow(rho * w * w / EI, 0.25);
    Eigen::MatrixXcd A = Eigen::MatrixXcd::Zero(4, 4);
    A(0, 1) = 1.0;
    A(1, 2) = 1.0 / EI;
    A(2, 3) = -1.0;
    A(3, 0) = rho * std::complex<double>(0.0, w) * std::complex<double>(0.0, w);
    Eigen::VectorXd d;
    const Eigen::MatrixXcd C = analysis::balance(A, d);
    INFO("omega = " << w << ", k = " << k);
    for (Eigen::Index i = 0; i < 4; ++i) {
      int e = 0;
      CHECK(std::frexp(d[i], &e) == 0.5);  // a power of two: the similarity is exact
    }
    CHECK((d.cwiseInverse().asDiagonal() * A * d.asDiagonal() - C).norm() == 0.0);
    const Eigen::VectorXcd lambda = C.eigenvalues();
    for (Eigen::Index i = 0; i < 4; ++i) CHECK(std::abs(lambda[i]) == Approx(k).epsilon(1e-12));
    CHECK(C.cwiseAbs().maxCoeff() <= 4 * k);  // every entry of the order of k
  }
  // Real matrices too (dynamic_stiffness's): a zero row or column is left as it is.
  Eigen::MatrixXd B(2, 2);
  B << 1.0, 1e12, 0.0, 2.0;
  Eigen::VectorXd d;
  CHECK(analysis::balance(B, d) == B);
  CHECK(d == Eigen::VectorXd::Ones(2));
}

TEST_CASE("determinant_sign: the sign of det without forming it", "[analysis][dynamic_stiffness]")
{
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(400, 400);
  for (int i = 0; i < 400; ++i) {
    A(i, i) = i % 3 == 0 ? -1e3 : 1e3;  // det overflows a double; its sign is (−1)^134
    if (i > 0) A(i, i - 1) = A(i - 1, i) = 1.0;
  }
  CHECK(analysis::determinant_sign(A) == 1);
  A(0, 0) = 1e3;
  CHECK(analysis::determinant_sign(A) == -1);
  CHECK(analysis::determinant_sign(Eigen::MatrixXd::Zero(3, 3)) == 0);
}

namespace {

/// A uniform shaft (k = 1): y = (φ, T), φ' = T/GJ, T' = −ω²ρJ φ at frequency ω (the harmonic
/// field of ρJ φ̈ = T'); its displacement φ, its force T. The exact dynamic stiffness of a
/// length a, with β = ω√(ρJ/GJ):
///   D = GJβ/sin βa [[cos βa, −1], [−1, cos βa]]  (GJ/a [[1, −1], [−1, 1]] at ω = 0).
analysis::MemberField shaft(double GJ, double rhoJ, double omega)
{
  analysis::MemberField f;
  f.A = Eigen::MatrixXd::Zero(2, 2);
  f.A(0, 1) = 1.0 / GJ;
  f.A(1, 0) = -omega * omega * rhoJ;
  f.displacement = Eigen::MatrixXd::Zero(1, 2);
  f.displacement(0, 0) = 1.0;
  f.force = Eigen::MatrixXd::Zero(1, 2);
  f.force(0, 1) = 1.0;
  return f;
}

/// An Euler–Bernoulli beam (k = 2): y = (w, w', w'', w'''), w'''' = (ρω²/EI) w; displacements
/// (w, w'), and the forces conjugate to them in the boundary terms of ½∫EI w''²'s variation,
/// [EI w'' δw' − EI w''' δw]: (−EI w''', EI w'').
analysis::MemberField beam(double EI, double rho, double omega)
{
  analysis::MemberField f;
  f.A = Eigen::MatrixXd::Zero(4, 4);
  f.A(0, 1) = f.A(1, 2) = f.A(2, 3) = 1.0;
  f.A(3, 0) = rho * omega * omega / EI;
  f.displacement = Eigen::MatrixXd::Zero(2, 4);
  f.displacement(0, 0) = f.displacement(1, 1) = 1.0;
  f.force = Eigen::MatrixXd::Zero(2, 4);
  f.force(0, 3) = -EI;
  f.force(1, 2) = EI;
  return f;
}

/// Roots of cos x cosh x + 1 = 0 (a cantilever's βL) by bisection on brackets around 1.875,
/// 4.694, 7.855.
std::vector<double> cantilever_roots()
{
  std::vector<double> x;
  const auto g = [](double v) { return std::cos(v) * std::cosh(v) + 1.0; };
  for (const auto& [a0, b0] : {std::pair{1.5, 2.5}, std::pair{4.2, 5.2}, std::pair{7.4, 8.4}}) {
    double a = a0, b = b0;
    REQUIRE(g(a) * g(b) < 0.0);
    while (b - a > 1e-15 * b) {
      const double m = 0.5 * (a + b);
      (g(m) * g(a) > 0.0 ? a : b) = m;
    }
    x.push_back(0.5 * (a + b));
  }
  return x;
}

}  // namespace

TEST_CASE("dynamic_stiffness: a shaft's closed form, by its eigenbasis and at ω = 0 by e^{Aa}",
          "[analysis][dynamic_stiffness]")
{
  const double GJ = 3.0, rhoJ = 0.5, a = 0.7;
  // ω = 0: A is nilpotent (a double eigenvalue 0, one eigenvector): the transfer-matrix path.
  const Eigen::MatrixXd D0 = analysis::dynamic_stiffness(shaft(GJ, rhoJ, 0.0), a);
  REQUIRE(D0.rows() == 2);
  const double k0 = GJ / a;
  CHECK(D0(0, 0) == Approx(k0).epsilon(1e-13));
  CHECK(D0(0, 1) == Approx(-k0).epsilon(1e-13));
  CHECK(D0(1, 1) == Approx(k0).epsilon(1e-13));
  for (double omega : {1.0, 5.0, 9.0}) {  // βa = 0.29, 1.43, 2.57 (below its clamped π)
    INFO("omega = " << omega);
    const double b = omega * std::sqrt(rhoJ / GJ), c = GJ * b / std::sin(b * a);
    const Eigen::MatrixXd D = analysis::dynamic_stiffness(shaft(GJ, rhoJ, omega), a);
    CHECK(D(0, 0) == Approx(c * std::cos(b * a)).epsilon(1e-12));
    CHECK(D(1, 1) == Approx(c * std::cos(b * a)).epsilon(1e-12));
    CHECK(D(0, 1) == Approx(-c).epsilon(1e-12));
    CHECK(D(1, 0) == Approx(-c).epsilon(1e-12));
  }
}

TEST_CASE("dynamic_stiffness: a beam at ω = 0 is the Hermite element's stiffness", "[analysis][dynamic_stiffness]")
{
  // EI/a³ [[12, 6a, −12, 6a], [6a, 4a², −6a, 2a²], [−12, −6a, 12, −6a], [6a, 2a², −6a, 4a²]] on
  // (w(0), w'(0), w(a), w'(a)): cubic static fields are exact.
  const double EI = 2.0, a = 0.4;
  Eigen::MatrixXd K(4, 4);
  // clang-format off
  K <<    12,      6 * a,   -12,      6 * a,
       6 * a,  4 * a * a, -6 * a, 2 * a * a,
         -12,     -6 * a,    12,     -6 * a,
       6 * a,  2 * a * a, -6 * a, 4 * a * a;
  // clang-format on
  K *= EI / (a * a * a);
  const Eigen::MatrixXd D = analysis::dynamic_stiffness(beam(EI, 1.0, 0.0), a);
  CHECK((D - K).norm() <= 1e-12 * K.norm());
  // At a low frequency D = K − ω²M + O(ω⁴), M the consistent mass of the Hermite cubics,
  // ρa/420 [[156, 22a, 54, −13a], …]: its (0, 0) entry is 12EI/a³ − ω²·156ρa/420 (ω⁴ terms
  // ~1e-13 of it at ω = 0.01).
  const double omega = 1e-2, rho = 1.5;
  const Eigen::MatrixXd Dw = analysis::dynamic_stiffness(beam(EI, rho, omega), a);
  CHECK(Dw(0, 0) == Approx(K(0, 0) - omega * omega * 156.0 * rho * a / 420.0).epsilon(1e-11));
}

TEST_CASE("chain, negative_eigenvalues, roots_by_count: a cantilever's frequencies by Wittrick-Williams",
          "[analysis][dynamic_stiffness]")
{
  // L = 1, EI = ρ = 1: ω_n = (β_nL)², the roots of cos x cosh x = −1. Four members keep βa
  // below the member's own clamped-clamped 4.730 up to the search's top (ω = 112): J₀ = 0, and
  // the count is the negative eigenvalues of the chained stiffness, node 0 clamped.
  const int members = 4;
  const auto below = [&](double omega) {
    return analysis::negative_eigenvalues(
        analysis::chain(analysis::dynamic_stiffness(beam(1.0, 1.0, omega), 1.0 / members), members));
  };
  const std::vector<double> x = cantilever_roots();
  CHECK(x[0] == Approx(1.8751).epsilon(1e-4));
  const std::vector<double> w = analysis::roots_by_count(below, 3, 3.5);
  REQUIRE(w.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) CHECK(w[k] == Approx(x[k] * x[k]).epsilon(1e-10));
  CHECK(below(0.5 * w[0]) == 0);
  CHECK(below(0.5 * (w[0] + w[1])) == 1);
}

TEST_CASE("chain: free-free members count the rigid motion, returned as 0", "[analysis][dynamic_stiffness]")
{
  // A free-free shaft, L = 1, GJ = ρJ = 1: ω = 0, π, 2π (members of 1/4: clamped at 4π).
  const int members = 4;
  const auto below = [&](double omega) {
    return analysis::negative_eigenvalues(
        analysis::chain(analysis::dynamic_stiffness(shaft(1.0, 1.0, omega), 1.0 / members), members, false));
  };
  const std::vector<double> w = analysis::roots_by_count(below, 3, 1.0);
  REQUIRE(w.size() == 3);
  CHECK(w[0] == 0.0);
  CHECK(w[1] == Approx(flexarm::pi).epsilon(1e-10));
  CHECK(w[2] == Approx(2 * flexarm::pi).epsilon(1e-10));
}

TEST_CASE("chain: the members' corners summed node by node", "[analysis][dynamic_stiffness]")
{
  Eigen::MatrixXd member(2, 2);  // k = 1
  member << 1.0, 2.0, 3.0, 4.0;
  Eigen::MatrixXd clamped(3, 3), free(4, 4);
  // Node 0 clamped: nodes 1..3 get d + a on the inner nodes, d at the last, b above, c below.
  // clang-format off
  clamped << 5, 2, 0,
             3, 5, 2,
             0, 3, 4;
  free << 1, 2, 0, 0,
          3, 5, 2, 0,
          0, 3, 5, 2,
          0, 0, 3, 4;
  // clang-format on
  CHECK(analysis::chain(member, 3) == clamped);
  CHECK(analysis::chain(member, 3, false) == free);
}

TEST_CASE("negative_eigenvalues and roots_by_count: indefinite matrices, trivial counts and errors",
          "[analysis][dynamic_stiffness]")
{
  Eigen::MatrixXd swap(2, 2);
  swap << 0.0, 1.0, 1.0, 0.0;  // eigenvalues ±1; a zero first pivot for LDLᵀ without pivoting
  CHECK(analysis::negative_eigenvalues(swap) == 1);
  CHECK(analysis::negative_eigenvalues(Eigen::Vector3d(-1.0, 2.0, -3.0).asDiagonal().toDenseMatrix()) == 2);
  const auto one = [](double w) { return w > 2.0 ? 1 : 0; };
  CHECK(analysis::roots_by_count(one, 0, 1.0).empty());
  CHECK_THROWS_WITH(analysis::roots_by_count(one, 1, 0.0), Catch::Contains("the scale must be > 0"));
  CHECK_THROWS_WITH(analysis::roots_by_count(one, 2, 1.0), Catch::Contains("the count never reaches 2"));
  // A jump at 2 exactly, bisected to 4ε.
  const std::vector<double> r = analysis::roots_by_count(one, 1, 1.0);
  REQUIRE(r.size() == 1);
  CHECK(std::abs(r[0] - 2.0) <= 8 * std::numeric_limits<double>::epsilon() * 2.0);
}
