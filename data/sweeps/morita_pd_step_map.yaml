# Morita's PD step over (K_p, K_d): overshoot, 2 % settling time and peak torque of the step on
# an 8 x 8 grid around the paper's K_p = 20, K_d = 10 (docs/sweeps.md); over 10 s, with 1 % modal
# damping (undamped, the arm's ripple keeps most of the grid outside the 2 % band for good).
base: ../morita2002/pd_step.yaml
set:
  solver.t_end: 10.0
  damping.modal_ratio: 0.01
grid:
  controller.kp: {from: 5, to: 80, count: 8, scale: log}
  controller.kd: {from: 2.5, to: 40, count: 8, scale: log}
metrics: [final_contact_force, force_error, overshoot, settling_time, peak_torque, exit]
