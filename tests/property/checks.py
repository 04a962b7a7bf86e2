"""What a successful verb's output must satisfy: physics and internal consistency.

Each check returns a list of oracle.Failure; an empty list passes. Tolerances are the
documented ones where docs/ give them (docs/validation.md §3: the constraint ~1e-16, V allowed
1e-6·V(0) of rise) and otherwise loose enough that only a wrong answer fails them.
"""

import math
import os
import re

from oracle import Failure, column, csv_failures, get, load_json, partial_name, read_csv, span, trace_name

CONSTRAINT_TOL = 1e-6          # |constraint_residual| (relative to the length); measured ~1e-16
LYAPUNOV_RISE = 1e-6           # rise above the running minimum, relative to max V (validation.md §3)
SPECTRUM_ROUNDOFF = 100.0      # a passive loop's abscissa may exceed 0 by this many x `roundoff`
EQUILIBRIUM_TOL = 1e-6         # closed forms against the FE static solve (measured ≤ 1e-13)
MODE_TOL = 0.05                # FE against exact for the modes well resolved (i ≤ N/8)
STATE_COLUMNS = ("theta", "theta_dot", "s", "s_dot", "w_tip", "phi_tip", "rotation_tip")
# The summary must say when a run leaves the linear model's small-deflection range (issue A7).
LINEAR_RANGE_NOTE = re.compile(r"small.deflection|linear.{0,30}range|outside.{0,40}range|beyond.{0,40}linear", re.I)
LINEAR_RANGE = {"w_tip / length": 0.1, "theta [rad]": 0.3}


def model(cfg):
    return cfg.get("model", "morita2002") if isinstance(cfg, dict) else "morita2002"


def number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def elements(cfg):
    n = get(cfg, "discretization.elements", 16)
    return n if isinstance(n, int) and not isinstance(n, bool) else None


def proven(cfg):
    """True where the config is inside a stability proof (a passive structure under a collocated
    law the docs prove, or no law): its closed loop cannot have a growing mode."""
    if get(cfg, "controller.allow_unproven_gains") is True:
        return False
    kind = get(cfg, "controller.type")
    if kind in ("pd", "pds"):
        return get(cfg, "sensors.root_moment", "consistent_reaction") == "consistent_reaction"
    if kind == "boundary":
        return (get(cfg, "sensors.cancellation", "consistent_reaction") == "consistent_reaction"
                and get(cfg, "controller.youngs_modulus") is None and get(cfg, "controller.shear_modulus") is None)
    return kind == "none"


def lyapunov_declared(cfg):
    """model: morita2002 declares V non-increasing with the consistent-reaction sensor, within the proof."""
    return (model(cfg) == "morita2002" and get(cfg, "sensors.root_moment", "consistent_reaction") ==
            "consistent_reaction" and get(cfg, "controller.allow_unproven_gains") is not True)


def pulse_windows(cfg):
    p = get(cfg, "disturbance.torque_pulses")
    out = []
    if isinstance(p, list):
        for item in p:
            if isinstance(item, dict) and number(item.get("start")) and number(item.get("end")):
                out.append((item["start"], item["end"]))
    return out


# -- run ---------------------------------------------------------------------------------------

def run_trace(case, r, cfg, estimate):
    f = []
    path = os.path.join(r.work, trace_name(case))
    if not os.path.exists(path):
        return [Failure("trace-missing", f"run exit 0 but {trace_name(case)} was not written", r)]
    f += csv_failures(r, "run")
    if f:
        return f
    header, rows = read_csv(path)
    t = column(header, rows, "t")
    if not rows or t is None:
        return [Failure("trace-empty", "run exit 0 with no rows or no t column", r)]
    dt = get(cfg, "output.interval", 1e-3)
    if number(dt) and t[:3] != [k * dt for k in range(min(3, len(t)))]:
        f.append(Failure("time-grid", f"t column starts {t[:3]}, expected k x {dt!r}", r))
    if estimate.get("rows") and estimate["rows"] != len(rows):
        f.append(Failure("row-count", f"validate promised {estimate['rows']} rows, the trace has {len(rows)}", r))
    res = column(header, rows, "constraint_residual")
    if res is not None and span(res) > CONSTRAINT_TOL:
        i = max(range(len(res)), key=lambda k: abs(res[k]))
        f.append(Failure("constraint-residual", f"|constraint_residual| = {abs(res[i]):.3g} at t = {t[i]:g} "
                         f"(> {CONSTRAINT_TOL:g})", r))
    vres = column(header, rows, "velocity_residual")
    if vres is not None:
        rate = max(span(column(header, rows, "theta_dot") or [0.0]),
                   span(column(header, rows, "s_dot") or [0.0]) / max(get(cfg, "arm.length", 1.0) or 1.0, 1e-300))
        if span(vres) > CONSTRAINT_TOL * rate + 1e-12:
            f.append(Failure("constraint-residual", f"|velocity_residual| = {span(vres):.3g} 1/s against rates "
                             f"of {rate:.3g} 1/s", r))
    v = column(header, rows, "lyapunov")
    if v is not None and lyapunov_declared(cfg):
        # V's scale: its own range, or the work scale of the trace (a run from equilibrium has V ~ 0)
        work = (span(column(header, rows, "tau") or [0.0]) * span(column(header, rows, "theta") or [0.0]) +
                span(column(header, rows, "contact_force") or [0.0]) * span(column(header, rows, "w_tip") or [0.0]))
        f += lyapunov(r, cfg, t, v, work)
    if not case.quiet:
        f += linear_range(r, cfg, header, rows)
    return f


def lyapunov(r, cfg, t, v, work=0.0):
    rtol = get(cfg, "solver.rtol", 1e-6)
    exact = get(cfg, "solver.method", "auto") != "ida"  # morita2002's PD/PDS: auto is exact
    rel = LYAPUNOV_RISE if exact or not number(rtol) else max(LYAPUNOV_RISE, 1000.0 * rtol)
    allowed = rel * max(span(v), work) + 1e-300
    windows = pulse_windows(cfg)
    lowest = None
    for k in range(len(t)):
        if any(a <= t[k] <= b + (t[1] - t[0] if len(t) > 1 else 0.0) for a, b in windows):
            lowest = None
            continue
        if v[k] < -allowed:
            return [Failure("lyapunov-negative", f"V = {v[k]:.3g} < 0 at t = {t[k]:g}", r)]
        if lowest is not None and v[k] - lowest > allowed:
            return [Failure("lyapunov-rise", f"V rose by {v[k] - lowest:.3g} (allowed {allowed:.3g}) by t = {t[k]:g} "
                            "with no disturbance acting", r)]
        lowest = v[k] if lowest is None else min(lowest, v[k])
    return []


def linear_range(r, cfg, header, rows):
    length = get(cfg, "arm.length", 1.0)
    w = column(header, rows, "w_tip")
    th = column(header, rows, "theta")
    over = []
    if w is not None and number(length) and length > 0 and span(w) / length > LINEAR_RANGE["w_tip / length"]:
        over.append(f"|w_tip|/l = {span(w) / length:.3g}")
    if th is not None and span(th) > LINEAR_RANGE["theta [rad]"]:
        over.append(f"|theta| = {span(th):.3g} rad")
    if over and not LINEAR_RANGE_NOTE.search(r.stdout + r.stderr):
        return [Failure("linear-range-unflagged", f"run exit 0 with {', '.join(over)} and no word of the linear "
                        "model's small-deflection range in its summary", r)]
    return []


def run_failed(case, r):
    """exit 3: the rows so far as <stem>.partial.csv, the trace not created."""
    f = []
    trace = trace_name(case)
    partial = partial_name(trace)
    if not os.path.exists(os.path.join(r.work, partial)):
        f.append(Failure("partial-missing", f"run exit 3 without {partial}", r))
    else:
        try:
            read_csv(os.path.join(r.work, partial))
        except (ValueError, StopIteration) as e:
            f.append(Failure("nonfinite-output", f"the partial trace: {e}", r))
    if os.path.exists(os.path.join(r.work, trace)):
        f.append(Failure("trace-on-failure", f"run exit 3 but {trace} was written", r))
    return f


# -- reference -----------------------------------------------------------------------------

def reference_trace(case, r, cfg):
    f = csv_failures(r, "reference")
    path = os.path.join(r.work, trace_name(case))
    if f or not os.path.exists(path):
        return f or [Failure("trace-missing", f"reference exit 0 but {trace_name(case)} was not written", r)]
    header, rows = read_csv(path)
    if not rows:
        return [Failure("trace-empty", "reference exit 0 with no rows", r)]
    for name in header:
        if name.endswith("_error"):
            e = column(header, rows, name)
            if min(e) < 0:
                f.append(Failure("reference-error-negative", f"{name} < 0", r))
    if get(cfg, "initial.state", "rest") == "rest":
        off = []
        for name in STATE_COLUMNS:
            x = column(header, rows, name)
            e = column(header, rows, name + "_error")
            if x is None:
                continue
            if abs(x[0]) > 1e-6 * span(x) + 10.0 * (e[0] if e else 0.0) + 1e-300:
                off.append(f"{name}(0) = {x[0]:.3g} (error estimate {e[0] if e else 0:.3g})")
        if off:
            f.append(Failure("reference-not-at-rest", "a loop that starts at rest: " + ", ".join(off), r))
    return f


def motion_difference(ha, ra, hb, rb, rel, columns=STATE_COLUMNS + ("contact_force",), floor=1e-10):
    """The first of `columns` in which two traces differ by more than rel x its range + floor (SI:
    1e-10 rad, m, N is below anything these arms resolve), as (name, difference, range), or None."""
    for name in columns:
        if name not in ha or name not in hb:
            continue
        a, b = column(ha, ra, name), column(hb, rb, name)
        s = span(b)
        d = max((abs(x - y) for x, y in zip(a, b)), default=0.0)
        if d > rel * s + floor:
            return name, d, s
    return None


RECTANGLE = re.compile(r"poles\s+\d+ in re \[([-+0-9.e]+), ([-+0-9.e]+)\][^,]*, im \[([-+0-9.e]+), ([-+0-9.e]+)\]")


def rectangle_misses(fe_eigenvalues, rect, bandwidth):
    """FE closed-loop poles inside |s| ≤ the search's frequency but outside its rectangle (the
    force instrument's pair, ω_c e^{±3iπ/4}, is added to the exact poles, not searched)."""
    re_min, re_max, im_max = rect
    c = bandwidth / math.sqrt(2.0)

    def instrument(a, b):
        return abs(a + c) <= 1e-6 * bandwidth and abs(abs(b) - c) <= 1e-6 * bandwidth

    return [(a, b) for a, b in fe_eigenvalues
            if math.hypot(a, b) <= im_max and not (re_min <= a <= re_max) and not instrument(a, b)]


# -- modes, spectrum, equilibrium --------------------------------------------------------

def modes_output(case, r, cfg):
    f = []
    if "--shapes" in case.options:
        f += csv_failures(r, "modes --shapes")
    if "json" not in case.options:
        return f
    data, bad = load_json(r, "modes")
    if bad:
        return f + [bad]
    omega = data.get("omega", [])
    fe = data.get("fe_omega", omega)
    scale = max([abs(x) for x in omega + fe] + [1e-300])
    for name, xs in (("omega", omega), ("fe_omega", fe)):
        if any(b < a - 1e-9 * scale for a, b in zip(xs, xs[1:])):
            f.append(Failure("modes-order", f"{name} not ascending: {xs[:6]}", r))
        if any(x < -1e-9 * scale for x in xs):
            f.append(Failure("modes-negative", f"{name} has a negative frequency: {min(xs):.3g}", r))
    count = _option(case, "--count", 10)
    if len(omega) > count:
        f.append(Failure("modes-count", f"{len(omega)} modes for --count {count}", r))
    if "--exact" in case.options and "fe_omega" in data:
        f += modes_against_exact(r, cfg, omega, fe)
    return f


def modes_against_exact(r, cfg, exact, fe):
    """A conforming FE (consistent mass) is a Rayleigh-Ritz approximation: each FE frequency lies
    above the exact one, and the lowest N/8 are within MODE_TOL (h⁴, or h² for linear elements)."""
    f = []
    n = elements(cfg) or 0
    k = get(cfg, "discretization.modes", "all")
    resolved = n / 8.0 if k == "all" or not isinstance(k, int) else min(n / 8.0, k / 2.0)
    conforming = not (get(cfg, "discretization.timoshenko_element") == "linear")
    top = max([abs(x) for x in exact + fe] + [1e-300])
    for i, (x, y) in enumerate(zip(exact, fe)):
        if abs(x) < 1e-6 * top and abs(y) < 1e-6 * top:
            continue  # a rigid-body mode in both
        if conforming and y < x * (1 - 1e-8) - 1e-9 * top:
            f.append(Failure("modes-below-exact", f"FE mode {i + 1} {y:.6g} rad/s below the exact {x:.6g} "
                             "(a conforming FE is an upper bound)", r))
            break
        if i + 1 <= resolved and (x == 0 or abs(y / x - 1) > MODE_TOL):
            f.append(Failure("modes-wrong", f"mode {i + 1}: FE {y:.6g} rad/s against the exact {x:.6g} "
                             f"(N = {n}: a resolved mode should be within {MODE_TOL:.0%})", r))
            break
    return f


def _option(case, name, default):
    o = list(case.options)
    if name in o and o.index(name) + 1 < len(o):
        try:
            return float(o[o.index(name) + 1])
        except ValueError:
            return default
    return default


def spectrum_output(case, r, cfg):
    if "json" not in case.options:
        return []
    data, bad = load_json(r, "spectrum")
    if bad:
        return [bad]
    f = []
    eig = data.get("eigenvalues", [])
    sigma = data.get("spectral_abscissa")
    if sigma is None:
        return [Failure("spectrum-json", "no spectral_abscissa", r)]
    if any(abs(z) > 1 + 1e-9 for z in data.get("damping_ratio", [])):
        f.append(Failure("spectrum-damping-ratio", "a damping ratio beyond ±1", r))
    roundoff = data.get("roundoff", 0.0)
    if proven(cfg) and sigma > SPECTRUM_ROUNDOFF * roundoff + 1e-9:
        f.append(Failure("spectrum-passive-unstable", f"spectral abscissa {sigma:.3g} 1/s (roundoff {roundoff:.3g}) "
                         "for a loop the docs prove stable", r))
    if eig and "--count" not in case.options and max(a for a, _ in eig) > sigma + 1e-9 * abs(sigma) + 1e-300:
        f.append(Failure("spectrum-abscissa", f"spectral_abscissa {sigma:.6g} below an eigenvalue's real part", r))
    return f


def equilibrium_output(case, r, cfg):
    if "json" not in case.options:
        return []
    data, bad = load_json(r, "equilibrium")
    if bad:
        return [bad]
    fe = data.get("fe", {})
    if get(cfg, "discretization.timoshenko_element") == "linear":
        return []  # one-point shear: statics not exact
    top = max([abs(v) for v in data.values() if number(v)] + [0.0])
    for k, v in data.items():
        if number(v) and number(fe.get(k)):
            if abs(v - fe[k]) > EQUILIBRIUM_TOL * max(abs(v), abs(fe[k])) + 1e-14 * top:
                return [Failure("equilibrium-disagree", f"{k}: closed form {v!r}, FE {fe[k]!r}", r)]
    return []
