# a prescribed rotation of 1e200 rad: its energies overflow
model: arm
arm:
  length: 0.85                          # l [m]
  mass_per_length: 0.307                # rho [kg/m]
  bending_stiffness: 5.43               # EI [N m^2]
  torsional_stiffness: 7.61             # GJ [N m^2]
  torsional_inertia_per_length: 4.11e-5 # rho*kappa^2 [kg m]
motor:
  inertia: 0.137                        # J [kg m^2]
  drive: prescribed
  motion: {type: cosine_ramp, amplitude: 1.0e+200, omega: 20}   # theta = a (1 - cos w t)/2 [rad]
tip_body:
  mass: 1.34                            # m [kg]
  inertia_x: 4.50e-3                    # J_x [kg m^2]
  com_offset: -0.05                     # e_z [m]
  contact_offset: 0.13                  # l_z [m]
controller:
  type: none
discretization:
  elements: 64
  modes: 16
damping:
  rayleigh: {beta: 1.0e-4}              # [s]
solver:
  t_end: 2.0                            # [s]
output:
  interval: 1.0e-3                      # [s]
