#pragma once
/// @file The Endo, Sasaki and Matsuno scenario model: Timoshenko arm on a slider and a motor,
/// discretisation, sensors, boundary controller (4)–(5).
#include "flexarm/models/endo/boundary_controller.hpp"
#include "flexarm/models/endo/discretization.hpp"
#include "flexarm/models/endo/parameters.hpp"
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
  Cancellation cancellation = Cancellation::consistent_reaction;
  /// false: `controller: {type: none}`, no control law (every hub locked, prescribed or free).
  bool boundary_control = true;
  double force_filter_bandwidth = 200.0;  ///< ω_c of contact_force_filtered [rad/s]

  /// The FE model (assemble_endo), its desired statics (eq. (3) and FE, slider held at s_d),
  /// the boundary controller, the force instrument and the trace columns of docs/trace.md.
  /// Without control (type none): no target and no statics; the hubs' reactions are columns.
  [[nodiscard]] BuiltModel build() const override;
};

}  // namespace flexarm::models::endo
