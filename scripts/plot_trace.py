#!/usr/bin/python3
"""Plot a flexsim trace (CSV) as the quantities Morita et al. (2002) show in Figs. 2 and 3.

Usage: plot_trace.py TRACE.csv [-o OUT.png] [--title TEXT]
Uses Debian's python3-matplotlib (run it with /usr/bin/python3).
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trace")
    ap.add_argument("-o", "--output", help="PNG path (default: TRACE with .png)")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    d = read(args.trace)
    out = args.output or args.trace.rsplit(".", 1)[0] + ".png"
    t = d["t"]
    panels = [
        ("contact force f [N]", [("contact_force", "f = -λ"), ("contact_force_filtered", "low-passed")]),
        ("motor angle θ [rad]", [("theta", "θ")]),
        ("motor torque [N·m]", [("tau", "τ (command)"), ("tau_disturbance", "disturbance")]),
        ("root bending moment [N·m]", [("root_moment_gauge", "strain gauge EI w''(0)"),
                                       ("root_moment_reaction", "reaction τ − J_m θ̈")]),
        ("tip torsion φ(L) [rad]", [("phi_tip", "φ_E")]),
        ("tip deflection w(L) [m]", [("w_tip", "w_E")]),
    ]
    fig, axes = plt.subplots(3, 2, figsize=(11, 8.5), sharex=True)
    for ax, (label, series) in zip(axes.flat, panels):
        for key, name in series:
            if key in d:
                ax.plot(t, d[key], lw=0.9, label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if len(series) > 1:
            ax.legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(args.title or args.trace)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
