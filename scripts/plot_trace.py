#!/usr/bin/python3
"""Plot a flexsim trace (CSV) as the quantities its paper shows: Morita et al. (2002) Figs. 2
and 3 for a morita2002 trace, Endo et al. Fig. 2(c)-(f) for an endo trace (it has `s`).

Usage: plot_trace.py TRACE.csv [-o OUT.png] [--title TEXT] [--equilibrium EQ.json]
EQ.json (`flexsim equilibrium CONFIG --format json`) adds the desired values as dotted lines.
Uses Debian's python3-matplotlib (run it with /usr/bin/python3).
"""
import argparse
import csv
import json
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
    ap.add_argument("--equilibrium", help="flexsim equilibrium --format json output: desired values, dotted")
    args = ap.parse_args()
    d = read(args.trace)
    out = args.output or args.trace.rsplit(".", 1)[0] + ".png"
    desired = json.load(open(args.equilibrium)) if args.equilibrium else {}
    t = d["t"]
    if "s" in d:  # Endo et al., Fig. 2(c)-(e)/(f)
        panels = [
            ("slider position s [m]", [("s", "s")], "s_d"),
            ("motor angle θ [rad]", [("theta", "θ")], "theta_d"),
            ("contact force f = −λ [N]", [("contact_force", "f = −λ"), ("contact_force_filtered", "low-passed")],
             "contact_force_d"),
            ("hub commands", [("F_s", "F_s [N]"), ("tau_m", "τ_m [N·m]")], None),
            ("root loads", [("root_shear", "Kw'(0) [N]"), ("root_moment", "EIφ'(0) [N·m]")], None),
            ("tip w(l) [m]", [("w_tip", "w(l)")], "w_tip_d"),
        ]
        plot(d, t, panels, desired, args, out)
        return
    panels = [
        ("contact force f [N]", [("contact_force", "f = -λ"), ("contact_force_filtered", "low-passed")]),
        ("motor angle θ [rad]", [("theta", "θ")]),
        ("motor torque [N·m]", [("tau", "τ (command)"), ("tau_disturbance", "disturbance")]),
        ("root bending moment [N·m]", [("root_moment_gauge", "strain gauge EI w''(0)"),
                                       ("root_moment_reaction", "reaction τ − J_m θ̈")]),
        ("tip torsion φ(L) [rad]", [("phi_tip", "φ_E")]),
        ("tip deflection w(L) [m]", [("w_tip", "w_E")]),
    ]
    panels = [(label, series, None) for label, series in panels]
    panels[0] = (panels[0][0], panels[0][1], "contact_force_d")
    panels[1] = (panels[1][0], panels[1][1], "theta_d")
    plot(d, t, panels, desired, args, out)


def plot(d, t, panels, desired, args, out):
    fig, axes = plt.subplots(3, 2, figsize=(11, 8.5), sharex=True)
    for ax, (label, series, want) in zip(axes.flat, panels):
        for key, name in series:
            if key in d:
                ax.plot(t, d[key], lw=0.9, label=name)
        if want and want in desired:
            ax.axhline(desired[want], ls=":", color="k", lw=1.0, label="desired")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if len(series) > 1 or (want and want in desired):
            ax.legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle(args.title or args.trace)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
