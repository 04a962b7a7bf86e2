#include "flexarm/models/morita2002/discretization.hpp"

#include "flexarm/error.hpp"

namespace flexarm::models::morita2002 {

arm::ArmDescription describe(const MoritaArm& a, BeamTheory beam)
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

arm::ArmDiscretization assemble_morita(const MoritaArm& arm, const MoritaDiscretizationOptions& options,
                                       const MoritaSensors& sensors)
{
  if (options.elements < 1) throw ConfigError("assemble_morita: need at least 1 element");
  if (!(sensors.gauge_position >= 0.0 && sensors.gauge_position <= arm.length))
    throw ConfigError("assemble_morita: the strain gauge must lie on the arm, 0 <= r_g <= L");
  if (options.beam == BeamTheory::timoshenko && !(arm.shear_stiffness > 0.0 && arm.rotary_inertia_per_length >= 0.0))
    throw ConfigError(
        "assemble_morita: a Timoshenko beam needs shear_stiffness > 0 and rotary_inertia_per_length >= 0");
  arm::ArmDiscretizationOptions o;
  o.elements = options.elements;
  o.timoshenko = options.timoshenko;
  o.torsion = options.torsion;
  o.damping = options.damping;
  o.gauge_position = sensors.gauge_position;
  o.root_strain_readings = false;  // the trace's root_moment is the controller's sensor
  return arm::assemble_arm(describe(arm, options.beam), o);
}

}  // namespace flexarm::models::morita2002
