#pragma once
/// @file `model: arm`: any arm the one builder makes (models/arm/description.hpp), with one of
/// the papers' controllers or none; desired statics from the FE static solve. It is the only
/// model builder of arms: the papers' presets translate their spec to an ArmModel (`to_arm`)
/// and decorate what build_arm makes with what is their own.
#include <memory>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "flexarm/models/arm/discretization.hpp"
#include "flexarm/models/endo/boundary_controller.hpp"
#include "flexarm/models/load_sensor.hpp"
#include "flexarm/models/model.hpp"
#include "flexarm/models/morita2002/pds_controller.hpp"

namespace flexarm::models::arm {

enum class Control {
  none,      ///< no law: hubs locked, prescribed or free
  pds,       ///< Morita's PD/PDS law (51) on the motor (K_s = 0: PD)
  boundary,  ///< Endo's boundary controller (4)–(5) on slider and motor
};

/// What a controller is told where it is not the FE model's desired statics: a preset's
/// closed forms, and a controller's own section constants (Endo's Fig. 2(f)).
struct ControllerTargets {
  std::optional<double> theta_d;        ///< θ_d [rad]; none: the FE statics'
  std::optional<double> root_moment_d;  ///< the PD/PDS law's M_root,d [N·m]; none: the FE statics' hub torque
  double shear_scale = 1.0;             ///< the boundary law's K_controller / K_plant
  double moment_scale = 1.0;            ///< the boundary law's EI_controller / EI_plant
};

/// The model section of a `model: arm` config (docs/config.md), as plain data. Its w counts
/// along the rotation (Deflection::along_rotation, as Endo's); a preset's may count it against.
struct ArmModel final : ModelSpec {
  ArmDescription arm;
  ArmDiscretizationOptions discretization;
  int modes = 0;             ///< > 0: the modal arm (models::modal_arm)
  double modal_ratio = 0.0;  ///< its modal damping ratio
  Control control = Control::none;
  morita2002::PdsGains pds_gains;
  endo::BoundaryGains boundary_gains{};  ///< the paper's k_i (per unit M and J)
  /// The root moment of the PD/PDS law, or what the boundary law cancels the hub loads with.
  LoadSensor sensor = LoadSensor::consistent_reaction;
  double desired_force = 0.0;             ///< f_d [N], positive pushes
  double desired_slider_position = 0.0;   ///< s_d [m], boundary control
  double force_filter_bandwidth = 200.0;  ///< ω_c of contact_force_filtered [rad/s]
  ControllerTargets targets;
  /// The targets for another desired force (a preset's closed forms); empty: `targets` at every
  /// force (the FE statics' where they give none). BuiltModel::command_by_desired_force is
  /// measured with it.
  std::function<ControllerTargets(double desired_force)> targets_at;

  /// The FE model's coordinates (dof_map), known before it is built.
  [[nodiscard]] ArmDofMap dofs() const { return dof_map(arm, discretization); }
  /// build_arm(*this).model.
  [[nodiscard]] BuiltModel build() const override;
};

/// The full FE mesh of a built arm and the modal basis its system is projected on: where a
/// functional of the mesh's coordinates (a field at x, a moment) becomes one of the system's.
struct ArmMesh {
  ArmDiscretization full;  ///< its description, dof map and options (its system left empty)
  Eigen::MatrixXd basis;   ///< V of the modal arm; empty: the system is the full mesh
  [[nodiscard]] dae::Functional on_system(const dae::Functional& f) const;
};

/// What build_arm makes: the model, and the mesh a preset takes its own functionals on.
struct BuiltArm {
  BuiltModel model;
  std::shared_ptr<const ArmMesh> mesh;
};

/// The one arm builder, in this order: the numerical-range checks, the FE arm (assemble_arm)
/// and its modal reduction, the continuum counterpart, the desired statics from the FE static
/// solve (contact force f_d; the controlled actuators free; locked hubs at 0, the slider at s_d
/// under boundary control), the controller bound to it, the force instrument, the columns of
/// docs/trace.md that apply to this arm, and its field output (w, rotation, torsion).
[[nodiscard]] BuiltArm build_arm(const ArmModel& spec);

/// "root moment from strain_gauge" (pds), "hub loads cancelled with consistent_reaction"
/// (boundary): the reading the law takes, for the run summary; empty without a law.
[[nodiscard]] std::string describe_sensor(Control control, LoadSensor sensor);

/// One quantity of a field output: its column and the field along the arm's mesh.
struct ArmField {
  FieldQuantity quantity;
  dae::Functional (*at)(const ArmDiscretization& mesh, double x);  ///< displacement_at, rotation_at or twist_at
};

/// model.field_quantities, field_length and field_at: `fields` along `mesh`, on the system's
/// coordinates.
void set_field_output(BuiltModel& model, std::shared_ptr<const ArmMesh> mesh, const std::vector<ArmField>& fields);

}  // namespace flexarm::models::arm
