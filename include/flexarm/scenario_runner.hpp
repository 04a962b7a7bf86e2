#pragma once
/// @file Builds and runs a config::Scenario: model → discretisation → DAE → IDA → trace.
#include <functional>
#include <memory>

#include "flexarm/analysis/statics.hpp"
#include "flexarm/assembly/morita_arm.hpp"
#include "flexarm/config/scenario.hpp"
#include "flexarm/control/pds_controller.hpp"
#include "flexarm/dae/closed_loop_dae.hpp"
#include "flexarm/trace/morita_observer.hpp"
#include "flexarm/trace/run_summary.hpp"

namespace flexarm {

/// Everything a scenario builds, in data-flow order, each stage reading the previous.
class ScenarioModel {
 public:
  explicit ScenarioModel(const config::Scenario& scenario);
  ScenarioModel(const ScenarioModel&) = delete;
  ScenarioModel& operator=(const ScenarioModel&) = delete;

  [[nodiscard]] const config::Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const analysis::DesiredState& desired() const { return desired_; }
  [[nodiscard]] const assembly::MoritaDiscretization& discretization() const { return disc_; }
  [[nodiscard]] const analysis::StaticSolution& fe_static() const { return fe_static_; }
  [[nodiscard]] const control::PdsController& controller() const { return controller_; }
  [[nodiscard]] dae::ClosedLoopDae& dae() { return *dae_; }
  [[nodiscard]] const trace::MoritaObserver& observer() const { return *observer_; }

 private:
  config::Scenario scenario_;
  analysis::DesiredState desired_;
  assembly::MoritaDiscretization disc_;
  analysis::StaticSolution fe_static_;
  control::PdsController controller_;
  std::unique_ptr<dae::ClosedLoopDae> dae_;
  std::unique_ptr<trace::MoritaObserver> observer_;
};

/// Simulates the scenario, handing every output row to `sink` as it is computed.
/// Throws SolverError on an integrator failure (rows so far have reached the sink).
trace::RunSummary run_scenario(const config::Scenario& scenario,
                               const std::function<void(const trace::TraceRow&)>& sink);

}  // namespace flexarm
