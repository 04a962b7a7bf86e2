# A negative width.
model: arm
arm:
  length: 0.5                           # l [m]
  section:
    rectangle:
      width: -0.020                     # w [m], across the plane of motion
      thickness: 0.002                  # t [m], in the plane of motion: the arm bends through it
  density: 2700                         # [kg/m^3]
  youngs_modulus: 70.0e9                # E [Pa]
  shear_modulus: 26.0e9                 # G [Pa] (Poisson's ratio E/(2G) - 1 = 0.35)
motor:
  inertia: 0.01                         # J [kg m^2]
tip_body:
  mass: 0.05                            # m [kg]
contact:
  desired_force: 0.5                    # f_d [N]
controller:
  type: pd
  kp: 2.0                               # K_p [N m/rad]
  kd: 0.2                               # K_d [N m s/rad]
discretization:
  elements: 32
  modes: 12
solver:
  t_end: 3.0                            # [s]
output:
  interval: 1.0e-3                      # [s]
