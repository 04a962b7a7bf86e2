#include "flexarm/models/endo/discretization.hpp"

#include "flexarm/error.hpp"

namespace flexarm::models::endo {

arm::ArmDescription describe(const EndoArm& a, const HubDrive& slider, const HubDrive& motor)
{
  arm::ArmDescription d;
  d.slider = {true, a.slider_mass, slider};
  d.motor = {true, a.motor_inertia, motor};
  d.beam.theory = arm::BeamTheory::timoshenko;
  d.beam.length = a.length;
  d.beam.mass_per_length = a.mass_per_length;
  d.beam.bending_stiffness = a.bending_stiffness();
  d.beam.shear_stiffness = a.shear_stiffness();
  d.beam.rotary_inertia_per_length = a.rotary_inertia_per_length;
  d.tip.mass = a.tip_mass;
  d.deflection = arm::Deflection::along_rotation;
  return d;
}

arm::ArmDiscretization assemble_endo(const EndoArm& arm, const EndoDiscretizationOptions& options)
{
  if (options.elements < 1) throw ConfigError("assemble_endo: need at least 1 element");
  if (!(options.damping.alpha >= 0.0 && options.damping.beta >= 0.0))
    throw ConfigError("assemble_endo: Rayleigh damping coefficients must be >= 0");
  arm::ArmDiscretizationOptions o;
  o.elements = options.elements;
  o.timoshenko = options.element;
  o.damping = options.damping;
  return arm::assemble_arm(describe(arm, options.slider, options.motor), o);
}

}  // namespace flexarm::models::endo
