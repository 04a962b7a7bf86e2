# Morita's PDS law over its position and strain gains (K_p, K_s): the closed loop's slowest decay
# rate (minus the spectral abscissa of the FE closed loop; no time run) on a 12 x 12 grid around
# the paper's K_p = 20, K_s = 2 (docs/sweeps.md). With 1 % modal damping, as the sampled configs
# carry: undamped, the bending modes the law barely moves sit on the imaginary axis at every
# gain, and the abscissa is 0 to round-off everywhere.
base: ../morita2002/pds_step.yaml
set:
  damping.modal_ratio: 0.01
grid:
  controller.kp: {from: 2, to: 200, count: 12, scale: log}
  controller.ks: {from: 0, to: 10, count: 12}
metrics: [spectral_abscissa]
