#include "flexarm/scenario_runner.hpp"

#include <chrono>

#include "flexarm/simulate.hpp"

namespace flexarm {

trace::RunSummary run_model(const models::BuiltModel& model, const SimulationOptions& options, const RowSink& sink)
{
  const auto start = std::chrono::steady_clock::now();
  dae::ClosedLoopDae dae(model.system, *model.controller, model.instrument);
  trace::SummaryAccumulator summary(trace::header(model.columns), model.desired_force, model.summary_peaks);
  std::vector<double> row;
  const SimulationResult result =
      simulate(dae, options, [&](double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) {
        trace::evaluate(model.columns, dae, t, y, yp, row);
        summary.add(row);
        sink(row);
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary.finish(result.stats, wall);
}

}  // namespace flexarm
