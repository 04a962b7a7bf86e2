#pragma once
/// @file `model: arm`: any arm the one builder makes (models/arm/description.hpp), with one of
/// the papers' controllers or none; desired statics from the FE static solve.
#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/endo/boundary_controller.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/models/morita2002/pds_controller.hpp"

namespace flexarm::models::arm {

enum class Control {
  none,      ///< no law: hubs locked, prescribed or free
  pds,       ///< Morita's PD/PDS law (51) on the motor (K_s = 0: PD)
  boundary,  ///< Endo's boundary controller (4)–(5) on slider and motor
};

/// Which reading feeds the PD/PDS law's root moment.
enum class MomentSensor {
  consistent_reaction,  ///< root_moment_reaction
  strain_gauge,         ///< root_moment_gauge at sensors.gauge_position
};

/// The model section of a `model: arm` config (docs/config.md), as plain data. Its w counts
/// along the rotation (Deflection::along_rotation, as Endo's).
struct ArmModel final : ModelSpec {
  ArmDescription arm;
  ArmDiscretizationOptions discretization;
  int modes = 0;             ///< > 0: the modal arm (models::modal_arm)
  double modal_ratio = 0.0;  ///< its modal damping ratio
  Control control = Control::none;
  morita2002::PdsGains pds_gains;
  MomentSensor moment_sensor = MomentSensor::consistent_reaction;
  endo::BoundaryGains boundary_gains{};  ///< the paper's k_i (per unit M and J)
  endo::Cancellation cancellation = endo::Cancellation::consistent_reaction;
  double desired_force = 0.0;             ///< f_d [N], positive pushes
  double desired_slider_position = 0.0;   ///< s_d [m], boundary control
  double force_filter_bandwidth = 200.0;  ///< ω_c of contact_force_filtered [rad/s]

  /// The FE model (assemble_arm), the desired statics from the FE static solve (contact force
  /// f_d; the controlled actuators free; locked hubs at 0, the slider at s_d under boundary
  /// control), the controller bound to it, the force instrument and the columns of
  /// docs/trace.md that apply to this arm.
  [[nodiscard]] BuiltModel build() const override;
};

}  // namespace flexarm::models::arm
