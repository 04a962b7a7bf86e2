#include "flexarm/models/endo/model.hpp"


#include "flexarm/analysis/statics.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/endo/closed_forms.hpp"

namespace flexarm::models::endo {

namespace {

/// The controller's view of the arm: its own E and G (eq. (3) with them gives its θ_d).
EndoArm believed_arm(const Endo& spec)
{
  EndoArm believed = spec.arm;
  if (spec.controller_constants.youngs_modulus > 0.0)
    believed.youngs_modulus = spec.controller_constants.youngs_modulus;
  if (spec.controller_constants.shear_modulus > 0.0) believed.shear_modulus = spec.controller_constants.shear_modulus;
  return believed;
}

}  // namespace

arm::ArmModel to_arm(const Endo& spec)
{
  arm::ArmModel a;
  a.keys = spec.keys;
  a.arm = arm_description(spec.arm, spec.discretization.slider, spec.discretization.motor);
  a.discretization = arm_options(spec.discretization);
  a.modes = spec.discretization.modes;
  a.modal_ratio = spec.discretization.modal_ratio;
  a.control = spec.boundary_control ? arm::Control::boundary : arm::Control::none;
  a.boundary_gains = spec.gains;
  a.sensor = spec.cancellation;
  a.desired_force = spec.desired_force;
  a.desired_slider_position = spec.desired_slider_position;
  a.force_filter_bandwidth = spec.force_filter_bandwidth;
  const EndoArm believed = believed_arm(spec);
  const double shear_scale = believed.shear_stiffness() / spec.arm.shear_stiffness(),
               moment_scale = believed.bending_stiffness() / spec.arm.bending_stiffness(),
               s_d = spec.desired_slider_position;
  a.targets_at = [believed, shear_scale, moment_scale, s_d](double f) {
    arm::ControllerTargets t;
    t.theta_d = desired_state(believed, -f, s_d).theta_d;
    t.shear_scale = shear_scale;
    t.moment_scale = moment_scale;
    return t;
  };
  a.targets = a.targets_at(spec.desired_force);
  return a;
}

BuiltModel Endo::build() const
{
  arm::BuiltArm built = arm::build_arm(to_arm(*this));
  BuiltModel& m = built.model;
  const dae::MechanicalSystem& S = m.system;
  m.name = "endo";
  if (!boundary_control) return std::move(m);

  m.notes = arm::describe_sensor(arm::Control::boundary, cancellation);
  const EndoArm believed = believed_arm(*this);
  if (believed.youngs_modulus != arm.youngs_modulus || believed.shear_modulus != arm.shear_modulus)
    m.notes += "; controller E = " + formatted("%g", believed.youngs_modulus) +
               " Pa, G = " + formatted("%g", believed.shear_modulus) + " Pa";

  const double lambda_d = -desired_force;
  const DesiredState d = desired_state(arm, lambda_d, desired_slider_position);
  const analysis::StaticSolution fe{m.q_static, m.u_static};
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(1, lambda_d);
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
                   {"slider_force_d", "N", -lambda_d, fe.u[S.actuator("slider_force")]},
                   {"hub_torque_d", "N·m", -lambda_d * arm.length, fe.u[S.actuator("hub_torque")]}};
  return std::move(m);
}

}  // namespace flexarm::models::endo
