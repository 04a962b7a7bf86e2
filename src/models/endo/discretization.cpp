#include "flexarm/models/endo/discretization.hpp"

namespace flexarm::models::endo {

arm::ArmDescription arm_description(const EndoArm& a, const HubDrive& slider, const HubDrive& motor)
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

arm::ArmDiscretizationOptions arm_options(const EndoDiscretizationOptions& options)
{
  arm::ArmDiscretizationOptions o;
  o.elements = options.elements;
  o.timoshenko = options.element;
  o.damping = options.damping;
  return o;
}

arm::ArmDiscretization assemble_endo(const EndoArm& arm, const EndoDiscretizationOptions& options)
{
  return arm::assemble_arm(arm_description(arm, options.slider, options.motor), arm_options(options));
}

}  // namespace flexarm::models::endo
