# The Endo beam with the slider locked and the tip held at the surface, its hub angle
# prescribed: theta(t) = 0.0005 (1 - cos 600 t) rad, Rayleigh damping beta = 5e-6 s, 5 s.
# No controller: the contact force (the tip constraint's multiplier) and the torque that
# imposes the motion (hub_torque_reaction) are the output. The benchmark issue compares
# flexsim with Exudyn on this problem. Keys and units: docs/config.md.
model: endo
arm:
  length: 1.00                          # l [m]
  mass_per_length: 2.54                 # rho [kg/m]
  rotary_inertia_per_length: 2.83e-2    # I_rho [kg m]
  youngs_modulus: 69.00e9               # E [Pa]
  shear_modulus: 2.57e10                # G [Pa]
  area: 9.39e-4                         # A [m^2]
  second_moment_of_area: 1.05e-5        # I [m^4]
  shear_coefficient: 0.89               # kappa [-]
slider:
  mass: 5.0                             # M [kg] (enters nothing: the slider is locked)
  drive: locked
motor:
  inertia: 0.5                          # J [kg m^2] (enters nothing: the angle is prescribed)
  drive: prescribed
  motion: {type: table, times: [0, 0.01, 0.02], values: [0, 1.0e-3, 0]}   # a (1 - cos w t)/2 [rad]
tip_body:
  mass: 0.5                             # m [kg]
controller:
  type: none
damping:
  rayleigh:
    beta: 5.0e-6                        # [s]: zeta = beta omega / 2 (1.5 % at the first mode, 5804 rad/s)
discretization:
  elements: 64
  timoshenko_element: exact
  modes: 16
solver:
  method: exact
  t_end: 5.0                            # [s]
output:
  interval: 1.0e-3                      # [s]
