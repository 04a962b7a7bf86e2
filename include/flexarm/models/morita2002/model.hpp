#pragma once
/// @file The Morita et al. (2002) scenario model: arm, discretisation, sensors, PD/PDS law.
#include "flexarm/models/model.hpp"
#include "flexarm/models/morita2002/discretization.hpp"
#include "flexarm/models/morita2002/parameters.hpp"
#include "flexarm/models/morita2002/pds_controller.hpp"

namespace flexarm::models::morita2002 {

/// Which reading feeds M_root of the PD/PDS law (51).
enum class RootMomentSensor {
  strain_gauge,         ///< root_moment_gauge: EI w_h''(r_g) from the shape functions
  consistent_reaction,  ///< root_moment_reaction: τ − J_m θ̈, the load the discrete arm exerts on the motor
};

[[nodiscard]] inline const char* reading_name(RootMomentSensor s)
{
  return s == RootMomentSensor::strain_gauge ? "root_moment_gauge" : "root_moment_reaction";
}

/// The model section of a `model: morita2002` config (docs/config.md), as plain data.
struct Morita2002 final : ModelSpec {
  MoritaArm arm = morita2002_arm();
  double desired_force = 2.0;  ///< f_d [N]
  MoritaDiscretizationOptions discretization;
  MoritaSensors sensors;
  RootMomentSensor root_moment = RootMomentSensor::consistent_reaction;
  double force_filter_bandwidth = 200.0;  ///< ω_c of the contact_force_filtered instrument [rad/s]
  PdsGains gains{20, 10, 5};

  /// The FE model (assemble_morita), its desired statics (16)–(18) and FE, the PD/PDS law
  /// bound to the selected root-moment reading, the force instrument, and the trace columns
  /// of docs/trace.md (Lyapunov function (19) included).
  [[nodiscard]] BuiltModel build() const override;
};

}  // namespace flexarm::models::morita2002
