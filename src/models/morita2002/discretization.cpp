#include "flexarm/models/morita2002/discretization.hpp"

namespace flexarm::models::morita2002 {

arm::ArmDescription arm_description(const MoritaArm& a, BeamTheory beam)
{
  arm::ArmDescription d;
  d.motor.present = true;
  d.motor.inertia = a.motor_inertia;
  d.beam.theory = beam;
  d.beam.length = a.length;
  d.beam.mass_per_length = a.mass_per_length;
  d.beam.bending_stiffness = a.bending_stiffness;
  if (beam == BeamTheory::timoshenko) {
    d.beam.shear_stiffness = a.shear_stiffness;
    d.beam.rotary_inertia_per_length = a.rotary_inertia_per_length;
  }
  d.torsion = {true, a.torsional_stiffness, a.torsional_inertia_per_length};
  d.tip = a.tip;
  d.deflection = arm::Deflection::against_rotation;
  return d;
}

arm::ArmDiscretizationOptions arm_options(const MoritaDiscretizationOptions& options, const MoritaSensors& sensors)
{
  arm::ArmDiscretizationOptions o;
  o.elements = options.elements;
  o.timoshenko = options.timoshenko;
  o.torsion = options.torsion;
  o.damping = options.damping;
  o.gauge_position = sensors.gauge_position;
  o.root_strain_readings = false;
  return o;
}

arm::ArmDiscretization assemble_morita(const MoritaArm& arm, const MoritaDiscretizationOptions& options,
                                       const MoritaSensors& sensors)
{
  return arm::assemble_arm(arm_description(arm, options.beam), arm_options(options, sensors));
}

}  // namespace flexarm::models::morita2002
