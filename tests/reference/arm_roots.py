#!/usr/bin/env python3
"""Independent reference for the natural frequencies of an arm (docs/theory.md section 12) with
each hub held or free: the single-shooting boundary determinant of the field ODEs y' = A y,
y = (u, psi, M, Q[, phi, T]) in absolute coordinates, in 50-digit arithmetic (mpmath's expm),
each root polished by mpmath.findroot from a starting guess. The parameters are the doubles
the C++ computes (E*I, kappa*G*A rounded as IEEE doubles), so the roots are those of the same
problem. tests/models/arm/natural_frequencies.test.cpp holds its output:

    python3 tests/reference/arm_roots.py morita-free 10.8556 14.5404 91.2986 291.524
    python3 tests/reference/arm_roots.py endo-free 1925.02 6418.84 14417.2
    python3 tests/reference/arm_roots.py endo-slider-held 1895.04 6346.9
    python3 tests/reference/arm_roots.py endo-locked 5803.98 14085.07
    python3 tests/reference/arm_roots.py morita-timoshenko-locked <guesses>
    python3 tests/reference/arm_roots.py morita-timoshenko-free <guesses>
"""
import sys

import mpmath as mp

mp.mp.dps = 50


def morita(motor_free):
    return dict(l=0.85, rho=0.307, EI=5.43, timoshenko=False, torsion=(7.61, 4.11e-5),
                slider=None, motor=(0.137 if motor_free else None),
                tip=dict(m=1.34, Jx=4.50e-3, ez=-0.05, lz=0.13))


def endo(slider_free, motor_free):
    EI, K = 69.00e9 * 1.05e-5, 0.89 * 2.57e10 * 9.39e-4  # IEEE products, as the C++ has them
    return dict(l=1.0, rho=2.54, EI=EI, timoshenko=(K, 2.83e-2), torsion=None,
                slider=(5.0 if slider_free else None), motor=(0.5 if motor_free else None),
                tip=dict(m=0.5, Jx=0.0, ez=0.0, lz=0.0))


def morita_timoshenko(motor_free):
    arm = morita(motor_free)
    arm["timoshenko"] = (500.0, 1e-4)  # kappa G A [N], rho I [kg m]: shear matters from mode 2 on
    return arm


CASES = {"morita-timoshenko-free": morita_timoshenko(True), "morita-timoshenko-locked": morita_timoshenko(False),
         "morita-free": morita(True), "morita-locked": morita(False), "endo-free": endo(True, True),
         "endo-slider-held": endo(False, True), "endo-locked": endo(False, False)}


def characteristic(arm, w):
    f = lambda x: mp.mpf(x)
    s2 = -f(w) ** 2
    twist = arm["torsion"] is not None
    n = 6 if twist else 4
    A = mp.zeros(n, n)
    A[0, 1] = 1
    A[1, 2] = 1 / f(arm["EI"])
    A[2, 3] = -1
    A[3, 0] = f(arm["rho"]) * s2
    if arm["timoshenko"]:
        K, rI = arm["timoshenko"]
        A[0, 3] = 1 / f(K)
        A[2, 1] = f(rI) * s2
    if twist:
        GJ, rk2 = arm["torsion"]
        A[4, 5] = 1 / f(GJ)
        A[5, 4] = f(rk2) * s2
    # y(0) = Y0 c: a free slider u = S, Q = M s^2 S; held u = 0, Q free; the motor alike with
    # psi, M; phi = 0, T free.
    e = lambda i: [mp.mpf(1) if j == i else mp.mpf(0) for j in range(n)]

    def hub(inertia, coordinate, load):
        if inertia is None:
            return e(load)
        c = e(coordinate)
        c[load] = f(inertia) * s2
        return c

    cols = [hub(arm["slider"], 0, 3), hub(arm["motor"], 1, 2)]
    if twist:
        cols.append(e(5))
    Y0 = mp.matrix(n, len(cols))
    for j, c in enumerate(cols):
        for i in range(n):
            Y0[i, j] = c[i]
    Y = mp.expm(A * f(arm["l"])) * Y0
    t = arm["tip"]
    m, Jx, ez, lz = f(t["m"]), f(t["Jx"]), f(t["ez"]), f(t["lz"])
    rows = []
    for j in range(len(cols)):
        u, psi, M, Q = Y[0, j], Y[1, j], Y[2, j], Y[3, j]
        ph, T = (Y[4, j], Y[5, j]) if twist else (0, 0)
        lam = m * s2 * (u + ez * ph) + Q
        r = [M, u + lz * ph]
        if twist:
            r.append(m * ez * s2 * (u + ez * ph) + Jx * s2 * ph + T - lz * lam)
        rows.append(r)
    B = mp.matrix(len(cols), len(cols))
    for j in range(len(cols)):
        for i in range(len(cols)):
            B[i, j] = rows[j][i]
    return mp.det(B)


arm = CASES[sys.argv[1]]
for guess in sys.argv[2:]:
    print(mp.nstr(mp.findroot(lambda w: characteristic(arm, w), mp.mpf(guess)), 20))
