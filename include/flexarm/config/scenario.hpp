#pragma once
/// @file A simulation scenario as plain data: what a YAML config describes (docs/config.md).
#include <string>

#include "flexarm/assembly/morita_arm.hpp"
#include "flexarm/control/disturbance.hpp"
#include "flexarm/control/pds_controller.hpp"
#include "flexarm/model/morita_arm.hpp"
#include "flexarm/simulate.hpp"

namespace flexarm::config {

enum class ControllerType { pd, pds };

struct Scenario {
  std::string source;  ///< the config file it came from (for messages)
  model::MoritaArm arm;
  double desired_force = 2.0;  ///< f_d [N]
  assembly::MoritaDiscretizationOptions discretization;
  assembly::MoritaSensors sensors;
  double force_filter_bandwidth = 200.0;  ///< ω_c of the contact_force_filtered instrument [rad/s]
  ControllerType controller = ControllerType::pds;
  control::PdsGains gains;
  bool allow_unproven_gains = false;
  SimulationOptions simulation;
  std::string output_file;  ///< trace path; default "<config stem>.csv"
};

}  // namespace flexarm::config
