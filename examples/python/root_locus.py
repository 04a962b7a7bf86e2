#!/usr/bin/env python3
"""A root locus of Morita's PDS closed loop over K_p from the FE closed loop's spectrum: the
eigenvalues at each gain (flexarm.spectrum), and the spectral abscissa (the slowest decay).

The shipped arm is undamped: its bending modes that the law barely moves sit on the imaginary
axis at every gain, and set the abscissa near 0. With 1 % modal damping, as the sampled
configs carry, the slowest decay is the law's.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/root_locus.py [-o root_locus.png]
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import flexarm

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("-o", "--output", default="root_locus.png")
parser.add_argument("--count", type=int, default=6, help="eigenvalues of smallest |im| kept per gain (the ones the gain moves)")
args = parser.parse_args()

scenario = flexarm.load(os.path.join(root, "data", "morita2002", "pds_step.yaml"), set={"damping.modal_ratio": 0.01})
gains = np.geomspace(2.0, 200.0, 25)
fig, (locus, abscissa) = plt.subplots(1, 2, figsize=(11, 4.5))
rates = []
for kp in gains:
    s = flexarm.spectrum(scenario, set={"controller.kp": kp}, count=args.count)
    eig = s["eigenvalues"]  # (n, 2): re, im
    locus.scatter(eig[:, 0], eig[:, 1], c=[np.log10(kp)] * len(eig), cmap="viridis", vmin=np.log10(gains[0]),
                  vmax=np.log10(gains[-1]), s=8)
    rates.append(s["spectral_abscissa"])
paper = flexarm.spectrum(scenario, count=args.count)["eigenvalues"]
locus.scatter(paper[:, 0], paper[:, 1], marker="o", facecolors="none", edgecolors="r", s=40,
              label="the paper's K_p = 20")
locus.set_xlabel("re [1/s]")
locus.set_ylabel("im [rad/s]")
locus.set_title("closed-loop eigenvalues, K_p from 2 (dark) to 200 (light)")
locus.legend()
abscissa.semilogx(gains, rates, ".-")
abscissa.set_xlabel("K_p [N m/rad]")
abscissa.set_ylabel("spectral abscissa [1/s]")
abscissa.set_title("slowest decay rate (its negative)")
fig.tight_layout()
fig.savefig(args.output, dpi=120)
best = gains[int(np.argmin(rates))]
print(f"{len(gains)} gains; the fastest slowest decay at K_p = {best:.3g} N m/rad "
      f"(abscissa {min(rates):.4g} 1/s); at K_p = 20: {rates[int(np.argmin(abs(gains - 20)))]:.4g} 1/s")
print(f"plot: {args.output}")
