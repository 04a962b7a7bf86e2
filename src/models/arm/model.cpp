#include "flexarm/models/arm/model.hpp"

#include <limits>
#include <optional>
#include <memory>
#include <utility>

#include "flexarm/analysis/reduction.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/control/no_control.hpp"
#include "flexarm/error.hpp"
#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/models/arm/numerical_range.hpp"

namespace flexarm::models::arm {

namespace {

std::string describe_arm(const ArmDescription& a, const ArmDiscretizationOptions& o)
{
  std::string beam = a.beam.theory == BeamTheory::euler_bernoulli
                         ? "Euler-Bernoulli"
                         : std::string(o.timoshenko == TimoshenkoVariant::exact ? "exact-stiffness" : "linear") +
                               " Timoshenko";
  std::string text = "N = " + std::to_string(o.elements) + " " + beam + " elements";
  if (a.torsion.present)
    text += std::string(" with ") + (o.torsion == TorsionElement::linear ? "linear" : "quadratic") + " torsion";
  return text;
}

/// The keys behind each constant, for the range checks' messages: a constant given by its
/// factors, or by the section and material, is named by them.
ArmKeys key_names(const KeyLocations& keys)
{
  ArmKeys names;
  if (keys.has("arm.section")) {
    const std::vector<std::string> mass{"arm.section", "arm.density"}, shear{"arm.section", "arm.shear_modulus"};
    names.mass_per_length = names.rotary_inertia = names.torsional_inertia = mass;
    names.bending_stiffness = {"arm.section", "arm.youngs_modulus"};
    names.shear_stiffness = {"arm.section", "arm.shear_modulus", "arm.youngs_modulus"};
    names.torsional_stiffness = shear;
  } else {
    if (!keys.has("arm.bending_stiffness"))
      names.bending_stiffness = {"arm.youngs_modulus", "arm.second_moment_of_area"};
    if (!keys.has("arm.shear_stiffness"))
      names.shear_stiffness = {"arm.shear_coefficient", "arm.shear_modulus", "arm.area"};
  }
  return names;
}

void check_range(const ArmModel& spec)
{
  const ArmKeys names = key_names(spec.keys);
  check_numerical_range(spec.arm, names, spec.keys);
  check_damping_range(spec.arm, spec.discretization.damping, spec.modal_ratio, names, spec.keys);
  if (spec.control == Control::pds) check_pd_range(spec.arm, spec.pds_gains.kp, spec.pds_gains.kd, names, spec.keys);
}

/// The FE arm (its system projected on the modal basis where spec.modes > 0), the mesh it
/// came from, and that mesh for analysis::FeMesh.
struct Assembled {
  ArmDiscretization disc;
  std::shared_ptr<ArmMesh> mesh = std::make_shared<ArmMesh>();
  std::shared_ptr<const analysis::FeMesh> fe_mesh;
};

Assembled assemble(const ArmModel& spec)
{
  Assembled a;
  a.disc = assemble_arm(spec.arm, spec.discretization);
  a.mesh->full.arm = a.disc.arm;
  a.mesh->full.dofs = a.disc.dofs;
  a.mesh->full.options = a.disc.options;
  a.fe_mesh = fe_mesh(a.disc);
  if (spec.modes > 0) {  // q = V η: the hubs, the contact force's static shape, the modes
    ModalArm reduced = modal_arm(a.disc.system, hub_coordinates(a.disc.dofs), spec.modes, spec.modal_ratio);
    a.fe_mesh = fe_mesh(a.disc, &reduced);
    a.disc.system = std::move(reduced.system);
    a.mesh->basis = std::move(reduced.basis);
  }
  return a;
}

/// K q = B u + Gᵀλ on the contact row alone, each locked hub held at 0 by its own actuator:
/// the same state as with the hub's constraint row, whose multiplier is that actuator's input.
analysis::StaticSolution statics(const dae::MechanicalSystem& S, const ArmDescription& a, const ArmDofMap& dofs,
                                 double lambda_d, std::vector<Eigen::Index> free,
                                 std::vector<analysis::HeldCoordinate> held)
{
  dae::MechanicalSystem contact = S;
  contact.G = S.G.topRows(1);
  contact.motions.clear();
  if (a.slider.present && a.slider.drive.drive == Drive::locked) {
    free.push_back(S.actuator("slider_force"));
    held.push_back({dofs.s(), 0.0});
  }
  if (a.motor.present && a.motor.drive.drive == Drive::locked) {
    free.push_back(S.actuator("hub_torque"));
    held.push_back({dofs.theta(), 0.0});
  }
  return analysis::static_solve(contact, Eigen::VectorXd::Constant(1, lambda_d), free, held);
}

/// The law aiming at desired force f with `given` targets, the FE statics for f supplying
/// those it lacks (solved only then, or where `fe` asks for them).
std::unique_ptr<control::Controller> law_for(const ArmModel& spec, const ArmDofMap& dofs,
                                             const dae::MechanicalSystem& S, double f, const ControllerTargets& given,
                                             analysis::StaticSolution* fe)
{
  const ArmDescription& arm = spec.arm;
  const double lambda_d = -f;
  const bool pds = spec.control == Control::pds;
  const Eigen::Index motor = S.actuator("hub_torque");
  std::optional<analysis::StaticSolution> solved;
  const auto statics_for_f = [&]() -> const analysis::StaticSolution& {
    if (!solved) {
      solved = pds ? naming_keys(spec.keys, {"contact.desired_force"},
                                 [&] { return statics(S, arm, dofs, lambda_d, {motor}, {}); })
                   : naming_keys(spec.keys, {"contact.desired_force", "contact.desired_slider_position"}, [&] {
                       return statics(S, arm, dofs, lambda_d, {S.actuator("slider_force"), motor},
                                      {{dofs.s(), spec.desired_slider_position}});
                     });
    }
    return *solved;
  };
  if (fe) *fe = statics_for_f();
  const double theta_d = given.theta_d ? *given.theta_d : statics_for_f().q[dofs.theta()];
  if (pds) {
    // The law's M_root is the load torque τ − Jθ̈ = −σ · root_moment_reaction; at rest τ_d.
    const double root_moment_d = given.root_moment_d ? *given.root_moment_d : statics_for_f().u[motor];
    return std::make_unique<morita2002::PdsController>(spec.pds_gains, theta_d, root_moment_d,
                                                       morita2002::root_moment_reading_for(spec.sensor), -arm.sign());
  }
  endo::BoundaryGains tilde = spec.boundary_gains;  // k̃_i = M k_i, J k_i
  for (int i = 0; i < 4; ++i) tilde[std::size_t(i)] *= arm.slider.inertia;
  for (int i = 4; i < 8; ++i) tilde[std::size_t(i)] *= arm.motor.inertia;
  endo::BoundaryTarget target;
  target.lambda_d = lambda_d;
  target.s_d = spec.desired_slider_position;
  target.theta_d = theta_d;
  target.length = arm.beam.length;
  target.shear_scale = given.shear_scale;
  target.moment_scale = given.moment_scale;
  return std::make_unique<endo::BoundaryController>(tilde, target, spec.sensor);
}

/// The law's constant part: its commands at zero readings.
Eigen::VectorXd law_constant(const control::Controller& law)
{
  Eigen::VectorXd u(Eigen::Index(law.actuators().size()));
  law.command(0.0, Eigen::VectorXd::Zero(Eigen::Index(law.readings().size())), Eigen::VectorXd::Zero(law.n_states()),
              u);
  return u;
}

/// The desired statics of the controlled actuators and the law bound to them (targets from the
/// FE statics unless spec.targets gives them), and how its constant part moves with the desired
/// force (the law rebuilt for another force; targets and statics are linear in it); without a
/// law, the arm at rest and no target.
void bind_controller(const ArmModel& spec, const ArmDofMap& dofs, BuiltModel& m)
{
  const dae::MechanicalSystem& S = m.system;
  m.q_static = Eigen::VectorXd::Zero(S.n_dofs());
  m.u_static = Eigen::VectorXd::Zero(S.n_actuators());
  m.desired_force = std::numeric_limits<double>::quiet_NaN();
  if (spec.control == Control::none) {
    m.controller = std::make_unique<control::NoControl>();
    return;
  }
  analysis::StaticSolution fe;
  const double f = spec.desired_force, step = std::max(1.0, std::abs(f));
  m.controller = law_for(spec, dofs, S, f, spec.targets, &fe);
  // A preset's closed forms give the targets at f + step; an arm of its own solves its statics again.
  const auto moved =
      law_for(spec, dofs, S, f + step, spec.targets_at ? spec.targets_at(f + step) : spec.targets, nullptr);
  m.command_by_desired_force = (law_constant(*moved) - law_constant(*m.controller)) / step;
  m.gains_proven = spec.control == Control::pds ? morita2002::satisfies_lyapunov_conditions(spec.pds_gains)
                                                : endo::satisfies_condition_16(spec.boundary_gains);
  m.q_static = std::move(fe.q);
  m.u_static = std::move(fe.u);
  m.desired_force = f;
}

/// docs/trace.md: the columns of the arm's readings and actuators, in this order.
std::vector<trace::Column> columns(const dae::MechanicalSystem& S, double length)
{
  std::vector<trace::Column> c;
  auto add = [&](const char* reading) {
    if (S.find_reading(reading) >= 0) c.push_back(trace::reading_column(S, reading));
  };
  add("s");
  add("s_dot");
  add("theta");
  add("theta_dot");
  for (const auto& [actuator, column] : {std::pair{"slider_force", "F_s"}, std::pair{"hub_torque", "tau_m"}})
    if (S.find_actuator(actuator) >= 0) c.push_back(trace::command_column(S, actuator, column));
  for (const auto& [actuator, column] :
       {std::pair{"slider_force", "F_s_disturbance"}, std::pair{"hub_torque", "tau_m_disturbance"}})
    if (S.find_actuator(actuator) >= 0) c.push_back(trace::disturbance_column(S, actuator, column));
  add("contact_force");
  c.push_back(trace::filtered_column("contact_force_filtered", "N"));
  for (const char* reading :
       {"root_shear", "root_shear_rate", "root_moment", "root_moment_rate", "root_moment_gauge", "root_shear_reaction",
        "root_moment_reaction", "torsion_moment", "w_tip", "rotation_tip", "phi_tip"})
    add(reading);
  c.push_back(trace::position_residual_column(0, length, "constraint_residual", "-"));
  c.push_back(trace::velocity_residual_column(0, length, "velocity_residual", "1/s"));
  add("slider_force_reaction");
  add("hub_torque_reaction");
  return c;
}

}  // namespace

dae::Functional ArmMesh::on_system(const dae::Functional& f) const
{
  return basis.size() > 0 ? analysis::project(f, basis) : f;
}

BuiltArm build_arm(const ArmModel& spec)
{
  check_range(spec);
  Assembled assembled = assemble(spec);
  ArmDiscretization& disc = assembled.disc;
  const ArmDescription& arm = spec.arm;

  BuiltModel m;
  m.continuum = continuum_of(disc, spec.modal_ratio);
  m.name = "arm";
  m.discretization = describe_discretization(describe_arm(arm, spec.discretization), disc.system.n_dofs(), spec.modes,
                                             spec.modal_ratio);
  m.discretization_brief = "N = " + std::to_string(spec.discretization.elements);
  m.system = std::move(disc.system);
  bind_controller(spec, disc.dofs, m);
  m.notes = describe_drives(arm, spec.control != Control::none);
  if (spec.control != Control::none) m.notes += "; " + describe_sensor(spec.control, spec.sensor);
  m.instrument = {"contact_force", spec.force_filter_bandwidth};
  m.columns = columns(m.system, arm.beam.length);
  m.summary_peaks = {"rotation_tip"};
  if (arm.torsion.present) m.summary_peaks.push_back("phi_tip");
  std::vector<ArmField> fields{{{"w", "m"}, displacement_at}, {{"rotation", "rad"}, rotation_at}};
  if (arm.torsion.present) fields.push_back({{"torsion", "rad"}, twist_at});
  set_field_output(m, assembled.mesh, fields);
  m.equilibrium_counts = {{"elements", spec.discretization.elements}};
  m.hub_coordinates = hub_coordinates(disc.dofs);
  m.hub_names = hub_names(disc.dofs);
  m.fe_mesh = std::move(assembled.fe_mesh);
  return {std::move(m), std::move(assembled.mesh)};
}

BuiltModel ArmModel::build() const { return build_arm(*this).model; }

std::string describe_sensor(Control control, LoadSensor sensor)
{
  if (control == Control::pds) return std::string("root moment from ") + name(sensor);
  if (control == Control::boundary) return std::string("hub loads cancelled with ") + name(sensor);
  return {};
}

void set_field_output(BuiltModel& model, std::shared_ptr<const ArmMesh> mesh, const std::vector<ArmField>& fields)
{
  model.field_quantities.clear();
  std::vector<dae::Functional (*)(const ArmDiscretization&, double)> at;
  for (const ArmField& f : fields) {
    model.field_quantities.push_back(f.quantity);
    at.push_back(f.at);
  }
  model.field_length = mesh->full.arm.beam.length;
  model.field_at = [mesh = std::move(mesh), at = std::move(at)](std::size_t quantity, double x) {
    return mesh->on_system(at[quantity](mesh->full, x));
  };
}

}  // namespace flexarm::models::arm
