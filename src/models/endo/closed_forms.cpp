#include "flexarm/models/endo/closed_forms.hpp"

namespace flexarm::models::endo {

double DesiredState::w(double x) const
{
  const double l = arm.length, EI = arm.bending_stiffness(), K = arm.shear_stiffness();
  return lambda_d * x * (1 / K + l * x / (2 * EI) - x * x / (6 * EI));
}

double DesiredState::phi(double x) const { return lambda_d * x * (arm.length - x / 2) / arm.bending_stiffness(); }

DesiredState desired_state(const EndoArm& arm, double lambda_d, double s_d)
{
  DesiredState d;
  d.arm = arm;
  d.lambda_d = lambda_d;
  d.s_d = s_d;
  const double l = arm.length, EI = arm.bending_stiffness(), K = arm.shear_stiffness();
  d.theta_d = (-lambda_d * l * (1 / K + l * l / (3 * EI)) - s_d) / l;
  d.root_shear_d = lambda_d;
  d.root_moment_d = lambda_d * l;
  d.w_tip_d = d.w(l);
  d.rotation_tip_d = d.phi(l);
  return d;
}

}  // namespace flexarm::models::endo
