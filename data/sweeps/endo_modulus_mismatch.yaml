# Endo's step (data/endo/step.yaml) under a controller that computes with E and G off by -10 % to
# +10 % (Fig. 2f, 5 %, generalised): 21 tasks, E and G stepping together (zip). The plant keeps
# the true moduli. The steady force is f_d/(1 + delta): the controller drives its own estimate
# (1 + delta) K w'(0) to f_d (docs/models.md), which scripts/plot_endo_mismatch.py draws beside
# the runs (docs/sweeps.md).
base: ../endo/step.yaml
set:                                      # 60 s: the force's slow tail within 3e-3 N of its limit
  solver.t_end: 60.0
  output.interval: 0.01
zip:
  controller.youngs_modulus: {from: 62.1e9, to: 75.9e9, count: 21}   # E (1 + delta), E = 69 GPa
  controller.shear_modulus: {from: 2.313e10, to: 2.827e10, count: 21} # G (1 + delta), G = 25.7 GPa
metrics: [final_contact_force, force_error, settling_time, exit]
