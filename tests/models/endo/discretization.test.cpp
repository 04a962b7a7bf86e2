// The Endo arm's FE model: its mass against rigid motions, its natural frequencies (slider
// and motor locked) against the exact spectrum, per element variant.
#include "flexarm/models/endo/discretization.hpp"

#include <cmath>
#include <cstdio>

#include <catch2/catch.hpp>

#include "flexarm/analysis/modes.hpp"
#include "../../support/roots.hpp"

using namespace flexarm;
using namespace flexarm::models::endo;

namespace {

models::arm::ArmDiscretization assemble(int N, models::TimoshenkoVariant element)
{
  EndoDiscretizationOptions o;
  o.elements = N;
  o.element = element;
  return assemble_endo(endo_arm(), o);
}

}  // namespace

TEST_CASE("endo: the mass matrix is the kinetic energy of Section II.A", "[models][endo]")
{
  // Rigid hub motions in closed form; the hub–beam coupling against the energy's integrals
  // ρ∫(xθ̇ + ṡ)ẇ dx + I_ρ∫θ̇φ̇ dx + m(lθ̇ + ṡ)ẇ(l), evaluated through the field functionals
  // (displacement_at, rotation_at) at 5 Gauss points per element, for random beam velocities.
  const EndoArm a = endo_arm();
  const double l = a.length, rho = a.mass_per_length, Ir = a.rotary_inertia_per_length, m = a.tip_mass;
  const double gauss[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  const double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                            0.2369268850561891};
  for (models::TimoshenkoVariant element : {models::TimoshenkoVariant::exact, models::TimoshenkoVariant::linear})
    for (int N : {1, 3, 8}) {
      const models::arm::ArmDiscretization d = assemble(N, element);
      const Eigen::MatrixXd M(d.system.M);
      const Eigen::Index n = d.dofs.n_dofs(), s = d.dofs.s(), th = d.dofs.theta();
      CHECK(M(s, s) == Approx(a.slider_mass + rho * l + m).epsilon(1e-15));
      CHECK(M(s, th) == Approx(rho * l * l / 2 + m * l).epsilon(1e-15));
      CHECK(M(th, th) == Approx(a.motor_inertia + rho * l * l * l / 3 + Ir * l + m * l * l).epsilon(1e-15));
      Eigen::VectorXd beam = Eigen::VectorXd::Random(n);
      beam[s] = beam[th] = 0.0;
      double by_s = 0.0, by_theta = 0.0;
      const double h = d.dofs.element_length();
      for (int e = 0; e < N; ++e)
        for (int g = 0; g < 5; ++g) {
          const double x = (e + 0.5 * (1 + gauss[g])) * h, wgt = 0.5 * h * weight[g];
          const Eigen::VectorXd none = Eigen::VectorXd::Zero(n), no_input = Eigen::VectorXd::Zero(2);
          const double w =
              dae::evaluate(models::arm::displacement_at(d, x), beam, none, none, no_input, Eigen::VectorXd::Zero(1));
          const double phi =
              dae::evaluate(models::arm::rotation_at(d, x), beam, none, none, no_input, Eigen::VectorXd::Zero(1));
          by_s += wgt * rho * w;
          by_theta += wgt * (rho * x * w + Ir * phi);
        }
      const double tip = beam[d.dofs.w(N)];
      CHECK(M.row(s).dot(beam) == Approx(by_s + m * tip).epsilon(1e-12));
      CHECK(M.row(th).dot(beam) == Approx(by_theta + m * l * tip).epsilon(1e-12));
    }
}

TEST_CASE("endo: locked-hub FE frequencies converge to the exact spectrum", "[models][endo]")
{
  const EndoArm a = endo_arm();
  constexpr int count = 4;
  const std::vector<double> exact = test_support::endo_frequencies(a, {true, true}, count);
  for (models::TimoshenkoVariant element : {models::TimoshenkoVariant::exact, models::TimoshenkoVariant::linear}) {
    const char* name = element == models::TimoshenkoVariant::exact ? "exact" : "linear";
    std::vector<double> previous;
    for (int N : {2, 4, 8, 16, 32, 64}) {
      const models::arm::ArmDiscretization d = assemble(N, element);
      const std::vector<double> fe =
          analysis::constrained_modes(d.system, models::arm::hub_coordinates(d.dofs), std::min(count, 2 * N - 1));
      std::printf("endo %s element, N = %2d: relative frequency errors", name, N);
      std::vector<double> errors;
      for (std::size_t k = 0; k < fe.size(); ++k) {
        errors.push_back((fe[k] - exact[k]) / exact[k]);
        std::printf(" %10.3e", errors.back());
        if (!previous.empty() && k < previous.size() && N >= 8)
          std::printf(" (order %.2f)", std::log2(std::abs(previous[k] / errors.back())));
      }
      std::printf("\n");
      // Consistent mass, conforming elements: Rayleigh–Ritz bounds from above.
      for (double e : errors) CHECK(e > -1e-12);
      // Both variants converge at order 2 (the exact element too: its stiffness is exact,
      // its mass is not). The fourth mode, above the cutoff ω_c = √(K/I_ρ), becomes
      // asymptotic later on the linear element (orders 1.6, 1.8, 1.9 from N = 16 to 64).
      if (N >= 16 && previous.size() == errors.size())
        for (std::size_t k = 0; k < errors.size(); ++k) {
          INFO(name << " element, mode " << k + 1 << ", N = " << N);
          if (k < 3 || N == 64) CHECK(std::log2(previous[k] / errors[k]) > 1.8);
        }
      previous = errors;
    }
    CHECK(std::abs(previous[0]) < (element == models::TimoshenkoVariant::exact ? 1e-4 : 1e-3));
  }
}

TEST_CASE("endo exact spectrum, hubs free: the rigid turn at 0, then the FE's limits", "[endo]")
{
  const EndoArm arm = endo_arm();
  const auto exact = test_support::endo_frequencies(arm, {false, false}, 6);
  REQUIRE(exact.size() == 6);
  CHECK(exact[0] == 0.0);  // the turn about the contact point
  const auto lo = analysis::natural_modes(assemble(32, models::TimoshenkoVariant::exact).system, {}, 6).omega;
  const auto hi = analysis::natural_modes(assemble(64, models::TimoshenkoVariant::exact).system, {}, 6).omega;
  for (int i = 1; i < 6; ++i) {
    INFO("mode " << i + 1 << ": exact " << exact[std::size_t(i)] << ", FE " << lo[i] << ", " << hi[i]);
    const double e32 = lo[i] / exact[std::size_t(i)] - 1, e64 = hi[i] / exact[std::size_t(i)] - 1;
    CHECK(e64 > 0.0);
    CHECK(e64 < 1e-3);
    CHECK(std::log2(e32 / e64) == Approx(2.0).margin(0.2));  // h², as with the hubs locked
    CHECK(test_support::endo_count_below(arm, {false, false}, exact[std::size_t(i)] * (1 - 1e-8)) == i);
    CHECK(test_support::endo_count_below(arm, {false, false}, exact[std::size_t(i)] * (1 + 1e-8)) == i + 1);
  }
  const auto locked = test_support::endo_frequencies(arm, {true, true}, 6);
  for (int i = 0; i < 6; ++i) CHECK(exact[std::size_t(i)] <= locked[std::size_t(i)]);
}
