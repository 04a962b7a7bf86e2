# arm.density belongs to the section form.
model: arm
arm:
  length: 0.85                          # l [m]
  density: 2700                         # [kg/m^3]: without arm.section
  mass_per_length: 0.307                # rho [kg/m]
  bending_stiffness: 5.43               # EI [N m^2]
  torsional_stiffness: 7.61             # GJ [N m^2]: torsion on
  torsional_inertia_per_length: 4.11e-5 # rho*kappa^2 [kg m]
motor:
  inertia: 0.137                        # J [kg m^2]
tip_body:
  mass: 1.34                            # m [kg]
  inertia_x: 4.50e-3                    # J_x [kg m^2]
  com_offset: -0.05                     # e_z [m]
  contact_offset: 0.13                  # l_z [m]
contact:
  desired_force: 2.0                    # f_d [N]
controller:
  type: pds
  kp: 20                                # K_p [N m/rad]
  kd: 10                                # K_d [N m s/rad]
  ks: 5                                 # K_s [-]
sensors:
  root_moment: consistent_reaction
discretization:
  beam: euler_bernoulli
  elements: 64
  modes: 16
solver:
  t_end: 5.0                            # [s]
  rtol: 1.0e-6
  atol: 1.0e-8
output:
  interval: 1.0e-3                      # [s]
