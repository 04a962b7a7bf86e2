#!/usr/bin/env python3
"""Independent reference for the Morita arm's exact locked-motor frequencies (Appendix A):
the 3 x 3 characteristic determinant of docs/theory.md section 5 in 50-digit arithmetic
(mpmath), each root polished by mpmath.findroot from a starting guess (the command line).
tests/models/morita2002/exact_spectrum.test.cpp holds its output for the first 12 roots:

    python3 tests/reference/morita_locked_roots.py 13.854 90.26 291.38 607.35 1038.2 1584.0 \\
        1590.5 2244.7 3020.3 3180.8 3910.7 4771.2
"""
import sys

import mpmath as mp

mp.mp.dps = 50
L, rho, rk2 = mp.mpf("0.85"), mp.mpf("0.307"), mp.mpf("4.11e-5")
EI, GJ = mp.mpf("5.43"), mp.mpf("7.61")
m, Jx, ez, lz = mp.mpf("1.34"), mp.mpf("4.50e-3"), mp.mpf("-0.05"), mp.mpf("0.13")


def characteristic(w):
    k = (rho * w * w / EI) ** mp.mpf("0.25")
    al = w * mp.sqrt(rk2 / GJ)
    Jt = m * (ez - lz) ** 2 + Jx
    c, s, e = mp.cos(k * L), mp.sin(k * L), mp.exp(-k * L)
    u1, u1_2, u1_3 = (c + s) * e - 1, (-c - s) * e - 1, (s - c) * e - 1
    u2, u2_2, u2_3 = c - s - e, -c + s - e, s + c + e
    sa, ca = mp.sin(al * L), mp.cos(al * L)
    A = mp.matrix([[u1_2, u2_2, 0], [u1, u2, lz * sa],
                   [lz * EI * k**3 * u1_3, lz * EI * k**3 * u2_3, -w * w * Jt * sa + GJ * al * ca]])
    return mp.det(A)


for guess in sys.argv[1:]:
    print(mp.nstr(mp.findroot(characteristic, mp.mpf(guess)), 20))
