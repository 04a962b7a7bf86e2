#pragma once
/// @file The Morita et al. (2002) scenario model: arm, discretisation, sensors, PD/PDS law.
#include "flexarm/models/arm/model.hpp"
#include "flexarm/models/load_sensor.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/parameters.hpp"
#include "flexarm/models/morita2002/pds_controller.hpp"

namespace flexarm::models::morita2002 {

/// The model section of a `model: morita2002` config (docs/config.md), as plain data.
struct Morita2002 final : ModelSpec {
  MoritaArm arm = morita2002_arm();
  double desired_force = 2.0;  ///< f_d [N]
  MoritaDiscretizationOptions discretization;
  MoritaSensors sensors;
  LoadSensor root_moment = LoadSensor::consistent_reaction;  ///< which reading feeds M_root of the law (51)
  double force_filter_bandwidth = 200.0;                     ///< ω_c of the contact_force_filtered instrument [rad/s]
  PdsGains gains{20, 10, 5};

  /// arm::build_arm of to_arm(*this), and what is Morita's own: the desired statics (16)–(18)
  /// beside the FE's, the trace columns of docs/trace.md (tau, root_moment as the law's sensor,
  /// the Lyapunov function (19)), its field output (w and the torsion angle) and the exact
  /// natural frequencies of Appendix A (Euler–Bernoulli beam).
  [[nodiscard]] BuiltModel build() const override;
};

/// The spec as a `model: arm` spec: arm_description and arm_options, the PD/PDS law on the
/// motor with its targets θ_d and M_root,d from the closed forms (16)–(18).
[[nodiscard]] arm::ArmModel to_arm(const Morita2002& spec);

}  // namespace flexarm::models::morita2002
