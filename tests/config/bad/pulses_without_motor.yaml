# Torque pulses on an arm without a motor (they act on hub_torque): refused at the pulses,
# not at run time as "the model has no actuator 'hub_torque'".
model: arm
arm:
  length: 1.0
  mass_per_length: 2.54
  bending_stiffness: 724500
slider:
  mass: 5.0
tip_body:
  mass: 0.5
controller:
  type: none
discretization:
  elements: 8
solver:
  t_end: 1.0
disturbance:
  torque_pulses:
    - {start: 0.1, end: 0.2, torque: 1.0}
