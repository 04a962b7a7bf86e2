#!/usr/bin/env python3
"""Plots of bench/results/convergence (flexarm_convergence): error versus element count on
log-log axes with the fitted slopes, and error versus wall time (the accuracy-per-cost front).

    python3 bench/plot_convergence.py [bench/results/convergence]
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def order(ns, errs, floor=1e-9):
    """The observed order from the last doubling of N, up to the smallest error, with both
    errors above `floor` (far above the round-off these problems reach, 1e-11 and more):
    log2(e(N/2) / e(N))."""
    finite = [(n, e) for n, e in zip(ns, errs) if math.isfinite(e) and e > 0]
    if not finite:
        return float("nan")
    n_min = min(finite, key=lambda p: p[1])[0]  # beyond the smallest error, round-off grows
    pts = [(n, e) for n, e in finite if e > floor and n <= n_min]
    for (n0, e0), (n1, e1) in reversed(list(zip(pts, pts[1:]))):
        if n1 == 2 * n0:
            return math.log2(e0 / e1)
    return float("nan")


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "bench/results/convergence"
    summary = json.load(open(os.path.join(folder, "summary.json")))
    cases = [(c["name"], c["element"], read(os.path.join(folder, c["name"] + ".csv"))) for c in summary["cases"]]
    orders = {}

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for ax, prefix in zip(axes, ["morita", "endo"]):
        for name, element, rows in cases:
            if not name.startswith(prefix) or "modal" in name:
                continue
            for mode, style in [(1, "-"), (4, "--"), (8, ":")]:
                pts = [(r["N"], abs(r["omega%d_error" % mode])) for r in rows if math.isfinite(r["omega%d_error" % mode])]
                if not pts:
                    continue
                ns, es = zip(*pts)
                p = order(ns, es)
                orders["%s mode %d" % (name, mode)] = p
                ax.loglog(ns, es, style, marker="o", ms=3, label="%s, mode %d (order %.2f)" % (element, mode, p))
        ax.set_xlabel("elements N")
        ax.set_ylabel("|omega_FE / omega_exact - 1|")
        ax.set_title({"morita": "Morita arm, motor locked", "endo": "Endo arm, hubs locked"}[prefix])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "frequencies.png"), dpi=120)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for index, (name, element, rows) in enumerate(cases):
        colour = colours[index % len(colours)]
        pts = [(r["N"], r["contact_force_filtered_error"], r["theta_error"], r["wall_s"]) for r in rows
               if math.isfinite(r["contact_force_filtered_error"]) and r["contact_force_filtered_error"] > 0]
        if not pts:
            continue
        ns, ef, et, wall = zip(*pts)
        axes[0].loglog(ns, ef, marker="o", ms=3, color=colour, label="%s: filtered force [N]" % element)
        axes[0].loglog(ns, et, "--", marker="s", ms=3, color=colour, label="%s: theta [rad]" % element)
        axes[1].loglog(wall, ef, marker="o", ms=3, color=colour, label=element)
        for n, e, w in zip(ns, ef, wall):
            axes[1].annotate(str(int(n)), (w, e), fontsize=6)
    axes[0].set_xlabel("elements N")
    axes[0].set_ylabel("max over the 5 s step |x_N - x_exact|")
    axes[0].set_title("step traces against the continuum (flexsim reference)")
    axes[1].set_xlabel("wall time of the 5 s step run [s] (this machine)")
    axes[1].set_ylabel("max |filtered force error| [N]")
    axes[1].set_title("accuracy per cost (labels: N)")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "traces.png"), dpi=120)
    with open(os.path.join(folder, "orders.json"), "w") as f:
        json.dump(orders, f, indent=2, sort_keys=True)
    for k in sorted(orders):
        print("%-40s observed order %.2f" % (k, orders[k]))


if __name__ == "__main__":
    main()
