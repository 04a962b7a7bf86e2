#include "flexarm/models/arm/model.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/models/arm/numerical_range.hpp"
#include "flexarm/analysis/reduction.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/control/no_control.hpp"
#include "flexarm/error.hpp"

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

}  // namespace

BuiltModel ArmModel::build() const
{
  ArmKeys names;  // a constant given by its factors, or by the section and material, names them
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
  check_numerical_range(arm, names, keys);
  check_damping_range(arm, discretization.damping, modal_ratio, names, keys);
  if (control == Control::pds) check_pd_range(arm, pds_gains.kp, pds_gains.kd, names, keys);
  ArmDiscretization disc = assemble_arm(arm, discretization);
  const ArmDofMap dofs = disc.dofs;
  // The field output's functionals on the full mesh, carried through the modal basis if any.
  auto mesh = std::make_shared<ArmDiscretization>();
  mesh->arm = disc.arm;
  mesh->dofs = disc.dofs;
  mesh->timoshenko = disc.timoshenko;
  auto basis = std::make_shared<Eigen::MatrixXd>();
  std::shared_ptr<const analysis::FeMesh> mesh_of_modes = fe_mesh(disc);
  if (modes > 0) {
    ModalArm reduced = modal_arm(disc.system, hub_coordinates(dofs), modes, modal_ratio);
    mesh_of_modes = fe_mesh(disc, &reduced);
    disc.system = std::move(reduced.system);
    *basis = std::move(reduced.basis);
  }
  const dae::MechanicalSystem& S = disc.system;
  const double lambda_d = -desired_force, sigma = arm.sign();

  BuiltModel m;
  m.continuum = continuum_of(disc, modal_ratio);
  m.name = "arm";
  m.discretization = describe_discretization(describe_arm(arm, discretization), S.n_dofs(), modes, modal_ratio);
  m.discretization_brief = "N = " + std::to_string(discretization.elements);
  m.notes = describe_drives(arm, control != Control::none);
  m.instrument = {"contact_force", force_filter_bandwidth};
  m.q_static = Eigen::VectorXd::Zero(S.n_dofs());
  m.u_static = Eigen::VectorXd::Zero(S.n_actuators());
  m.desired_force = std::numeric_limits<double>::quiet_NaN();
  if (control == Control::pds) {
    const Eigen::Index hub = S.actuator("hub_torque");
    const analysis::StaticSolution fe =
        naming_keys(keys, {"contact.desired_force"}, [&] { return statics(S, arm, dofs, lambda_d, {hub}, {}); });
    const char* reading = moment_sensor == MomentSensor::strain_gauge ? "root_moment_gauge" : "root_moment_reaction";
    // The law's M_root is the load torque τ − Jθ̈ = −σ · root_moment_reaction; at rest τ_d.
    m.controller =
        std::make_unique<morita2002::PdsController>(pds_gains, fe.q[dofs.theta()], fe.u[hub], reading, -sigma);
    m.gains_proven = morita2002::satisfies_lyapunov_conditions(pds_gains);
    m.q_static = fe.q;
    m.u_static = fe.u;
    m.desired_force = desired_force;
    m.notes += std::string("; root moment from ") +
               (moment_sensor == MomentSensor::strain_gauge ? "strain_gauge" : "consistent_reaction");
  } else if (control == Control::boundary) {
    const Eigen::Index slider = S.actuator("slider_force"), motor = S.actuator("hub_torque");
    const analysis::StaticSolution fe =
        naming_keys(keys, {"contact.desired_force", "contact.desired_slider_position"}, [&] {
          return statics(S, arm, dofs, lambda_d, {slider, motor}, {{dofs.s(), desired_slider_position}});
        });
    endo::BoundaryGains tilde = boundary_gains;
    for (int i = 0; i < 4; ++i) tilde[std::size_t(i)] *= arm.slider.inertia;
    for (int i = 4; i < 8; ++i) tilde[std::size_t(i)] *= arm.motor.inertia;
    endo::BoundaryTarget target;
    target.lambda_d = lambda_d;
    target.s_d = desired_slider_position;
    target.theta_d = fe.q[dofs.theta()];
    target.length = arm.beam.length;
    m.controller = std::make_unique<endo::BoundaryController>(tilde, target, cancellation);
    m.gains_proven = endo::satisfies_condition_16(boundary_gains);
    m.q_static = fe.q;
    m.u_static = fe.u;
    m.desired_force = desired_force;
    m.notes += std::string("; hub loads cancelled with ") +
               (cancellation == endo::Cancellation::consistent_reaction ? "consistent_reaction" : "strain_gauge");
  } else {
    m.controller = std::make_unique<control::NoControl>();
  }

  // docs/trace.md: the columns of this arm's readings and actuators, in this order.
  auto has = [&](const char* reading) { return S.find_reading(reading) >= 0; };
  auto add = [&](const char* reading) {
    if (has(reading)) m.columns.push_back(trace::reading_column(S, reading));
  };
  add("s");
  add("s_dot");
  add("theta");
  add("theta_dot");
  for (const auto& [actuator, column] : {std::pair{"slider_force", "F_s"}, std::pair{"hub_torque", "tau_m"}})
    if (S.find_actuator(actuator) >= 0) m.columns.push_back(trace::command_column(S, actuator, column));
  for (const auto& [actuator, column] :
       {std::pair{"slider_force", "F_s_disturbance"}, std::pair{"hub_torque", "tau_m_disturbance"}})
    if (S.find_actuator(actuator) >= 0) m.columns.push_back(trace::disturbance_column(S, actuator, column));
  add("contact_force");
  m.columns.push_back(trace::filtered_column("contact_force_filtered", "N"));
  for (const char* reading :
       {"root_shear", "root_shear_rate", "root_moment", "root_moment_rate", "root_moment_gauge", "root_shear_reaction",
        "root_moment_reaction", "torsion_moment", "w_tip", "rotation_tip", "phi_tip"})
    add(reading);
  m.columns.push_back(trace::position_residual_column(0, arm.beam.length, "constraint_residual", "-"));
  m.columns.push_back(trace::velocity_residual_column(0, arm.beam.length, "velocity_residual", "1/s"));
  add("slider_force_reaction");
  add("hub_torque_reaction");
  m.summary_peaks = {"rotation_tip"};
  if (arm.torsion.present) m.summary_peaks.push_back("phi_tip");

  m.field_quantities = {{"w", "m"}, {"rotation", "rad"}};
  if (arm.torsion.present) m.field_quantities.push_back({"torsion", "rad"});
  m.field_length = arm.beam.length;
  m.field_at = [mesh, basis](std::size_t quantity, double x) {
    const dae::Functional f = quantity == 0   ? displacement_at(*mesh, x)
                              : quantity == 1 ? rotation_at(*mesh, x)
                                              : twist_at(*mesh, x);
    return basis->size() > 0 ? analysis::project(f, *basis) : f;
  };
  m.equilibrium_counts = {{"elements", discretization.elements}};
  m.hub_coordinates = hub_coordinates(dofs);
  m.hub_names = hub_names(dofs);
  m.fe_mesh = mesh_of_modes;
  m.system = std::move(disc.system);
  return m;
}

}  // namespace flexarm::models::arm
