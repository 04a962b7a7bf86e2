// Convergence versus element count for the Morita arm: static errors, locked-motor
// eigenvalue errors and observed orders, and the two root-moment readings along a short
// PDS step. Prints tables; docs/validation.md records a run.
//
//   build/bench/flexarm_convergence [max_N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "flexarm/analysis/modes.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/config/load_scenario.hpp"
#include "flexarm/models/morita2002/closed_forms.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/exact_spectrum.hpp"
#include "flexarm/scenario_runner.hpp"

using namespace flexarm;
using namespace flexarm::models::morita2002;

namespace {

MoritaArm morita_arm() { return morita2002_arm(); }

void statics(int max_n)
{
  const auto arm = morita_arm();
  const auto d = desired_state(arm, 2.0);
  std::printf("\n# FE static solution vs closed forms (16)-(18): largest relative nodal error\n   N   error\n");
  for (int N = 1; N <= max_n; N *= 2) {
    const auto disc = assemble_morita(arm, N);
    const auto s = analysis::static_solve(disc.system, Eigen::VectorXd::Constant(1, -2.0), {0});
    double worst = std::abs(s.q[disc.dofs.theta()] - d.theta_d) / d.theta_d;
    for (int i = 1; i <= N; ++i) {
      const double r = disc.dofs.node_position(i);
      worst = std::max(worst, std::abs(s.q[disc.dofs.w(i)] - d.w(r)) / d.w_tip_d);
      worst = std::max(worst, std::abs(s.q[disc.dofs.slope(i)] - d.slope(r)) / d.slope(arm.length));
      worst = std::max(worst, std::abs(s.q[disc.dofs.twist(i)] - d.phi(r)) / d.phi_tip_d);
    }
    std::printf("%4d   %.2e\n", N, worst);
  }
}

void spectra(int max_n, TorsionElement torsion, const char* label)
{
  const auto arm = morita_arm();
  constexpr int n_modes = 10;
  const auto exact = exact_locked_motor_frequencies(arm, n_modes);
  std::printf("\n# locked-motor frequencies, %s torsion: relative error of omega^2 (observed order)\n", label);
  std::printf("exact omega [rad/s]:");
  for (double w : exact) std::printf(" %.4f", w);
  std::printf("\n   N");
  for (int i = 1; i <= n_modes; ++i) std::printf("   mode %-9d", i);
  std::printf("\n");
  std::vector<double> prev;
  for (int N = 2; N <= max_n; N *= 2) {
    const auto fe = analysis::constrained_modes(assemble_morita(arm, {N, torsion}).system, {0 /* θ */}, n_modes);
    std::printf("%4d", N);
    std::vector<double> err;
    for (int i = 0; i < n_modes; ++i) {
      if (std::size_t(i) >= fe.size()) {  // a coarse mesh has fewer modes
        std::printf("   %-16s", "-");
        err.push_back(std::nan(""));
        continue;
      }
      const double e = std::abs(fe[std::size_t(i)] * fe[std::size_t(i)] / (exact[std::size_t(i)] * exact[std::size_t(i)]) - 1);
      err.push_back(e);
      if (prev.empty()) std::printf("   %.2e       ", e);
      else std::printf("   %.2e (%4.1f)", e, std::log2(prev[std::size_t(i)] / e));
    }
    std::printf("\n");
    prev = err;
  }
}

void root_moments(int max_n)
{
  std::printf("\n# PDS step, t <= 0.2 s: max |strain gauge - consistent reaction| root moment over t >= 0.05 s\n");
  std::printf("   N   max gap [N m]   rate\n");
  double prev = 0;
  for (int N = 2; N <= std::min(max_n, 32); N *= 2) {
    auto sc = config::load_scenario(std::string(FLEXARM_DATA_DIR) + "/morita2002/pds_step.yaml",
                                    {"discretization.elements=" + std::to_string(N), "solver.t_end=0.2",
                                     "output.interval=0.005"});
    const auto model = sc.spec->build();
    const auto names = trace::header(model.columns);
    auto col = [&](const char* name) { return std::size_t(std::find(names.begin(), names.end(), name) - names.begin()); };
    const std::size_t t = col("t"), gauge = col("root_moment_gauge"), reaction = col("root_moment_reaction");
    double gap = 0;
    run_model(model, sc.simulation, [&](const std::vector<double>& r) {
      if (r[t] >= 0.05) gap = std::max(gap, std::abs(r[gauge] - r[reaction]));
    });
    if (prev > 0) std::printf("%4d   %.3e       %.2f\n", N, gap, std::log2(prev / gap));
    else std::printf("%4d   %.3e\n", N, gap);
    prev = gap;
  }
}

}  // namespace

int main(int argc, char** argv)
{
  const int max_n = argc > 1 ? std::atoi(argv[1]) : 64;
  statics(max_n);
  spectra(max_n, TorsionElement::quadratic, "quadratic");
  spectra(max_n, TorsionElement::linear, "linear");
  root_moments(max_n);
  return 0;
}
