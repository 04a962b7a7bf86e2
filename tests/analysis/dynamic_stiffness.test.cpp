#include "flexarm/analysis/dynamic_stiffness.hpp"

#include <cmath>

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include "flexarm/analysis/bisect.hpp"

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

TEST_CASE("roots_by_count: each root isolated by the count, then refined; the counts are kept", "[analysis]")
{
  SquareCount count;
  // The characteristic function of the simple roots: sin(π√ω) changes sign at each k².
  const auto characteristic = [](double w) { return std::sin(3.14159265358979323846 * std::sqrt(w)); };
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

TEST_CASE("determinant_sign: the sign of det without forming it", "[analysis]")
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
