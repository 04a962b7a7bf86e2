# The Fig. 2(b) step under PDS control sampled at 200 Hz (T = 5 ms), with 1 % modal damping.
model: morita2002
arm:
  length: 0.85                          # L [m]
  mass_per_length: 0.307                # rho [kg/m]
  torsional_inertia_per_length: 4.11e-5 # rho*kappa^2 [kg m]
  bending_stiffness: 5.43               # EI [N m^2]
  torsional_stiffness: 7.61             # GJ [N m^2]
motor:
  inertia: 0.137                        # J_m [kg m^2]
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
  sample_period: 5.0e-3                # T [s]
sensors:
  root_moment: consistent_reaction
discretization:
  elements: 64                          # raw contact force within 5e-3 N of 256 elements (docs/validation.md §5)
  modes: 16                             # modal arm: the 16 lowest hub-fixed modes (all: the full FE arm)
damping:
  modal_ratio: 0.01                     # zeta: 1 % in every mode (the paper has none; docs/theory.md §15)
solver:
  t_end: 5.0                            # [s]
  rtol: 1.0e-6
  atol: 1.0e-8
output:
  interval: 1.0e-3                      # [s]
