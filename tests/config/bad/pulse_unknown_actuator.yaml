# A pulse on an actuator the model does not declare (this arm has a slider, no motor).
# refused at the pulse, naming the actuators it has.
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
  pulses:
    - {actuator: hub_torque, start: 0.1, end: 0.2, value: 1.0}
