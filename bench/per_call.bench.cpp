// Per-call costs versus element count N (Google Benchmark; slopes fitted with Complexity):
// assembly, the DAE residual and Jacobian values, one exact-propagation row, the exact
// propagator's matrix exponential, and the modal basis. Run:
//   build/bench/flexarm_per_call [--benchmark_filter=Residual]
// CI runs a reduced form (small N, short times) so that it cannot rot.
#include <benchmark/benchmark.h>

#include "flexarm/analysis/propagator.hpp"
#include "flexarm/analysis/reduction.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/models/morita2002/model.hpp"

namespace {

using namespace flexarm;
using namespace flexarm::models::morita2002;

Morita2002 spec(benchmark::State& state)
{
  Morita2002 s;
  s.discretization.elements = int(state.range(0));
  return s;
}

void Assembly(benchmark::State& state)
{
  const auto s = spec(state);
  for (auto _ : state) benchmark::DoNotOptimize(assemble_morita(s.arm, s.discretization).system.M.nonZeros());
  state.SetComplexityN(state.range(0));
}

template <bool jacobian>
void DaeCall(benchmark::State& state)
{
  const auto model = spec(state).build();
  const dae::ClosedLoopDae dae(model.system, *model.controller, model.instrument);
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(dae.size(), 1e-3),
                        yp = Eigen::VectorXd::Constant(dae.size(), -1e-3);
  Eigen::VectorXd r(dae.size());
  std::vector<double> values(dae.jacobian_pattern().nnz());
  for (auto _ : state) {
    if constexpr (jacobian) dae.jacobian_values(0.1, 1e3, y, yp, values.data());
    else dae.residual(0.1, y, yp, r);
    benchmark::ClobberMemory();
  }
  state.SetComplexityN(state.range(0));
}
void Residual(benchmark::State& state) { DaeCall<false>(state); }
void Jacobian(benchmark::State& state) { DaeCall<true>(state); }

void ExactRow(benchmark::State& state)
{
  const auto model = spec(state).build();
  const analysis::LtiClosedLoop loop = analysis::linearize(model.system, *model.controller, model.instrument);
  const auto step = analysis::propagator(loop, 1e-3);
  Eigen::VectorXd z = analysis::rest(loop, Eigen::VectorXd::Zero(1)), input = Eigen::VectorXd::Zero(2);
  input[0] = 1.0;
  for (auto _ : state) {
    z = step.phi * z + step.gamma * input;
    benchmark::DoNotOptimize(z.data());
  }
  state.SetComplexityN(state.range(0));
}

void MatrixExponential(benchmark::State& state)
{
  const auto model = spec(state).build();
  const analysis::LtiClosedLoop loop = analysis::linearize(model.system, *model.controller, model.instrument);
  for (auto _ : state) benchmark::DoNotOptimize(analysis::propagator(loop, 1e-3).phi.data());
  state.SetComplexityN(state.range(0));
}

void ModalBasis(benchmark::State& state)
{
  const auto s = spec(state);
  const auto disc = assemble_morita(s.arm, s.discretization);
  const Eigen::MatrixXd loads = Eigen::MatrixXd(disc.system.G).transpose();
  for (auto _ : state)
    benchmark::DoNotOptimize(analysis::craig_bampton_basis(disc.system, {disc.dofs.theta()}, 16, loads).data());
  state.SetComplexityN(state.range(0));
}

}  // namespace

// Sparse, per-element work: linear in N to 10⁴ elements.
BENCHMARK(Assembly)->RangeMultiplier(4)->Range(16, 16384)->Complexity(benchmark::oN);
BENCHMARK(Residual)->RangeMultiplier(4)->Range(16, 16384)->Complexity(benchmark::oN);
BENCHMARK(Jacobian)->RangeMultiplier(4)->Range(16, 16384)->Complexity(benchmark::oN);
// Dense: the exact propagator's row (n² in n ≈ 8N states) and its exponential (n³), and the
// modal basis (a dense eigenproblem of the arm, n³).
BENCHMARK(ExactRow)->RangeMultiplier(2)->Range(8, 64)->Complexity(benchmark::oNSquared);
BENCHMARK(MatrixExponential)
    ->RangeMultiplier(2)
    ->Range(8, 64)
    ->Complexity(benchmark::oNCubed)
    ->Unit(benchmark::kMillisecond);
// Sparse Cholesky and shift-invert Lanczos for the 16 lowest modes (dense below 200 unknowns).
BENCHMARK(ModalBasis)->RangeMultiplier(4)->Range(64, 16384)->Complexity(benchmark::oN)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
