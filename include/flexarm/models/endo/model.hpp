#pragma once
/// @file The Endo, Sasaki and Matsuno scenario model: Timoshenko arm on a slider and a motor,
/// discretisation, sensors, boundary controller (4)–(5).
#include "flexarm/models/arm/model.hpp"
#include "flexarm/models/endo/boundary_controller.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/endo/parameters.hpp"
#include "flexarm/models/load_sensor.hpp"
#include "flexarm/models/model.hpp"

namespace flexarm::models::endo {

/// The section constants the controller computes with (Fig. 2(f): E × 1.05, G with it).
struct ControllerConstants {
  double youngs_modulus = 0.0;  ///< E [Pa]; 0: the arm's
  double shear_modulus = 0.0;   ///< G [Pa]; 0: the arm's
};

/// The model section of a `model: endo` config (docs/config.md), as plain data.
struct Endo final : ModelSpec {
  EndoArm arm = endo_arm();
  double desired_force = 100.0;          ///< f_d = −λ_d [N], positive pushes
  double desired_slider_position = 0.1;  ///< s_d [m]
  EndoDiscretizationOptions discretization;
  BoundaryGains gains{};  ///< the paper's k_i (k̃_i = M k_i, J k_i)
  ControllerConstants controller_constants;
  LoadSensor cancellation = LoadSensor::consistent_reaction;  ///< what the law cancels the hub loads with
  /// false: `controller: {type: none}`, no control law (every hub locked, prescribed or free).
  bool boundary_control = true;
  double force_filter_bandwidth = 200.0;  ///< ω_c of contact_force_filtered [rad/s]

  /// arm::build_arm of to_arm(*this), and what is Endo's own: the desired statics (eq. (3))
  /// beside the FE's (with control), the controller's constants in the run summary, and the
  /// exact natural frequencies of the clamped arm on its hubs.
  [[nodiscard]] BuiltModel build() const override;
};

/// The spec as a `model: arm` spec: arm_description and arm_options, the boundary controller
/// (or none) with θ_d from eq. (3) and the section constants it computes with.
[[nodiscard]] arm::ArmModel to_arm(const Endo& spec);

}  // namespace flexarm::models::endo
