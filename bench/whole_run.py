#!/usr/bin/python3
"""Whole-run cost and accuracy of `flexsim run data/morita2002/pds_step.yaml` per method.

For each method -- exact propagation and IDA, each on the full FE arm and on the modal arm
(discretization.modes) -- and each element count N, runs flexsim and records wall time,
peak memory, IDA steps and rows per second, and the largest error over all rows of theta,
the raw and the filtered contact force against the full arm with REF elements propagated
exactly (an error is reported only where REF >= 4N: otherwise the reference is too close to
the run to measure it). For the exact method it also exports the same LTI closed loop
(build/bench/flexarm_lti_export) and runs it through scipy.signal.lsim: the time of that call
beside flexsim's whole process, and the largest difference between the two (round-off).
Writes OUT/whole_run.csv and OUT/whole_run.png (error against wall time, per method).

    bench/whole_run.py [--quick] [--out DIR] [--build DIR]

--quick: N = 4, 8 against REF = 32, two methods, no plot: the reduced form CI runs.
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "data", "morita2002", "pds_step.yaml")
MODES = 16


def run_flexsim(flexsim, sets, out_csv):
    """Runs flexsim; returns (wall s, peak RSS MB, IDA steps, rows)."""
    args = [flexsim, "run", CONFIG, "-o", out_csv]
    for s in sets:
        args += ["--set", s]
    timing = out_csv + ".time"
    start = time.perf_counter()
    proc = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", timing] + args, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"whole_run: flexsim failed ({' '.join(sets)}):\n{proc.stderr}")
    with open(timing) as f:
        rss = f.read().split()[-1]
    m = re.search(r"solver\s+(\d+) steps", proc.stdout)
    rows = sum(1 for _ in open(out_csv)) - 1
    return float(wall), float(rss) / 1024, int(m.group(1)) if m else 0, rows


def read_trace(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def lsim_side_by_side(export, n, modes, trace, work):
    """scipy.signal.lsim on the exported LTI model: (call time s, largest |difference|)."""
    from scipy import signal

    sets = [f"discretization.elements={n}", f"discretization.modes={modes}"]
    subprocess.run([export, CONFIG, work] + sets, check=True, capture_output=True)
    load = lambda name: np.atleast_2d(np.loadtxt(os.path.join(work, name)))
    A, f, z0 = load("A.txt"), load("f.txt").reshape(-1, 1), load("z0.txt").ravel()
    C, c0 = load("C.txt"), load("c0.txt").reshape(-1, 1)
    names = open(os.path.join(work, "columns.txt")).read().split()
    t = trace["t"]
    start = time.perf_counter()
    _, y, _ = signal.lsim((A, f, C, c0), U=np.ones_like(t), T=t, X0=z0)
    seconds = time.perf_counter() - start
    worst = max(np.max(np.abs(y[:, names.index(c)] - trace[c])) for c in ("theta", "contact_force"))
    return seconds, worst


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", default=os.path.join(ROOT, "build", "bench-results"))
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    a = parser.parse_args()
    flexsim = os.path.join(a.build, "apps", "flexsim", "flexsim")
    export = os.path.join(a.build, "bench", "flexarm_lti_export")
    os.makedirs(a.out, exist_ok=True)
    if a.quick:
        ref_n, modes = 32, 4
        cases = [("exact", "modal", n) for n in (4, 8)] + [("ida", "modal", n) for n in (4, 8)]
    else:
        ref_n, modes = 256, MODES
        cases = ([("exact", "full", n) for n in (8, 16, 32, 64, 128)] +
                 [("exact", "modal", n) for n in (8, 16, 32, 64, 128, 256)] +
                 [("ida", "full", n) for n in (8, 16)] +
                 [("ida", "modal", n) for n in (8, 16, 32, 64, 128, 256)])

    with tempfile.TemporaryDirectory() as work:
        ref_csv = os.path.join(work, "reference.csv")
        run_flexsim(flexsim, [f"discretization.elements={ref_n}", "discretization.modes=all", "solver.method=exact"],
                    ref_csv)
        ref = read_trace(ref_csv)
        results = []
        for method, arm, n in cases:
            k = modes if arm == "modal" else "all"
            trace_csv = os.path.join(work, f"{method}-{arm}-{n}.csv")
            sets = [f"discretization.elements={n}", f"discretization.modes={k}", f"solver.method={method}",
                    "solver.max_steps=100000000"]
            wall, rss, steps, rows = run_flexsim(flexsim, sets, trace_csv)
            tr = read_trace(trace_csv)
            row = {"method": method, "arm": arm if arm == "full" else f"modal ({k} modes)", "N": n,
                   "wall_s": wall, "peak_rss_MB": round(rss, 1), "ida_steps": steps, "rows_per_s": round(rows / wall),
                   "err_theta_rad": "", "err_contact_force_N": "", "err_contact_force_filtered_N": "",
                   "lsim_s": "", "lsim_max_diff": ""}
            if ref_n >= 4 * n:
                row["err_theta_rad"] = float(np.max(np.abs(tr["theta"] - ref["theta"])))
                row["err_contact_force_N"] = float(np.max(np.abs(tr["contact_force"] - ref["contact_force"])))
                row["err_contact_force_filtered_N"] = float(
                    np.max(np.abs(tr["contact_force_filtered"] - ref["contact_force_filtered"])))
            if method == "exact":
                row["lsim_s"], row["lsim_max_diff"] = lsim_side_by_side(export, n, k, tr, work)
            results.append(row)
            print(", ".join(f"{key} {value:.3g}" if isinstance(value, float) else f"{key} {value}"
                            for key, value in row.items() if value != ""), flush=True)

    path = os.path.join(a.out, "whole_run.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0].keys()))
        w.writeheader()
        w.writerows(results)
    print(f"reference: the full arm with N = {ref_n}, exact; results in {path}")
    if a.quick:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, key, label in ((axes[0], "err_contact_force_N", "raw contact force"),
                           (axes[1], "err_theta_rad", "theta")):
        for method, arm in sorted({(r["method"], r["arm"]) for r in results}):
            pts = [(r["wall_s"], r[key], r["N"]) for r in results
                   if r["method"] == method and r["arm"] == arm and r[key] != ""]
            if not pts:
                continue
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"{method}, {arm}")
            for x, y, n in pts:
                ax.annotate(f"N={n}", (x, y), fontsize=7, textcoords="offset points", xytext=(3, 3))
        ax.set_xlabel("wall time of the whole run [s]")
        ax.set_ylabel(f"max error of {label} over the run")
        ax.set_title(f"pds_step, 5 s: error against the full arm, N = {ref_n}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "whole_run.png"), dpi=120)
    print(f"plot: {os.path.join(a.out, 'whole_run.png')}")


if __name__ == "__main__":
    main()
