#!/usr/bin/env python3
"""Morita's PDS step (the paper's Fig. 2(b)) from Python: run the shipped config, plot the
contact force, the hub angle and the torque.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pds_step.py [-o pds_step.png]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import flexarm

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("-o", "--output", default="pds_step.png")
args = parser.parse_args()

result = flexarm.run(os.path.join(root, "data", "morita2002", "pds_step.yaml"))
s = result.summary
print(f"final contact force {s['final_force']:.6f} N (desired {s['desired_force']} N), overshoot "
      f"{100 * s['overshoot']:.1f} %, method {s['method']}, {len(result)} rows")

fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
for ax, column in zip(axes, ["contact_force", "theta", "tau"]):
    ax.plot(result.t, result[column], lw=0.8)
    ax.set_ylabel(f"{column} [{result.units[column]}]")
axes[0].axhline(s["desired_force"], color="k", lw=0.5, ls="--")
axes[-1].set_xlabel("t [s]")
axes[0].set_title("Morita et al. (2002), PDS step (Fig. 2b)")
fig.tight_layout()
fig.savefig(args.output, dpi=120)
print(f"plot: {args.output}")
