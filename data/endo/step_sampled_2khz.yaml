# Endo's boundary-controlled step (step.yaml) run on a computer at 2 kHz (T = 0.5 ms). The law
# cancels the hub loads with readings of the root's reactions; held over a sample, that
# cancellation of the arm's stiff root acts on the slider as a damper of about K_root T / 2, so
# the force builds far more slowly than the continuous law's (docs/theory.md §15).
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
  mass: 5.0                             # M [kg] (not in the paper)
motor:
  inertia: 0.5                          # J [kg m^2] (not in the paper)
tip_body:
  mass: 0.5                             # m [kg] (not in the paper)
contact:
  desired_force: 100.0                  # -lambda_d [N]
  desired_slider_position: 0.1          # s_d [m]
controller:
  type: boundary
  # The paper's k_i (k~_i = M k_i for i = 1..4, J k_i for i = 5..8):
  # k1 K = k5 EI = 1, k2 K = k6 EI = 0.2 with K = kappa G A = 21477747 N, EI = 724500 N m^2.
  k1: 4.6559818401809093e-08
  k2: 9.311963680361818e-09
  k3: 16
  k4: 8
  k5: 1.3802622498274672e-06
  k6: 2.7605244996549345e-07
  k7: 16
  k8: 8
  sample_period: 5.0e-4                 # T [s]
sensors:
  cancellation: consistent_reaction     # F_s = F - (M s'' - F_s): M s'' = F exactly, as in the paper's (1)
discretization:
  elements: 64                          # s and theta within 1e-8 of 256 elements at every row (docs/validation.md)
  timoshenko_element: exact             # exact static stiffness: statics equal eq. (3) at the nodes for any N
  modes: 16                             # modal arm: the 16 lowest hub-locked modes (all: the full FE arm)
solver:
  t_end: 5.0                            # [s]
output:
  interval: 1.0e-3                      # [s]
  field:                                # Fig. 2(a)-(b): w(x, t) and phi(x, t) in <trace stem>_field.csv
    stations: 21                        # x = 0, 0.05, ..., 1 m
    interval: 0.01                      # [s]
