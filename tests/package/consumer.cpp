// Uses flexarm's package through the umbrella header: the static equilibrium and a 10 ms PDS
// step of the Morita arm; with CONSUMER_CONFIG also a scenario loaded through flexarm::config.
#include <cmath>
#include <cstdio>

#ifdef CONSUMER_CONFIG
#include <flexarm/config/load_scenario.hpp>
#endif
#include <flexarm/flexarm.hpp>

int main()
{
  namespace morita = flexarm::models::morita2002;
  const morita::MoritaArm arm = morita::morita2002_arm();
  const auto desired = morita::desired_state(arm, 2.0);
  const auto disc = morita::assemble_morita(arm, 4);
  const morita::PdsController pds({20, 10, 5}, desired.theta_d, desired.root_moment_d);
  flexarm::dae::ClosedLoopDae dae(disc.system, pds);
  flexarm::SimulationOptions options;
  options.t_end = 0.01;
  long rows = 0;
  flexarm::simulate(dae, options, [&](double, const Eigen::VectorXd&, const Eigen::VectorXd&) { ++rows; });
#ifdef CONSUMER_CONFIG
  const auto sc = flexarm::config::parse_scenario("model: morita2002\narm: {length: 0.85, mass_per_length: 0.307, "
                                                  "torsional_inertia_per_length: 4.11e-5, bending_stiffness: 5.43, "
                                                  "torsional_stiffness: 7.61}\nmotor: {inertia: 0.137}\ntip_body: "
                                                  "{mass: 1.34, inertia_x: 4.5e-3, com_offset: -0.05, contact_offset: "
                                                  "0.13}\ncontroller: {type: pd, kp: 20, kd: 10}\n",
                                                  "consumer.yaml");
  const auto model = sc.spec->build();
  std::printf("flexarm %s: theta_d = %.6f rad, %ld rows, %s model with %zu trace columns\n", FLEXARM_VERSION_STRING,
              desired.theta_d, rows, model.name.c_str(), model.columns.size());
  return rows == 11 && std::abs(desired.theta_d - 0.0931462511) < 1e-9 && model.columns.size() == 15 ? 0 : 1;
#else
  std::printf("flexarm %s: theta_d = %.6f rad, %ld rows (core only)\n", FLEXARM_VERSION_STRING, desired.theta_d, rows);
  return rows == 11 && std::abs(desired.theta_d - 0.0931462511) < 1e-9 ? 0 : 1;
#endif
}
