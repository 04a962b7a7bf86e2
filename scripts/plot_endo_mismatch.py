#!/usr/bin/env python3
"""Endo's steady-state force error over the controller's modulus mismatch, from the results of
data/sweeps/endo_modulus_mismatch.yaml, against its closed form f_d (1/(1 + delta) - 1): the
controller drives its own estimate (1 + delta) K w'(0) of the force to f_d.

    /usr/bin/python3 scripts/plot_endo_mismatch.py results.csv [--desired-force 100] [--modulus 69e9] -o fig.png
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("results")
parser.add_argument("--desired-force", type=float, default=100.0, help="f_d [N] (data/endo/step.yaml)")
parser.add_argument("--modulus", type=float, default=69e9, help="the plant's E [Pa]")
parser.add_argument("-o", "--output", required=True)
args = parser.parse_args()

rows = [r for r in csv.DictReader(open(args.results)) if r["exit"] == "0"]
delta = np.array([float(r["controller.youngs_modulus"]) / args.modulus - 1.0 for r in rows])
error = np.array([float(r["force_error"]) for r in rows])
closed = args.desired_force * (1.0 / (1.0 + delta) - 1.0)
fig, (ax, res) = plt.subplots(2, 1, sharex=True, figsize=(6.5, 6), gridspec_kw={"height_ratios": [3, 1]})
ax.plot(100 * delta, error, "o", label="flexsim sweep (final force - f_d)")
d = np.linspace(delta.min(), delta.max(), 200)
ax.plot(100 * d, args.desired_force * (1.0 / (1.0 + d) - 1.0), "k-", lw=0.8, label="closed form f_d (1/(1+delta) - 1)")
ax.set_ylabel("steady-state force error [N]")
ax.legend()
ax.set_title("Endo et al., Fig. 2f generalised: the controller's E and G off by delta")
res.plot(100 * delta, error - closed, ".-")
res.set_xlabel("delta, the controller's modulus error [%]")
res.set_ylabel("run - closed form [N]")
fig.tight_layout()
fig.savefig(args.output, dpi=110)
print(f"{len(rows)} tasks; largest |run - closed form| {np.max(np.abs(error - closed)):.3g} N; plot: {args.output}")
