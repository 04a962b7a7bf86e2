// Timoshenko elements against closed forms: the exact static stiffness, a cantilever's tip
// deflection under a tip load, the slenderness sweep (no shear locking), and the natural
// frequencies of a simply supported beam. (The element contract runs in
// element_contract.test.cpp.)
#include "flexarm/fe/timoshenko_beam.hpp"

#include <cmath>
#include <iostream>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "flexarm/fe/hermite_beam.hpp"
#include "flexarm/math_constants.hpp"

namespace fe = flexarm::fe;
using Section = fe::BeamSection<double>;

namespace {

using flexarm::pi;

/// K and M of N equal elements on [0, L], dofs (w_i, ψ_i) node by node.
template <class Element, class Stiffness>
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> assemble(int N, double L, const Section& s, Stiffness stiffness)
{
  const int n = 2 * (N + 1);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n), M = K;
  const Element e{L / N, s};
  const Eigen::Matrix4d k = stiffness(e), m = e.mass();
  for (int i = 0; i < N; ++i) {
    K.block<4, 4>(2 * i, 2 * i) += k;
    M.block<4, 4>(2 * i, 2 * i) += m;
  }
  return {K, M};
}

template <class Element>
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> assemble(int N, double L, const Section& s)
{
  return assemble<Element>(N, L, s, [](const Element& e) { return e.stiffness(); });
}

/// Tip deflection of a cantilever (w = ψ = 0 at x = 0) under a tip force P.
double tip_deflection(const Eigen::MatrixXd& K, double P)
{
  const Eigen::Index n = K.rows() - 2;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  f[n - 2] = P;
  return K.bottomRightCorner(n, n).ldlt().solve(f)[n - 2];
}

/// δ = PL³/(3EI) + PL/κGA: bending plus shear (exact for the Timoshenko beam).
double exact_tip_deflection(double L, const Section& s, double P) { return P * L * L * L / (3 * s.EI) + P * L / s.kGA; }

/// The lowest ω² of mode n of a simply supported Timoshenko beam: w = W sin kx, ψ = Ψ cos kx,
/// k = nπ/L, det [κGA k² − ρAω², −κGA k; −κGA k, EI k² + κGA − ρIω²] = 0.
double exact_simply_supported(int n, double L, const Section& s)
{
  const double k = n * pi / L;
  const double a = s.rhoA * s.rhoI, b = -(s.rhoA * (s.EI * k * k + s.kGA) + s.rhoI * s.kGA * k * k),
               c = s.kGA * k * k * s.EI * k * k;
  return (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

/// The lowest `count` ω² with w = 0 at both ends (ψ free).
template <class Element>
Eigen::VectorXd simply_supported(int N, double L, const Section& s, int count)
{
  const auto [K, M] = assemble<Element>(N, L, s);
  std::vector<int> keep;
  for (int i = 0; i < K.rows(); ++i)
    if (i != 0 && i != 2 * N) keep.push_back(i);
  const Eigen::MatrixXd Kr = K(keep, keep), Mr = M(keep, keep);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kr, Mr, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().head(count);
}

// A steel-like section, L = 1 m: EI = 2.1e4 N·m², κGA from the sweep below.
Section section_with(double kGA) { return {2.1e4, kGA, 7.85, 7.85 * 1e-4}; }

}  // namespace

TEST_CASE("Interdependent Timoshenko element: its closed-form K is the energy of its own shape functions",
          "[fe][timoshenko]")
{
  for (double kGA : {1e3, 1e5, 1e8}) {
    const fe::TimoshenkoExactBeam<double> e{0.37, section_with(kGA)};
    // ψ' is linear (3-point Gauss exact), γ constant.
    const Eigen::Matrix4d K =
        fe::integrate<Eigen::Matrix4d, fe::GaussLegendre<double, 3>>(e.length, [&](double x) -> Eigen::Matrix4d {
          const Eigen::Vector4d c = e.curvature_shape(x), g = e.shear_shape(x);
          return e.section.EI * c * c.transpose() + e.section.kGA * g * g.transpose();
        });
    INFO("kGA = " << kGA << ", phi = " << e.shear_ratio());
    CHECK((K - e.stiffness()).norm() <= 1e-13 * K.norm());
    // The shear strain is constant along the element and the rotation is the slope less it.
    for (double x : {0.0, 0.1, 0.3}) {
      CHECK((e.shear_shape(x) - e.shear_shape(0.2)).norm() <= 1e-14 * e.shear_shape(0.2).norm());
      const double dx = 1e-5;  // central differences: truncation (dx^2/6) w''' ~ 1e-9 relative
      const Eigen::Vector4d slope = (e.shape(x + dx) - e.shape(x - dx)) / (2 * dx);
      CHECK((slope - e.rotation_shape(x) - e.shear_shape(x)).norm() <= 1e-7 * slope.norm());
    }
  }
  // φ → 0: the Hermite Euler–Bernoulli element, stiffness and mass (ρI = 0).
  const Section eb{5.43, 1e16, 0.307, 0.0};
  const fe::TimoshenkoExactBeam<double> t{0.37, eb};
  const fe::HermiteBeam<double> h{0.37, eb};
  CHECK((t.stiffness() - h.stiffness()).norm() <= 1e-12 * h.stiffness().norm());
  CHECK((t.mass() - h.mass()).norm() <= 1e-12 * h.mass().norm());
}

TEST_CASE("Cantilever tip load: exact with interdependent elements, O(h^2) with linear ones", "[fe][timoshenko]")
{
  const double L = 1.0, P = 100.0;
  const Section s = section_with(2e6);  // κGA L²/EI ≈ 95: shear adds 3 % to the deflection
  const double exact = exact_tip_deflection(L, s, P);
  for (int N : {1, 2, 7}) {
    const double d = tip_deflection(assemble<fe::TimoshenkoExactBeam<double>>(N, L, s).first, P);
    INFO("interdependent, N = " << N << ": " << d << " against " << exact);
    CHECK(std::abs(d - exact) <= 1e-12 * exact);
  }
  double previous = 0.0;
  for (int N : {8, 16, 32, 64}) {
    const double error = std::abs(tip_deflection(assemble<fe::TimoshenkoLinearBeam<double>>(N, L, s).first, P) - exact);
    if (previous > 0.0) {
      const double order = std::log2(previous / error);
      INFO("linear, N = " << N << ": relative error " << error / exact << ", observed order " << order);
      CHECK(order == Approx(2.0).margin(0.05));
    }
    previous = error;
  }
}

TEST_CASE("Slenderness sweep: both elements tend to Euler-Bernoulli as kGA grows, without locking", "[fe][timoshenko]")
{
  // κGA → ∞ at fixed EI: the exact answer tends to PL³/3EI. A locking element's error would
  // grow towards 100 % (it does for the linear element with the shear integrated exactly,
  // shown last); these stay at their mesh error.
  const double L = 1.0, P = 100.0;
  const int N = 16;
  const double euler_bernoulli = P * L * L * L / (3 * 2.1e4);
  std::cout << "kGA L^2/EI    exact/EB - 1    linear (1-pt shear)    interdependent    linear, full shear\n";
  double locked = 0.0;
  for (double ratio : {1e1, 1e3, 1e5, 1e7, 1e9}) {
    const Section s = section_with(ratio * 2.1e4 / (L * L));
    const double exact = exact_tip_deflection(L, s, P);
    const double linear = tip_deflection(assemble<fe::TimoshenkoLinearBeam<double>>(N, L, s).first, P);
    const double inter = tip_deflection(assemble<fe::TimoshenkoExactBeam<double>>(N, L, s).first, P);
    const double full = tip_deflection(assemble<fe::TimoshenkoLinearBeam<double>>(
                                           N, L, s,
                                           [](const fe::TimoshenkoLinearBeam<double>& e) {
                                             return fe::integrate<Eigen::Matrix4d, fe::GaussLegendre<double, 3>>(
                                                 e.length, [&](double x) -> Eigen::Matrix4d {
                                                   const Eigen::Vector4d c = e.curvature_shape(x), g = e.shear_shape(x);
                                                   return e.section.EI * c * c.transpose() +
                                                          e.section.kGA * g * g.transpose();
                                                 });
                                           })
                                           .first,
                                       P);
    std::printf("%10.0e    %12.3e    %19.3e    %14.3e    %18.3e\n", ratio, exact / euler_bernoulli - 1,
                linear / exact - 1, inter / exact - 1, full / exact - 1);
    INFO("kGA L^2/EI = " << ratio);
    CHECK(std::abs(linear / exact - 1) <= 2e-3);  // (L/N)²/4 ≈ 1e-3 of the bending part
    CHECK(std::abs(inter / exact - 1) <= 1e-10);
    locked = full / exact;
  }
  CHECK(std::abs(locked) < 0.01);  // full integration at κGA L²/EI = 1e9: almost rigid
}

TEST_CASE("Simply supported Timoshenko beam: frequencies converge to the closed form", "[fe][timoshenko]")
{
  // A thick section (κGA L²/EI ≈ 95: shear and rotary inertia both matter) and a slender one
  // (1e6). Both elements converge like h² on the thick beam: in both the shear strain is
  // constant on each element (exactly so in the interdependent one, at its one integration
  // point in the linear one), while a mode's γ = (kW − Ψ) cos kx is not, so the shear energy
  // is off by O(h²). On the slender beam γ hardly matters and the interdependent element shows
  // the Hermite element's h⁴ (the linear one stays h²).
  const double L = 1.0;
  const int modes = 4;
  for (const double ratio : {95.0, 1e6}) {
    const Section s = section_with(ratio * 2.1e4 / (L * L));
    auto errors = [&](auto element, int N) {
      using E = decltype(element);
      const Eigen::VectorXd w2 = simply_supported<E>(N, L, s, modes);
      Eigen::VectorXd e(modes);
      for (int n = 1; n <= modes; ++n) {
        const double exact = std::sqrt(exact_simply_supported(n, L, s));
        e[n - 1] = std::abs(std::sqrt(w2[n - 1]) - exact) / exact;
      }
      return e;
    };
    const Eigen::VectorXd linear16 = errors(fe::TimoshenkoLinearBeam<double>{}, 16),
                          linear32 = errors(fe::TimoshenkoLinearBeam<double>{}, 32),
                          inter16 = errors(fe::TimoshenkoExactBeam<double>{}, 16),
                          inter32 = errors(fe::TimoshenkoExactBeam<double>{}, 32);
    for (int n = 0; n < modes; ++n) {
      const double p_linear = std::log2(linear16[n] / linear32[n]), p_inter = std::log2(inter16[n] / inter32[n]);
      std::printf(
          "kGA L^2/EI = %g, mode %d: linear %.3e -> %.3e (order %.2f), interdependent %.3e -> %.3e (order %.2f)\n",
          ratio, n + 1, linear16[n], linear32[n], p_linear, inter16[n], inter32[n], p_inter);
      INFO("kGA L^2/EI = " << ratio << ", mode " << n + 1);
      CHECK(p_linear == Approx(2.0).margin(0.1));
      CHECK(inter32[n] < linear32[n]);
      if (ratio < 1e3) CHECK(p_inter == Approx(2.0).margin(0.1));
      else CHECK(p_inter > 3.5);
    }
  }
}
