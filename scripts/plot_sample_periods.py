#!/usr/bin/python3
"""Plot how a sampled law's stability erodes with the sample period.

Usage: plot_sample_periods.py SCAN.json [SCAN2.json ...] [--label NAME ...] [-o OUT.png] [--title TEXT]
Each SCAN.json is `flexsim spectrum CONFIG --sample-periods A:B:n --format json`. The plot shows
the largest multiplier's equivalent rate ln|z|max / T [1/s] (below 0: every mode decays) against
T, and each scan's largest stable sample period as a dotted line. Uses Debian's
python3-matplotlib (run it with /usr/bin/python3).
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scans", nargs="+", metavar="SCAN")
    parser.add_argument("--label", nargs="+", default=None)
    parser.add_argument("-o", "--output", default="sample_periods.png")
    parser.add_argument("--title", default="")
    a = parser.parse_args()
    labels = a.label or a.scans
    if len(labels) != len(a.scans):
        sys.exit(f"plot_sample_periods.py: --label: {len(labels)} names for {len(a.scans)} scans")
    fig, ax = plt.subplots(figsize=(8, 5))
    for path, label in zip(a.scans, labels):
        with open(path) as f:
            scan = json.load(f)
        periods = [p["sample_period"] for p in scan["periods"]]
        rates = [math.log(p["largest_multiplier"]) / p["sample_period"] for p in scan["periods"]]
        line, = ax.plot(periods, rates, marker=".", label=label)
        limit = scan.get("largest_stable_sample_period")
        if limit:
            ax.axvline(limit, color=line.get_color(), linestyle=":", linewidth=1)
    ax.axhline(0.0, color="black", linewidth=0.8)
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=1e-3)
    ax.set_xlabel("sample period T [s]")
    ax.set_ylabel("ln|z|max / T [1/s]  (< 0: stable)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if a.title:
        ax.set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=100)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
