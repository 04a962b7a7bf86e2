#include "flexarm/models/morita2002/model.hpp"

#include <algorithm>
#include <memory>

#include "flexarm/models/arm/continuum.hpp"
#include "flexarm/models/arm/numerical_range.hpp"
#include "flexarm/analysis/reduction.hpp"
#include "flexarm/analysis/statics.hpp"
#include "flexarm/models/morita2002/closed_forms.hpp"
#include "flexarm/models/morita2002/lyapunov.hpp"

namespace flexarm::models::morita2002 {

BuiltModel Morita2002::build() const
{
  {
    const arm::ArmDescription a = describe(arm, discretization.beam);
    arm::check_numerical_range(a, {}, keys);
    arm::check_damping_range(a, discretization.damping, discretization.modal_ratio, {}, keys);
    arm::check_pd_range(a, gains.kp, gains.kd, {}, keys);
  }
  const DesiredState d = desired_state(arm, desired_force);
  arm::ArmDiscretization disc = assemble_morita(arm, discretization, sensors);
  const Eigen::Index theta = disc.dofs.theta();
  dae::Functional root_moment_fe = arm::bending_moment_at(disc, 0.0);  // the closed form's EI w_d''(0)
  // The field output's functionals on the full mesh, carried through the modal basis if any.
  auto mesh = std::make_shared<arm::ArmDiscretization>();
  mesh->arm = disc.arm;
  mesh->dofs = disc.dofs;
  mesh->timoshenko = disc.timoshenko;
  auto basis = std::make_shared<Eigen::MatrixXd>();
  std::shared_ptr<const analysis::FeMesh> mesh_of_modes = arm::fe_mesh(disc);
  if (discretization.modes > 0) {  // q = V η: θ, the contact force's static shape, the modes
    ModalArm reduced = modal_arm(disc.system, {theta}, discretization.modes, discretization.modal_ratio);
    mesh_of_modes = arm::fe_mesh(disc, &reduced);
    disc.system = std::move(reduced.system);
    root_moment_fe = analysis::project(root_moment_fe, reduced.basis);
    *basis = std::move(reduced.basis);
  }
  const dae::MechanicalSystem& S = disc.system;
  const Eigen::Index hub = S.actuator("hub_torque");
  const Eigen::VectorXd lambda_d = Eigen::VectorXd::Constant(1, -desired_force);
  const analysis::StaticSolution fe =
      arm::naming_keys(keys, {"contact.desired_force"}, [&] { return analysis::static_solve(S, lambda_d, {hub}); });

  BuiltModel m;
  m.continuum = arm::continuum_of(disc, discretization.modal_ratio);
  m.name = "morita2002";
  const int N = discretization.elements;
  std::string elements = "N = " + std::to_string(N) + " elements";
  if (discretization.beam == BeamTheory::timoshenko)
    elements += std::string(" (Timoshenko bending, ") +
                (discretization.timoshenko == TimoshenkoVariant::exact ? "exact-stiffness" : "linear") + " elements)";
  m.discretization = describe_discretization(elements, S.n_dofs(), discretization.modes, discretization.modal_ratio);
  m.discretization_brief = "N = " + std::to_string(N);
  m.notes = std::string("root moment from ") +
            (root_moment == RootMomentSensor::strain_gauge ? "strain_gauge" : "consistent_reaction");
  m.controller = std::make_unique<PdsController>(gains, d.theta_d, d.root_moment_d, reading_name(root_moment));
  m.instrument = {"contact_force", force_filter_bandwidth};
  m.q_static = fe.q;
  m.u_static = fe.u;
  m.desired_force = desired_force;

  // docs/trace.md, in this order.
  m.columns = {trace::reading_column(S, "theta"),
               trace::reading_column(S, "theta_dot"),
               trace::command_column(S, "hub_torque", "tau"),
               trace::disturbance_column(S, "hub_torque", "tau_disturbance"),
               trace::reading_column(S, "contact_force"),
               trace::filtered_column("contact_force_filtered", "N"),
               trace::reading_column(S, reading_name(root_moment), "root_moment"),
               trace::reading_column(S, "root_moment_gauge"),
               trace::reading_column(S, "root_moment_reaction"),
               trace::reading_column(S, "torsion_moment"),
               trace::reading_column(S, "w_tip"),
               trace::reading_column(S, "phi_tip"),
               trace::position_residual_column(0, arm.length, "constraint_residual", "-"),
               trace::velocity_residual_column(0, arm.length, "velocity_residual", "1/s"),
               lyapunov_column(S, fe.q, theta, arm.motor_inertia, {1.0, 1.0 + gains.ks, gains.kp})};
  m.summary_peaks = {"phi_tip"};
  // dV/dt = −K_d θ̇² + θ̇ d exactly with the consistent reaction (docs/theory.md §4), for gains
  // that meet the proof's conditions; with the strain gauge only as N → ∞, so there the guard
  // is left off.
  m.gains_proven = satisfies_lyapunov_conditions(gains);
  if (root_moment == RootMomentSensor::consistent_reaction && m.gains_proven) m.non_increasing = "lyapunov";

  auto read = [&](const dae::Functional& f) { return fe.read(f, lambda_d); };
  m.equilibrium_heading = "desired static state for f_d = " + formatted("%g", desired_force) + " N";
  m.closed_form_label = "closed form (16)-(18)";
  m.equilibrium = {{"theta_d", "rad", d.theta_d, read(S.reading("theta").functional)},
                   {"root_moment_d", "N·m", d.root_moment_d, read(root_moment_fe)},
                   {"torsion_moment_d", "N·m", d.torsion_moment_d, read(S.reading("torsion_moment").functional)},
                   {"w_tip_d", "m", d.w_tip_d, read(S.reading("w_tip").functional)},
                   {"phi_tip_d", "rad", d.phi_tip_d, read(S.reading("phi_tip").functional)},
                   {"contact_force_d", "N", d.contact_force_d, read(S.reading("contact_force").functional)},
                   {"hub_torque_d", "N·m", d.root_moment_d, fe.u[hub]}};
  m.equilibrium_counts = {{"elements", N}};
  m.field_quantities = {{"w", "m"}, {"torsion", "rad"}};
  m.field_length = arm.length;
  m.field_at = [mesh, basis](std::size_t quantity, double r) {
    const dae::Functional f = quantity == 0 ? arm::displacement_at(*mesh, r) : arm::twist_at(*mesh, r);
    return basis->size() > 0 ? analysis::project(f, *basis) : f;
  };
  m.hub_coordinates = {theta};
  m.hub_names = arm::hub_names(disc.dofs);
  m.fe_mesh = mesh_of_modes;
  m.system = std::move(disc.system);
  return m;
}

}  // namespace flexarm::models::morita2002
