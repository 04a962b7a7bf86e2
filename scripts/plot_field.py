#!/usr/bin/python3
"""Plot a flexsim field output (output.field: CSV t,x,<quantities>) as surfaces over (x, t),
one panel per quantity: Endo et al. Fig. 2(a) w(x,t) and (b) φ(x,t) for an endo run.

Usage: plot_field.py FIELD.csv [-o OUT.png] [--title TEXT]
The profile at the last time is drawn in black. Uses Debian's python3-matplotlib.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("field")
    ap.add_argument("-o", "--output", help="PNG path (default: FIELD with .png)")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    with open(args.field, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = np.array([[float(v) for v in r] for r in reader])
    if rows.size == 0 or header[:2] != ["t", "x"]:
        sys.exit(f"{args.field}: not a flexsim field file (header t,x,...)")
    x = np.unique(rows[:, 1])
    t = np.unique(rows[:, 0])
    if len(x) * len(t) != len(rows):
        sys.exit(f"{args.field}: rows are not a full (t, x) grid")
    out = args.output or args.field.rsplit(".", 1)[0] + ".png"
    names = header[2:]
    fig = plt.figure(figsize=(6 * len(names), 5))
    for k, name in enumerate(names):
        ax = fig.add_subplot(1, len(names), k + 1, projection="3d")
        z = rows[:, 2 + k].reshape(len(t), len(x))
        X, T = np.meshgrid(x, t)
        step = max(1, len(t) // 60)
        ax.plot_wireframe(X[::step], T[::step], z[::step], lw=0.4, rstride=1, cstride=1)
        ax.plot(x, np.full_like(x, t[-1]), z[-1], color="k", lw=1.5, label=f"t = {t[-1]:g} s")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("t [s]")
        ax.set_zlabel(name)
        ax.legend(fontsize=8)
    fig.suptitle(args.title or args.field)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
