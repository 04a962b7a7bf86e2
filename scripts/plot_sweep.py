#!/usr/bin/env python3
"""A map of a sweep's metrics over its two swept keys, from `flexsim sweep run`'s results.

    /usr/bin/python3 scripts/plot_sweep.py results.csv --metric overshoot [--metric settling_time]
        [--negate] [--log-x] [--log-y] [--mark controller.kp=20,controller.kd=10] -o map.png

One panel per metric, the first swept key across, the second up; an empty cell (a metric the task
does not define, or a task that was refused or failed) is left blank. --negate plots minus the
metric (the decay rate from spectral_abscissa).
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("results")
parser.add_argument("--metric", action="append", required=True)
parser.add_argument("--negate", action="store_true", help="plot minus the metric")
parser.add_argument("--log-x", action="store_true")
parser.add_argument("--log-y", action="store_true")
parser.add_argument("--log-color", action="store_true", help="color on a log scale (positive values)")
parser.add_argument("--mark", help="a point to mark, e.g. controller.kp=20,controller.ks=2")
parser.add_argument("--title", default="")
parser.add_argument("-o", "--output", required=True)
args = parser.parse_args()

rows = list(csv.DictReader(open(args.results)))
columns = list(rows[0].keys())
keys = [c for c in columns[1:] if c not in ("exit", "message") and c not in
        ("final_contact_force", "force_error", "overshoot", "settling_time", "peak_torque", "spectral_abscissa",
         "largest_stable_sample_period")]
if len(keys) != 2:
    raise SystemExit(f"plot_sweep.py: a map needs two swept keys; {args.results} has {keys}")
xs = sorted({float(r[keys[0]]) for r in rows})
ys = sorted({float(r[keys[1]]) for r in rows})
fig, axes = plt.subplots(1, len(args.metric), figsize=(5.2 * len(args.metric), 4.3), squeeze=False)
for ax, metric in zip(axes[0], args.metric):
    grid = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        if r[metric] != "":
            v = float(r[metric])
            grid[ys.index(float(r[keys[1]])), xs.index(float(r[keys[0]]))] = -v if args.negate else v
    norm = matplotlib.colors.LogNorm() if args.log_color else None
    mesh = ax.pcolormesh(xs, ys, grid, shading="nearest", cmap="viridis", norm=norm)
    fig.colorbar(mesh, ax=ax, label=("-" if args.negate else "") + metric)
    if args.log_x:
        ax.set_xscale("log")
    if args.log_y:
        ax.set_yscale("log")
    ax.set_xlabel(keys[0])
    ax.set_ylabel(keys[1])
    if args.mark:
        point = dict(p.split("=") for p in args.mark.split(","))
        ax.plot(float(point[keys[0]]), float(point[keys[1]]), "r*", ms=12, label="the paper's gains")
        ax.legend(loc="upper right")
    blank = int(np.isnan(grid).sum())
    ax.set_title(f"{metric}" + (f" ({blank} cells undefined)" if blank else ""))
if args.title:
    fig.suptitle(args.title)
fig.tight_layout()
fig.savefig(args.output, dpi=110)
print(f"plot: {args.output}")
