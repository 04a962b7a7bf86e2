# A config that shares values through YAML anchors and aliases (tests of --set copy-on-write).
model: morita2002
arm: {length: 0.85, mass_per_length: 0.307, torsional_inertia_per_length: 4.11e-5, bending_stiffness: 5.43,
      torsional_stiffness: 7.61}
motor: {inertia: 0.137}
tip_body: {mass: 1.34, inertia_x: 4.5e-3, com_offset: -0.05, contact_offset: 0.13}
controller: {type: pds, kp: &gain 20, kd: *gain, ks: 5}
disturbance:
  torque_pulses:
    - &pulse {start: 1.0, end: 1.05, torque: 2.0}
    - *pulse
