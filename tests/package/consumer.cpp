// Uses the installed package through the umbrella header: the static equilibrium and a
// 10 ms PDS step of the Morita arm.
#include <cmath>
#include <cstdio>

#include <flexarm/flexarm.hpp>

int main()
{
  const flexarm::model::MoritaArm arm = flexarm::model::morita2002_arm();
  const auto desired = flexarm::analysis::desired_state(arm, 2.0);
  const auto disc = flexarm::assembly::assemble_morita(arm, 4);
  const flexarm::control::PdsController pds({20, 10, 5}, desired.theta_d, desired.root_moment_d);
  flexarm::dae::ClosedLoopDae dae(disc.system, pds);
  flexarm::SimulationOptions options;
  options.t_end = 0.01;
  long rows = 0;
  flexarm::simulate(dae, options, [&](double, const Eigen::VectorXd&, const Eigen::VectorXd&) { ++rows; });
  std::printf("flexarm %s: theta_d = %.6f rad, %ld rows\n", FLEXARM_VERSION_STRING, desired.theta_d, rows);
  return rows == 11 && std::abs(desired.theta_d - 0.0931462511) < 1e-9 ? 0 : 1;
}
