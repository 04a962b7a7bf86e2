#include "flexarm/models/morita2002/model.hpp"

#include <algorithm>

#include "flexarm/analysis/statics.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/morita2002/closed_forms.hpp"
#include "flexarm/models/morita2002/lyapunov.hpp"

namespace flexarm::models::morita2002 {

namespace {

/// The column `name` of the arm builder's layout (a bug if it has none).
std::vector<trace::Column>::iterator column(std::vector<trace::Column>& columns, const std::string& name)
{
  const auto c =
      std::find_if(columns.begin(), columns.end(), [&](const trace::Column& each) { return each.name == name; });
  if (c == columns.end()) throw Error("morita2002: the arm builder gives no column " + name);
  return c;
}

}  // namespace

arm::ArmModel to_arm(const Morita2002& spec)
{
  arm::ArmModel a;
  a.keys = spec.keys;
  a.arm = arm_description(spec.arm, spec.discretization.beam);
  a.discretization = arm_options(spec.discretization, spec.sensors);
  a.modes = spec.discretization.modes;
  a.modal_ratio = spec.discretization.modal_ratio;
  a.control = arm::Control::pds;
  a.pds_gains = spec.gains;
  a.sensor = spec.root_moment;
  a.desired_force = spec.desired_force;
  a.force_filter_bandwidth = spec.force_filter_bandwidth;
  const MoritaArm arm = spec.arm;
  a.targets_at = [arm](double f) {
    const DesiredState d = desired_state(arm, f);
    arm::ControllerTargets t;
    t.theta_d = d.theta_d;
    t.root_moment_d = d.root_moment_d;
    return t;
  };
  a.targets = a.targets_at(spec.desired_force);
  return a;
}

BuiltModel Morita2002::build() const
{
  arm::BuiltArm built = arm::build_arm(to_arm(*this));
  BuiltModel& m = built.model;
  const dae::MechanicalSystem& S = m.system;
  const Eigen::Index theta = built.mesh->full.dofs.theta();
  const int N = discretization.elements;
  m.name = "morita2002";
  std::string elements = "N = " + std::to_string(N) + " elements";
  if (discretization.beam == BeamTheory::timoshenko)
    elements += std::string(" (Timoshenko bending, ") +
                (discretization.timoshenko == TimoshenkoVariant::exact ? "exact-stiffness" : "linear") + " elements)";
  m.discretization = describe_discretization(elements, S.n_dofs(), discretization.modes, discretization.modal_ratio);
  m.notes = arm::describe_sensor(arm::Control::pds, root_moment);

  // docs/trace.md: the arm's columns, the motor's torque named tau, root_moment the law's
  // sensor, no rotation_tip, and the Lyapunov function (19) last.
  std::vector<trace::Column>& c = m.columns;
  column(c, "tau_m")->name = "tau";
  column(c, "tau_m_disturbance")->name = "tau_disturbance";
  c.erase(column(c, "rotation_tip"));
  c.insert(column(c, "root_moment_gauge"),
           trace::reading_column(S, root_moment_reading_for(root_moment), "root_moment"));
  c.push_back(lyapunov_column(S, m.q_static, theta, arm.motor_inertia, {1.0, 1.0 + gains.ks, gains.kp}));
  m.summary_peaks = {"phi_tip"};
  // dV/dt = −K_d θ̇² + θ̇ d exactly with the consistent reaction (docs/theory.md §4), for gains
  // that meet the proof's conditions; with the strain gauge only as N → ∞, so there the guard
  // is left off.
  if (root_moment == LoadSensor::consistent_reaction && m.gains_proven) m.non_increasing = "lyapunov";

  const DesiredState d = desired_state(arm, desired_force);
  const analysis::StaticSolution fe{m.q_static, m.u_static};
  const Eigen::VectorXd lambda_d = Eigen::VectorXd::Constant(1, -desired_force);
  auto read = [&](const dae::Functional& f) { return fe.read(f, lambda_d); };
  auto reading = [&](const char* name) { return read(S.reading(name).functional); };
  const dae::Functional root_moment_fe = built.mesh->on_system(arm::bending_moment_at(built.mesh->full, 0.0));
  m.equilibrium_heading = "desired static state for f_d = " + formatted("%g", desired_force) + " N";
  m.closed_form_label = "closed form (16)-(18)";
  m.equilibrium = {{"theta_d", "rad", d.theta_d, reading("theta")},
                   {"root_moment_d", "N·m", d.root_moment_d, read(root_moment_fe)},
                   {"torsion_moment_d", "N·m", d.torsion_moment_d, reading("torsion_moment")},
                   {"w_tip_d", "m", d.w_tip_d, reading("w_tip")},
                   {"phi_tip_d", "rad", d.phi_tip_d, reading("phi_tip")},
                   {"contact_force_d", "N", d.contact_force_d, reading("contact_force")},
                   {"hub_torque_d", "N·m", d.root_moment_d, fe.u[S.actuator("hub_torque")]}};

  arm::set_field_output(m, built.mesh, {{{"w", "m"}, arm::displacement_at}, {{"torsion", "rad"}, arm::twist_at}});
  return std::move(m);
}

}  // namespace flexarm::models::morita2002
