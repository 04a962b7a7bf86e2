#include "flexarm/scenario_runner.hpp"

#include <chrono>

#include "flexarm/simulate.hpp"

namespace flexarm {

ScenarioModel::ScenarioModel(const config::Scenario& scenario)
    : scenario_(scenario),
      desired_(analysis::desired_state(scenario.arm, scenario.desired_force)),
      disc_(assembly::assemble_morita(scenario.arm, scenario.discretization, scenario.sensors)),
      fe_static_(analysis::fe_static_solve(disc_, scenario.desired_force)),
      controller_(scenario.gains, desired_.theta_d, desired_.root_moment_d)
{
  dae_ = std::make_unique<dae::ClosedLoopDae>(
      disc_.system, controller_, dae::OutputFilter{control::Channel::contact_force, scenario.force_filter_bandwidth});
  const trace::LyapunovWeights w{1.0, 1.0 + scenario.gains.ks, scenario.gains.kp};
  observer_ = std::make_unique<trace::MoritaObserver>(disc_, *dae_, fe_static_.q, w);
}

trace::RunSummary run_scenario(const config::Scenario& scenario,
                               const std::function<void(const trace::TraceRow&)>& sink)
{
  const auto start = std::chrono::steady_clock::now();
  ScenarioModel model(scenario);
  trace::SummaryAccumulator summary(scenario.desired_force);
  const auto& observer = model.observer();
  const SimulationResult result =
      simulate(model.dae(), scenario.simulation, [&](double t, const Eigen::VectorXd& y, const Eigen::VectorXd& yp) {
        const trace::TraceRow row = observer.row(t, y, yp);
        summary.add(row);
        sink(row);
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary.finish(result.stats, wall);
}

}  // namespace flexarm
