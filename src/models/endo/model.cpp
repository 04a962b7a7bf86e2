#include "flexarm/models/endo/model.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/analysis/reduction.hpp"
#include "flexarm/control/no_control.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/models/arm/numerical_range.hpp"
#include "flexarm/models/endo/closed_forms.hpp"

namespace flexarm::models::endo {

BuiltModel Endo::build() const
{
  arm::ArmKeys names;
  names.bending_stiffness = {"arm.youngs_modulus", "arm.second_moment_of_area"};
  names.shear_stiffness = {"arm.shear_coefficient", "arm.shear_modulus", "arm.area"};
  {
    const arm::ArmDescription a = describe(arm, discretization.slider, discretization.motor);
    arm::check_numerical_range(a, names, keys);
    arm::check_damping_range(a, discretization.damping, discretization.modal_ratio, names, keys);
  }
  const double lambda_d = -desired_force;
  const DesiredState d = desired_state(arm, lambda_d, desired_slider_position);
  // The controller's view of the arm: its own E and G (eq. (3) with them gives its θ_d).
  EndoArm believed = arm;
  if (controller_constants.youngs_modulus > 0.0) believed.youngs_modulus = controller_constants.youngs_modulus;
  if (controller_constants.shear_modulus > 0.0) believed.shear_modulus = controller_constants.shear_modulus;
  const DesiredState dc = desired_state(believed, lambda_d, desired_slider_position);

  arm::ArmDiscretization disc = assemble_endo(arm, discretization);
  const std::vector<Eigen::Index> hub = arm::hub_coordinates(disc.dofs);
  const Eigen::Index s_index = disc.dofs.s();
  // The field output's functionals on the full mesh, carried through the modal basis if any.
  auto mesh = std::make_shared<arm::ArmDiscretization>();
  mesh->arm = disc.arm;
  mesh->dofs = disc.dofs;
  mesh->timoshenko = disc.timoshenko;
  auto basis = std::make_shared<Eigen::MatrixXd>();
  std::shared_ptr<const analysis::FeMesh> mesh_of_modes = arm::fe_mesh(disc);
  if (discretization.modes > 0) {  // q = V η: s, θ, the contact force's static shape, the modes
    ModalArm reduced = modal_arm(disc.system, hub, discretization.modes, discretization.modal_ratio);
    mesh_of_modes = arm::fe_mesh(disc, &reduced);
    disc.system = std::move(reduced.system);
    *basis = std::move(reduced.basis);
  }
  const dae::MechanicalSystem& S = disc.system;
  const Eigen::Index slider = S.actuator("slider_force"), motor = S.actuator("hub_torque");
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(1, lambda_d);
  analysis::StaticSolution fe{Eigen::VectorXd::Zero(S.n_dofs()), Eigen::VectorXd::Zero(S.n_actuators())};
  if (boundary_control)
    fe = arm::naming_keys(keys, {"contact.desired_force", "contact.desired_slider_position"}, [&] {
      return analysis::static_solve(S, lambda, {slider, motor}, {{s_index, desired_slider_position}});
    });

  BuiltModel m;
  m.continuum = arm::continuum_of(disc, discretization.modal_ratio);
  m.name = "endo";
  const int N = discretization.elements;
  const char* element = discretization.element == BeamElement::exact ? "exact-stiffness" : "linear";
  m.discretization = describe_discretization("N = " + std::to_string(N) + " " + element + " Timoshenko elements",
                                             S.n_dofs(), discretization.modes, discretization.modal_ratio);
  m.discretization_brief = "N = " + std::to_string(N);
  m.notes = std::string("hub loads cancelled with ") +
            (cancellation == Cancellation::consistent_reaction ? "consistent_reaction" : "strain_gauge");
  if (believed.youngs_modulus != arm.youngs_modulus || believed.shear_modulus != arm.shear_modulus)
    m.notes += "; controller E = " + formatted("%g", believed.youngs_modulus) +
               " Pa, G = " + formatted("%g", believed.shear_modulus) + " Pa";

  BoundaryGains tilde = gains;
  for (int i = 0; i < 4; ++i) tilde[std::size_t(i)] *= arm.slider_mass;
  for (int i = 4; i < 8; ++i) tilde[std::size_t(i)] *= arm.motor_inertia;
  BoundaryTarget target;
  target.lambda_d = lambda_d;
  target.s_d = desired_slider_position;
  target.theta_d = dc.theta_d;
  target.length = arm.length;
  target.shear_scale = believed.shear_stiffness() / arm.shear_stiffness();
  target.moment_scale = believed.bending_stiffness() / arm.bending_stiffness();
  if (boundary_control) m.controller = std::make_unique<BoundaryController>(tilde, target, cancellation);
  else m.controller = std::make_unique<control::NoControl>();
  m.gains_proven = !boundary_control || satisfies_condition_16(gains);
  m.instrument = {"contact_force", force_filter_bandwidth};
  m.q_static = fe.q;
  m.u_static = fe.u;
  m.desired_force = boundary_control ? desired_force : std::numeric_limits<double>::quiet_NaN();

  // docs/trace.md, in this order.
  m.columns = {trace::reading_column(S, "s"),
               trace::reading_column(S, "s_dot"),
               trace::reading_column(S, "theta"),
               trace::reading_column(S, "theta_dot"),
               trace::command_column(S, "slider_force", "F_s"),
               trace::command_column(S, "hub_torque", "tau_m"),
               trace::disturbance_column(S, "slider_force", "F_s_disturbance"),
               trace::disturbance_column(S, "hub_torque", "tau_m_disturbance"),
               trace::reading_column(S, "contact_force"),
               trace::filtered_column("contact_force_filtered", "N"),
               trace::reading_column(S, "root_shear"),
               trace::reading_column(S, "root_shear_rate"),
               trace::reading_column(S, "root_moment"),
               trace::reading_column(S, "root_moment_rate"),
               trace::reading_column(S, "root_shear_reaction"),
               trace::reading_column(S, "root_moment_reaction"),
               trace::reading_column(S, "w_tip"),
               trace::reading_column(S, "rotation_tip"),
               trace::position_residual_column(0, arm.length, "constraint_residual", "-"),
               trace::velocity_residual_column(0, arm.length, "velocity_residual", "1/s")};
  for (const char* reaction : {"slider_force_reaction", "hub_torque_reaction"})
    if (S.find_reading(reaction) >= 0) m.columns.push_back(trace::reading_column(S, reaction));
  m.summary_peaks = {"rotation_tip"};
  m.field_quantities = {{"w", "m"}, {"rotation", "rad"}};  // Endo's φ: a section rotation
  m.field_length = arm.length;
  m.field_at = [mesh, basis](std::size_t quantity, double x) {
    const dae::Functional f = quantity == 0 ? arm::displacement_at(*mesh, x) : arm::rotation_at(*mesh, x);
    return basis->size() > 0 ? analysis::project(f, *basis) : f;
  };
  m.equilibrium_counts = {{"elements", N}};
  m.hub_coordinates = hub;
  m.hub_names = arm::hub_names(disc.dofs);
  m.fe_mesh = mesh_of_modes;
  if (!boundary_control) {
    m.notes = arm::describe_drives(disc.arm, false);
    m.system = std::move(disc.system);
    return m;
  }

  auto read = [&](const std::string& name) { return fe.read(S.reading(name).functional, lambda); };
  m.equilibrium_heading = "desired static state for f_d = " + formatted("%g", desired_force) +
                          " N, s_d = " + formatted("%g", desired_slider_position) + " m";
  m.closed_form_label = "closed form (3)";
  m.equilibrium = {{"theta_d", "rad", d.theta_d, read("theta")},
                   {"s_d", "m", d.s_d, read("s")},
                   {"root_shear_d", "N", d.root_shear_d, read("root_shear")},
                   {"root_moment_d", "N·m", d.root_moment_d, read("root_moment")},
                   {"w_tip_d", "m", d.w_tip_d, read("w_tip")},
                   {"rotation_tip_d", "rad", d.rotation_tip_d, read("rotation_tip")},
                   {"contact_force_d", "N", desired_force, read("contact_force")},
                   {"slider_force_d", "N", -lambda_d, fe.u[slider]},
                   {"hub_torque_d", "N·m", -lambda_d * arm.length, fe.u[motor]}};
  m.system = std::move(disc.system);
  return m;
}

}  // namespace flexarm::models::endo
