#!/usr/bin/python3
"""Plot flexsim traces (CSV): a panel for each group of quantities the traces have.

Usage: plot_trace.py TRACE.csv [TRACE2.csv ...] [-o OUT.png] [--title TEXT] [--label NAME ...]
                     [--equilibrium EQ.json]
Several traces are overlaid, each labelled by its file name (or --label). The panels follow the
columns present: contact force, slider position, motor angle, hub commands and disturbances,
root loads, tip torsion, tip deflection and slope (Morita et al. 2002 Figs. 2 and 3, Endo et al.
Fig. 2(c)-(f), and any `model: arm` trace), and a unilateral contact's gap. EQ.json (`flexsim equilibrium CONFIG --format json`)
adds the desired values as dotted lines. Uses Debian's python3-matplotlib (run it with
/usr/bin/python3).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# (axis label, [(column, legend name)], desired-value key of `flexsim equilibrium`): a panel is
# drawn where some trace has one of its columns.
PANELS = [
    ("contact force f [N]", [("contact_force", "f = −λ"), ("contact_force_filtered", "low-passed")],
     "contact_force_d"),
    ("slider position s [m]", [("s", "s")], "s_d"),
    ("motor angle θ [rad]", [("theta", "θ")], "theta_d"),
    ("hub commands", [("tau", "τ [N·m]"), ("tau_m", "τ_m [N·m]"), ("F_s", "F_s [N]"),
                      ("tau_disturbance", "τ disturbance [N·m]"), ("tau_m_disturbance", "τ_m disturbance [N·m]"),
                      ("F_s_disturbance", "F_s disturbance [N]")], None),
    ("root loads", [("root_shear", "shear [N]"), ("root_moment", "moment [N·m]"),
                    ("root_moment_gauge", "moment, strain gauge [N·m]"),
                    ("root_moment_reaction", "moment, reaction [N·m]")], None),
    ("tip torsion φ(L) [rad]", [("phi_tip", "φ(L)")], "phi_tip_d"),
    ("tip deflection w(L) [m]", [("w_tip", "w(L)")], "w_tip_d"),
    ("tip slope [rad]", [("rotation_tip", "rotation at the tip")], None),
    ("gap to the surface [m]", [("gap", "gap (contact.type: unilateral)")], None),
]


def fail(message):
    """Bad input: the message on stderr, exit 2 (as flexsim's)."""
    print(f"plot_trace.py: {message}", file=sys.stderr)
    sys.exit(2)


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows:
        fail(f"{path}: no rows")
    if "t" not in rows[0]:
        fail(f"{path}: not a flexsim trace (no column t)")
    try:
        return {k: [float(r[k]) for r in rows] for k in rows[0]}
    except (TypeError, ValueError):
        fail(f"{path}: a row with a missing or non-numeric value (an incomplete trace?)")


def read_equilibrium(path):
    try:
        with open(path) as f:
            desired = json.load(f)
    except OSError as e:
        fail(f"--equilibrium {path}: {e.strerror}")
    except json.JSONDecodeError as e:
        what = "empty" if e.pos == 0 and e.msg.startswith("Expecting value") else f"invalid JSON ({e})"
        fail(f"--equilibrium {path}: {what}; write it with "
                 "`flexsim equilibrium CONFIG --format json > EQ.json`")
    if not isinstance(desired, dict):
        fail(f"--equilibrium {path}: not the JSON object `flexsim equilibrium --format json` writes")
    # The closed forms where the model has them, else the FE static state.
    values = dict(desired.get("fe", {})) if isinstance(desired.get("fe"), dict) else {}
    values.update({k: v for k, v in desired.items() if isinstance(v, (int, float))})
    return values


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("traces", nargs="+", metavar="TRACE")
    ap.add_argument("-o", "--output", help="PNG path (default: the first TRACE with .png)")
    ap.add_argument("--title", default=None)
    ap.add_argument("--label", nargs="+", help="a legend name for each TRACE (default: its file name)")
    ap.add_argument("--equilibrium", help="flexsim equilibrium --format json output: desired values, dotted")
    args = ap.parse_args()
    if args.label and len(args.label) != len(args.traces):
        ap.error(f"--label: {len(args.label)} names for {len(args.traces)} traces")
    traces = [read(p) for p in args.traces]
    names = args.label or [os.path.basename(p) for p in args.traces]
    desired = read_equilibrium(args.equilibrium) if args.equilibrium else {}
    out = args.output or args.traces[0].rsplit(".", 1)[0] + ".png"
    panels = [(label, [(k, n) for k, n in series if any(k in d for d in traces)], want)
              for label, series, want in PANELS]
    panels = [p for p in panels if p[1]]
    if not panels:
        fail("the traces have none of the columns it plots: " + ", ".join(sorted(traces[0])))
    plot(traces, names, panels, desired, args.title or ", ".join(args.traces), out)
    print(f"wrote {out}: " + "; ".join(f"{label} ({', '.join(k for k, _ in series)})" for label, series, _ in panels))


def plot(traces, names, panels, desired, title, out):
    columns = 2 if len(panels) > 1 else 1
    rows = math.ceil(len(panels) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(5.5 * columns, 2.8 * rows + 0.5), sharex=True, squeeze=False)
    overlay = len(traces) > 1
    for ax, (label, series, want) in zip(axes.flat, panels):
        for d, name in zip(traces, names):
            for key, legend in series:
                if key in d:
                    shown = f"{name}: {legend}" if overlay else legend
                    ax.plot(d["t"], d[key], lw=0.9, label=shown)
        if want and want in desired:
            ax.axhline(desired[want], ls=":", color="k", lw=1.0, label="desired")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if len(ax.get_lines()) > 1:
            ax.legend(fontsize=7)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    for i in range(len(panels), rows * columns):  # the last row's empty slot: label the panel above it
        axes.flat[i - columns].xaxis.set_tick_params(labelbottom=True)
        axes.flat[i - columns].set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
