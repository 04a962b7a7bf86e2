#include "flexarm/models/morita2002/closed_forms.hpp"

namespace flexarm::models::morita2002 {

namespace {

/// The shear flexibility 1/κGA of a Timoshenko arm, 0 for Morita's Euler–Bernoulli one.
double shear_flexibility(const MoritaArm& arm) { return arm.shear_stiffness > 0.0 ? 1.0 / arm.shear_stiffness : 0.0; }

}  // namespace

double DesiredState::w(double r) const
{
  return (3 * arm.length * r * r - r * r * r) * contact_force_d / (6 * arm.bending_stiffness) +
         shear_flexibility(arm) * contact_force_d * r;
}
double DesiredState::slope(double r) const
{
  return (6 * arm.length * r - 3 * r * r) * contact_force_d / (6 * arm.bending_stiffness) +
         shear_flexibility(arm) * contact_force_d;
}
double DesiredState::phi(double r) const
{
  return arm.tip.contact_offset * r * contact_force_d / arm.torsional_stiffness;
}

DesiredState desired_state(const MoritaArm& arm, double f_d)
{
  const double L = arm.length, EI = arm.bending_stiffness, GJ = arm.torsional_stiffness;
  const double lz = arm.tip.contact_offset;
  DesiredState d;
  d.arm = arm;
  d.contact_force_d = f_d;
  const double h0 = GJ * L * L + 3 * EI * lz * lz;
  d.theta_d = h0 / (3 * EI * GJ) * f_d + shear_flexibility(arm) * f_d;  // + f_d L/κGA of shear at the tip, over L
  d.root_moment_d = L * f_d;                                            // EI w_d''(0) = EI · 6L f_d / (6EI)
  d.torsion_moment_d = lz * f_d;                                        // GJ φ_d'(0)
  d.w_tip_d = d.w(L);
  d.phi_tip_d = d.phi(L);
  return d;
}

}  // namespace flexarm::models::morita2002
