#!/usr/bin/python3
"""Schema-driven property test of flexsim (issue 17 E: "make trust a property, not a list").

Draws configs from the documented key ranges (schema.py: every model, every section, values
across the documented ranges, their extremes, values outside them, nulls and empties, in
--set and in the file) and runs every verb on them. Each result must be exit 0 with finite
output that passes the physics checks (checks.py), or exit 2 naming a key or option, or exit 3
with a time and a reason -- never exit 1, a signal, "internal error", never past the time or
memory validate's estimate allows (oracle.py). Cross-verb properties: a damped loop settles on
the static balance; the force filter is output-only; exact propagation equals IDA; the
continuum reference starts at rest, follows the FE run and searches where the FE poles are.
The probe's reproducers are fixed regression cases (regressions.py).

  flexsim_properties.py FLEXSIM [--quick] [--examples N] [--seed S] [--budget SECONDS] ...

Seeded and reproducible: without --seed the draws are derandomized (the same examples every
time); with --seed S another reproducible set. No example database, no deadline. Every
failure prints a command line to rerun it. Exit 0: all passed; 1: failures (listed, grouped
by defect class); 77: python3-hypothesis is missing (ctest reports the test as skipped).
"""

import argparse
import collections
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

try:
    import hypothesis
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import strategies as st
    import yaml  # noqa: F401 (oracle reads the configs with it)
except ImportError as e:
    print(f"SKIPPED: {e.name} is missing (apt-get install python3-hypothesis python3-yaml, or "
          "scripts/install-deps.sh); the flexsim property test did not run")
    sys.exit(77)

import checks
import oracle
from oracle import Case, Failure, Limits, column, get, load_json, read_csv, span
import regressions
from schema import BASES, SCHEMA, NULLS, Value, fmt, model_of, nonnegative, positive, scaled

ALL_BASES = [b for bs in BASES.values() for b in bs]
VERBS = ["run"] * 4 + ["validate"] * 2 + ["modes"] * 2 + ["spectrum"] * 2 + ["equilibrium", "reference"]


def often(p):
    """A boolean that is True with probability about p (in tenths)."""
    return st.integers(0, 9).map(lambda i: i < round(10 * p))


def iv(n):
    return Value(str(n), n, True)


# -- strategies -----------------------------------------------------------------------------

@st.composite
def small_model(draw, model):
    """A small arm (fast): N, and a modal arm below its coordinate count."""
    n = draw(st.sampled_from([2, 4, 8, 16]))
    k = draw(st.sampled_from(["all", "all", 2, 4, 8]))
    k = k if k == "all" or k <= (2 * n - 1 if model == "endo" else 3 * n) else "all"
    return [("discretization.elements", iv(n)), ("discretization.modes", Value(str(k), k, True))]


@st.composite
def verb_options(draw, verb):
    o = []
    if verb == "modes":
        hub = draw(st.sampled_from([None, "locked", "free"]))
        if hub:
            o += ["--hub", hub]
        count = draw(st.one_of(st.none(), st.integers(1, 20), st.sampled_from([100000, 0])))
        if count is not None:
            o += ["--count", str(count)]
        if draw(st.booleans()):
            o.append("--exact")
        method = draw(st.sampled_from([None, None, "auto", "dense", "lanczos"]))
        if method:
            o += ["--method", method]
        if draw(often(0.2)):
            o += ["--shapes", "shapes.csv", "--stations", str(draw(st.integers(2, 50)))]
    elif verb == "spectrum":
        count = draw(st.one_of(st.none(), st.none(), st.integers(1, 20), st.just(0)))
        if count is not None:
            o += ["--count", str(count)]
        if draw(often(0.25)):
            o.append("--exact")
            w = draw(st.one_of(st.none(), st.none(), scaled(500.0, 1).map(fmt),
                               st.sampled_from(["1", "1e-300", "0", "-1", "nan", "inf"])))
            if w is not None:
                o += ["--frequency", w]
    elif verb == "reference":
        w = draw(st.one_of(st.none(), st.none(), st.none(), scaled(1000.0, 1).map(fmt),
                           st.sampled_from(["1", "1e-300", "0", "nan"])))
        if w is not None:
            o += ["--frequency", w]
    if verb in ("modes", "spectrum", "equilibrium") and draw(often(0.8)):
        o += ["--format", "json"]
    return o


@st.composite
def cases(draw, verbs=tuple(VERBS)):
    """Any verb on a shipped config with up to four keys overridden, anywhere in (and outside)
    their documented ranges, by --set or in the file; sometimes a section nulled, or a key of
    another model."""
    base = draw(st.sampled_from(ALL_BASES))
    model = model_of(base)
    verb = draw(st.sampled_from(list(verbs)))
    sets = {}
    if draw(often(0.8)):
        sets.update(draw(small_model(model)))
    if verb in ("run", "reference") and draw(often(0.9)):
        sets["solver.t_end"] = iv(draw(st.sampled_from([0.01, 0.05, 0.2])))
    keys = draw(st.lists(st.sampled_from(sorted(SCHEMA[model])), max_size=4, unique=True))
    edits = {}
    for k in keys:
        v = draw(SCHEMA[model][k])
        (edits if draw(often(0.2)) else sets)[k] = v
    if draw(often(0.05)):  # a whole section null in the file (must be refused, as --set refuses it)
        section = draw(st.sampled_from(["slider", "motor", "tip_body", "contact", "controller", "sensors",
                                        "damping", "output", "initial", "model", "output.field"]))
        edits[section] = draw(st.sampled_from(NULLS))
    foreign = sorted({k for m in SCHEMA for k in SCHEMA[m]} - set(SCHEMA[model]))
    if foreign and draw(often(0.05)):  # a key of another model: unknown here, must be refused
        k = draw(st.sampled_from(foreign))
        v = draw(next(SCHEMA[m][k] for m in SCHEMA if k in SCHEMA[m]))
        sets[k] = Value(v.text, v.py, False)
    for k in edits:
        sets.pop(k, None)
    return Case(verb, base, sets=tuple(sets.items()), edits=tuple(edits.items()),
                options=tuple(draw(verb_options(verb))), quiet=draw(often(0.7)), outputs=draw(often(0.85)))


def in_range(strategy):
    return strategy.filter(lambda v: v.in_range is True)


PHYSICAL = {  # keys that change the physics, drawn within the documented range only
    "morita2002": ["arm.mass_per_length", "arm.bending_stiffness", "arm.torsional_stiffness", "motor.inertia",
                   "tip_body.mass", "tip_body.contact_offset", "controller.kp", "controller.kd", "controller.ks"],
    "endo": ["arm.mass_per_length", "arm.youngs_modulus", "arm.shear_modulus", "slider.mass", "motor.inertia",
             "tip_body.mass", "controller.k3", "controller.k4", "controller.k7", "controller.k8"],
    "arm": ["arm.mass_per_length", "arm.bending_stiffness", "motor.inertia", "tip_body.mass", "controller.kp",
            "controller.kd"],
}


@st.composite
def physical(draw, model, decades=1, max_keys=2, extreme=0.0):
    """Up to max_keys physical keys: ("scale", u), the shipped value x 10^u with |u| ≤ decades, or
    (with probability `extreme`) any value the documented range allows."""
    out = {}
    for k in draw(st.lists(st.sampled_from(PHYSICAL[model]), max_size=max_keys, unique=True)):
        out[k] = draw(in_range(SCHEMA[model][k])) if draw(often(extreme)) else ("scale", draw(st.floats(-decades, decades)))
    return out


def resolve(case_base, extra):
    """("scale", u) entries become the base config's value x 10^u (keys the base lacks are left out)."""
    cfg = oracle.effective(Case("validate", case_base))
    out = {}
    for k, v in extra.items():
        if isinstance(v, tuple):
            x = get(cfg, k)
            if not isinstance(x, (int, float)):
                continue
            x = float(x) * 10.0 ** v[1]
            out[k] = Value(fmt(x), x, True)
        else:
            out[k] = v
    return out


SETTLE_BASES = ["data/morita2002/pds_step.yaml", "data/morita2002/pd_step.yaml", "data/endo/step.yaml",
                "data/arm/morita_pds_step.yaml", "data/arm/endo_step.yaml"]


@st.composite
def settle_cases(draw):
    """A damped closed loop (Rayleigh α or β, or modal damping) with perturbed parameters."""
    base = draw(st.sampled_from(SETTLE_BASES))
    model = model_of(base)
    sets = dict(draw(small_model(model)))
    kind = draw(st.sampled_from(["alpha", "beta", "modal"]))
    if kind == "alpha":
        sets["damping.rayleigh.alpha"] = draw(st.one_of(scaled(1.0, 2).map(lambda x: Value(fmt(x), x, True)),
                                                        in_range(nonnegative(1.0))))
    elif kind == "beta":
        beta = 1e-4 if model != "endo" else 1e-6
        sets["damping.rayleigh.beta"] = draw(st.one_of(scaled(beta, 1).map(lambda x: Value(fmt(x), x, True)),
                                                       in_range(nonnegative(beta))))
    else:
        sets["discretization.modes"] = iv(4)
        sets["damping.modal_ratio"] = draw(st.floats(0.005, 0.5).map(lambda x: Value(fmt(x), x, True)))
    sets.update(resolve(base, draw(physical(model))))
    if draw(often(0.3)):
        f = draw(scaled(2.0 if model != "endo" else 100.0, 1))
        sets["contact.desired_force"] = Value(fmt(f), f, True)
    return Case("run", base, sets=tuple(sets.items()))


def short_run(draw, t_ends):
    """A shipped config, made small and short: (base, model, sets)."""
    base = draw(st.sampled_from(ALL_BASES))
    model = model_of(base)
    sets = dict(draw(small_model(model)))
    sets["solver.t_end"] = iv(draw(st.sampled_from(t_ends)))
    return base, model, sets


@st.composite
def bandwidth_cases(draw):
    """A short run at a drawn force-filter bandwidth (the whole documented range "> 0")."""
    base, model, sets = short_run(draw, [0.05, 0.2])
    if draw(often(0.3)):
        sets["solver.method"] = Value("ida", "ida", True)
    sets.update(resolve(base, draw(physical(model, max_keys=1))))
    sets["sensors.force_filter_bandwidth"] = draw(in_range(positive(200.0)))
    return Case("run", base, sets=tuple(sets.items()))


@st.composite
def method_cases(draw):
    """The same linear loop by exact propagation and by IDA at tight tolerances."""
    base, model, sets = short_run(draw, [0.02, 0.1])
    sets.update(resolve(base, draw(physical(model, decades=2, extreme=0.2))))
    if draw(often(0.3)):
        a = draw(in_range(nonnegative(1.0)))
        sets["damping.rayleigh.alpha"] = a
    return Case("run", base, sets=tuple(sets.items()))


REFERENCE_BASES = ["data/morita2002/pds_step.yaml", "data/morita2002/pd_step.yaml",
                   "data/morita2002/pd_disturbance.yaml", "data/endo/step.yaml", "data/arm/morita_pds_step.yaml",
                   "data/arm/endo_step.yaml"]


@st.composite
def reference_cases(draw):
    """The continuum reference of a (perturbed) shipped loop, sometimes unstable or damped."""
    base = draw(st.sampled_from(REFERENCE_BASES))
    model = model_of(base)
    sets = {"solver.t_end": iv(draw(st.sampled_from([0.1, 0.5, 2.0])))}
    sets.update(resolve(base, draw(physical(model, max_keys=1))))
    if draw(often(0.3)):
        beta = 1e-4 if model != "endo" else 1e-6
        b = draw(scaled(beta, 2))
        sets["damping.rayleigh.beta"] = Value(fmt(b), b, True)
    if model != "endo" and draw(often(0.2)):
        sets["controller.allow_unproven_gains"] = Value("true", True, True)
        sets["controller.ks"] = Value("-3", -3.0, True)
    options = []
    if draw(often(0.3)):
        options += ["--frequency", fmt(draw(scaled(1000.0, 1.5)))]
    return Case("reference", base, sets=tuple(sets.items()), options=tuple(options), quiet=False)


# -- judging --------------------------------------------------------------------------------

class Session:
    def __init__(self, runner, stop_first=False, log=None, budget=None):
        self.runner = runner
        self.stop_first = stop_first
        self.log = open(log, "a") if log else None
        self.deadline = time.monotonic() + budget if budget else None
        self.failures = []
        self.verbose = False
        self.seen = set()
        self.examples = collections.Counter()
        self.skipped = collections.Counter()

    def over_budget(self):
        return self.deadline is not None and time.monotonic() > self.deadline

    def record(self, prop, fails, case=None):
        self.examples[prop] += 1
        if self.verbose and case is not None:
            print(f"  {prop}: {case.verb} {case.base} " + " ".join(f"{k}={v.text}" for k, v in case.sets) +
                  (" [file] " + " ".join(f"{k}={v.text}" for k, v in case.edits) if case.edits else "") +
                  " " + " ".join(case.options) + f" -> exit {self.runner.last.rc if self.runner.last else '-'}, "
                  f"{len(fails)} failures", flush=True)
        for f in fails:
            self.failures.append((prop, f))
            print(f"FAIL {prop}: " + f.render(self.runner.flexsim), flush=True)
            if self.log:
                r = f.result
                self.log.write(json.dumps({"property": prop, "kind": f.kind, "detail": f.detail,
                                           "rc": r.rc if r else None, "message": (r.stderr.strip()[:500] if r else ""),
                                           "rerun": r.reproducer(self.runner.flexsim) if r else ""}) + "\n")
                self.log.flush()
        self.runner.cleanup()
        if fails and self.stop_first:
            raise AssertionError("\n".join(f.render(self.runner.flexsim) for f in fails))


def validated(session, case):
    """validate first: its verdict, its estimate, and the limits the verb then gets."""
    v = session.runner.run(case, "validate")
    fails = oracle.contract(oracle.copy_case(case, verb="validate", options=()), v, oracle.out_of_range(case))
    if v.rc == 0 and "valid" not in v.stdout:
        fails.append(Failure("validate-output", "validate exit 0 without saying valid", v))
    est = oracle.parse_estimate(v.stdout) if v.rc == 0 else {}
    memory = (est["memory_mb"] * oracle.MEMORY_FACTOR + oracle.MEMORY_MARGIN_MB if "memory_mb" in est
              else oracle.DEFAULT_MEMORY_MB)
    timeout = max(Limits.verb_s, 3 * est["seconds"] + 10) if "seconds" in est else Limits.verb_s
    return v, est, memory, timeout, fails


def judge_contract(session, case):
    v, est, memory, timeout, fails = validated(session, case)
    if case.verb == "validate" or v.timed_out:
        return fails
    if est.get("csv_mb", 0) > oracle.LARGEST_TRACE_MB and case.verb == "run":
        session.skipped["trace too big for this harness"] += 1
        return fails
    r = session.runner.run(case, memory_mb=memory, timeout_s=timeout)
    fails += oracle.contract(case, r, oracle.out_of_range(case))
    if r.timed_out or r.rc < 0:
        return fails
    cfg = oracle.effective(case)
    if case.verb == "run":
        if v.rc == 0 and r.rc == 2:
            fails.append(Failure("refused-after-validate", "validate said valid, run refused", r))
        if v.rc == 2 and r.rc in (0, 3):
            fails.append(Failure("validate-refuses-run-accepts", f"validate refused ({v.stderr.strip()[:200]}), "
                                 f"run exit {r.rc}", r))
        if r.rc == 0:
            fails += checks.run_trace(case, r, cfg, est)
        elif r.rc == 3:
            fails += checks.run_failed(case, r)
    elif r.rc == 0:
        fails += {"modes": checks.modes_output, "spectrum": checks.spectrum_output,
                  "equilibrium": checks.equilibrium_output,
                  "reference": checks.reference_trace}[case.verb](case, r, cfg)
    return fails


def spectrum_of(session, case):
    c = oracle.copy_case(case, verb="spectrum", options=("--format", "json"))
    r = session.runner.run(c)
    data = load_json(r, "spectrum")[0] if r.rc == 0 else None
    return r, c, data


def judge_settle(session, case):
    """A damped loop's trace ends on the static balance: contact_force (and θ, s) at the values of
    `equilibrium` (model: arm: contact.desired_force) once the slowest mode has decayed by e^-30."""
    r, c, data = spectrum_of(session, case)
    cfg = oracle.effective(case)
    fails = oracle.contract(c, r, oracle.out_of_range(case))
    if data is None:
        return fails
    fails += checks.spectrum_output(c, r, cfg)
    sigma = data["spectral_abscissa"]
    if not sigma < -1e-6 or 30.0 / -sigma > 1e4:
        session.skipped["settle: loop does not decay within 1e4 s"] += 1
        return fails
    t_end = 30.0 / -sigma
    want = {}
    if model_of(case.base) != "arm":
        e = session.runner.run(oracle.copy_case(case, verb="equilibrium", options=("--format", "json")))
        eq = load_json(e, "equilibrium")[0] if e.rc == 0 else None
        if eq is None:
            return fails + oracle.contract(oracle.copy_case(case, verb="equilibrium"), e)
        for name, key in (("contact_force", "contact_force_d"), ("theta", "theta_d"), ("s", "s_d")):
            if key in eq.get("fe", {}):
                want[name] = eq["fe"][key]
    else:
        want["contact_force"] = get(cfg, "contact.desired_force")
    run = oracle.copy_case(case, sets=case.sets + (("solver.t_end", Value(fmt(t_end), t_end, True)),
                                                   ("output.interval", Value(fmt(t_end / 200), t_end / 200, True))))
    v, est, memory, timeout, vf = validated(session, run)
    r = session.runner.run(run, memory_mb=memory, timeout_s=timeout)
    fails += vf + oracle.contract(run, r)
    if r.rc != 0:
        return fails
    h, rows = read_csv(os.path.join(r.work, "out.csv"))
    for name, target in want.items():
        x = column(h, rows, name)
        if x is None or not isinstance(target, (int, float)):
            continue
        tol = 1e-5 * abs(target) + 1e-8 * span(x) + 1e-300
        if abs(x[-1] - target) > tol:
            fails.append(Failure("settle", f"{name} ends at {x[-1]!r}, the static balance is {target!r} "
                                 f"(spectral abscissa {sigma:.4g} 1/s, t_end = {t_end:.4g} s = 30 decay times)", r))
    return fails


def judge_bandwidth(session, case):
    """sensors.force_filter_bandwidth is an output-only instrument: no other column changes."""
    r = session.runner.run(case)
    fails = oracle.contract(case, r, oracle.out_of_range(case))
    if r.rc != 0:
        return fails
    default = oracle.copy_case(case, sets=tuple((k, v) for k, v in case.sets
                                                if k != "sensors.force_filter_bandwidth"))
    r0 = session.runner.run(default)
    if r0.rc != 0:
        return fails
    h, rows = read_csv(os.path.join(r.work, "out.csv"))
    h0, rows0 = read_csv(os.path.join(r0.work, "out.csv"))
    # exact propagation: round-off; IDA: its error control sees the filter states too
    ida = get(oracle.effective(case), "solver.method") == "ida"
    rtol = get(oracle.effective(case), "solver.rtol", 1e-6)
    rtol = rtol if checks.number(rtol) else 1e-6
    diff = (checks.motion_difference(h, rows, h0, rows0, 1e3 * rtol, checks.STATE_COLUMNS) if ida
            else checks.motion_difference(h, rows, h0, rows0, 1e-6))
    if diff:
        fails.append(Failure("filter-changes-motion", f"{diff[0]} differs by {diff[1]:.3g} (of {diff[2]:.3g}) from "
                             "the run at the default bandwidth", r))
    return fails


def judge_methods(session, case):
    """Exact propagation and IDA (rtol 1e-10) agree on every state column."""
    ex = oracle.copy_case(case, sets=case.sets + (("solver.method", Value("exact", "exact", True)),))
    ida = oracle.copy_case(case, sets=case.sets + (("solver.method", Value("ida", "ida", True)),
                                                   ("solver.rtol", Value("1e-10", 1e-10, True)),
                                                   ("solver.atol", Value("1e-12", 1e-12, True))))
    a = session.runner.run(ex)
    fails = oracle.contract(ex, a, oracle.out_of_range(case))
    if a.rc != 0:
        return fails
    b = session.runner.run(ida)
    fails += oracle.contract(ida, b, oracle.out_of_range(case))
    if b.rc != 0:
        return fails
    ha, ra = read_csv(os.path.join(a.work, "out.csv"))
    hb, rb = read_csv(os.path.join(b.work, "out.csv"))
    diff = checks.motion_difference(ha, ra, hb, rb, 1e-5, checks.STATE_COLUMNS)
    if diff:
        fails.append(Failure("exact-vs-ida", f"{diff[0]}: exact and IDA (rtol 1e-10) differ by {diff[1]:.3g} "
                             f"(of {diff[2]:.3g})", a))
    return fails


def judge_reference(session, case):
    """The continuum reference: starts where the FE run starts, follows it (N ≥ 16), and its pole
    search covers the FE closed-loop poles below its frequency."""
    v, est, memory, timeout, fails = validated(session, case)
    r = session.runner.run(case, memory_mb=memory, timeout_s=timeout)
    fails += oracle.contract(case, r, oracle.out_of_range(case))
    if r.rc != 0:
        return fails
    cfg = oracle.effective(case)
    fails += checks.reference_trace(case, r, cfg)
    h, rows = read_csv(os.path.join(r.work, "out.csv"))
    run = oracle.copy_case(case, verb="run", options=(), quiet=True)
    rr = session.runner.run(run, memory_mb=memory, timeout_s=timeout)
    name = "out.csv" if rr.rc == 0 else "out.partial.csv" if rr.rc == 3 else None
    if name and os.path.exists(os.path.join(rr.work, name)):
        hr, rowsr = read_csv(os.path.join(rr.work, name))
        n = checks.elements(cfg) or 0
        for col in ("theta", "s"):
            x, e, y = column(h, rows, col), column(h, rows, col + "_error"), column(hr, rowsr, col)
            if x is None or y is None:
                continue
            scale = max(span(x[:len(y)]), span(y), 1e-300)
            for k in range(min(len(x), len(y))):
                tol = (1e-6 if k == 0 else 1e-3 if n >= 16 else None)
                if tol is None:
                    break
                if abs(x[k] - y[k]) > tol * scale + 10 * e[k]:
                    fails.append(Failure("reference-vs-run", f"{col}({rows[k][0]:g}) = {x[k]:.6g} in the reference, "
                                         f"{y[k]:.6g} in the FE run (N = {n}; error estimate {e[k]:.3g})", r))
                    break
            if len(y) < len(x) and span(x) < 10 * span(y) and rr.rc == 3:
                fails.append(Failure("reference-vs-run", f"the FE run fails at t = {rowsr[-1][0]:g} "
                                     f"(|{col}| = {span(y):.3g}) while the reference stays bounded ({span(x):.3g})", r))
    m = checks.RECTANGLE.search(r.stdout)
    s, c, data = spectrum_of(session, case)
    if m and data:
        rect = (float(m.group(1)), float(m.group(2)), float(m.group(4)))
        bandwidth = get(cfg, "sensors.force_filter_bandwidth", 200.0)
        missed = checks.rectangle_misses(data["eigenvalues"], rect, bandwidth if checks.number(bandwidth) else 200.0)
        if missed:
            fails.append(Failure("reference-misses-poles", f"FE closed-loop poles {missed[:3]} lie outside the "
                                 f"reference's search rectangle re [{rect[0]:g}, {rect[1]:g}], |im| ≤ {rect[2]:g}", r))
    return fails


PROPERTIES = {
    "contract": (cases, judge_contract),
    "settles": (settle_cases, judge_settle),
    "filter-is-output-only": (bandwidth_cases, judge_bandwidth),
    "exact-equals-ida": (method_cases, judge_methods),
    "reference": (reference_cases, judge_reference),
}
QUICK = {"contract": 120, "settles": 8, "filter-is-output-only": 8, "exact-equals-ida": 8}


def run_property(session, name, examples, seed):
    strategy, judge = PROPERTIES[name]
    phases = [Phase.explicit, Phase.generate] + ([Phase.shrink] if session.stop_first else [])

    @settings(max_examples=examples, derandomize=seed is None, database=None, deadline=None, phases=phases,
              suppress_health_check=list(HealthCheck), print_blob=False)
    @given(strategy())
    def test(case):
        key = (name, case.verb, case.base, tuple((k, v.text) for k, v in case.sets),
               tuple((k, v.text) for k, v in case.edits), case.options, case.quiet)
        if session.over_budget() or key in session.seen:  # hypothesis repeats simple examples
            return
        session.seen.add(key)
        session.record(name, judge(session, case), case)

    if seed is not None:
        test = hypothesis.seed(seed)(test)
    test()


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("flexsim", help="the flexsim binary")
    p.add_argument("--quick", action="store_true", help="the ctest subset: the fast regressions and a few "
                   "examples of each property (about a minute)")
    p.add_argument("--examples", type=int, default=200, help="examples per property (default 200)")
    p.add_argument("--properties", default="all", help="all, none, or comma-separated: " + ", ".join(PROPERTIES))
    p.add_argument("--regressions", choices=["fast", "slow", "all", "none"], default="all")
    p.add_argument("--only", help="run only the regression cases whose id starts with this")
    p.add_argument("--seed", type=int, help="another reproducible draw (default: derandomized)")
    p.add_argument("--budget", type=float, help="stop drawing new examples after this many seconds")
    p.add_argument("--timeout", type=float, help=f"seconds a verb may run (default {Limits.verb_s:g})")
    p.add_argument("--sanitized", action="store_true", help="a sanitizer build: no memory limit, 10x the times")
    p.add_argument("--stop-first", action="store_true", help="stop at the first failure and shrink it")
    p.add_argument("--log", help="append each failure as a JSON line to this file")
    p.add_argument("--keep", action="store_true", help="keep the work folders")
    p.add_argument("--verbose", action="store_true", help="print every example drawn")
    a = p.parse_args()
    # The quick run's cases take under 2 s each alone; 60 s per verb (the default) leaves room for a
    # loaded CI machine and still catches a hang.
    Limits.configure(verb_s=a.timeout, sanitized=a.sanitized)
    runner = oracle.Runner(a.flexsim, keep=a.keep)
    start = time.monotonic()
    session = Session(runner, a.stop_first, a.log)
    session.verbose = a.verbose

    regs = [r for r in regressions.REGRESSIONS if (a.regressions == "all" or (a.regressions == "fast") != r.slow)
            and a.regressions != "none" and (not a.only or r.id.startswith(a.only))]
    if a.quick and a.regressions == "all":
        regs = [r for r in regs if not r.slow]
    for reg in regs:
        t0 = time.monotonic()
        fails = regressions.run_regression(reg, runner)
        print(f"{'FAIL' if fails else 'ok  '} {reg.id} ({time.monotonic() - t0:.1f} s)", flush=True)
        session.record("regression", fails)

    names = (list(PROPERTIES) if a.properties == "all" else [] if a.properties == "none"
             else a.properties.split(","))
    if a.quick and a.properties == "all":
        names = list(QUICK)
    # --quick draws a fixed number of examples (QUICK), the same on every machine; --budget
    # stops drawing after that many seconds instead, for campaigns.
    budget = a.budget
    # Each property gets a slice of what is left (contract, the largest, last: it gets what the
    # others did not use).
    names = sorted(names, key=lambda name: name == "contract")
    shares = {name: QUICK.get(name, 2) ** 0.5 for name in names}
    end = time.monotonic() + budget if budget else None
    for i, name in enumerate(names if not a.only else []):
        n = QUICK.get(name, 2) if a.quick else a.examples
        t0 = time.monotonic()
        left = sum(shares[m] for m in names[i:])
        session.deadline = t0 + (end - t0) * shares[name] / left if budget else None
        run_property(session, name, n, a.seed)
        print(f"property {name}: {session.examples[name]} examples in {time.monotonic() - t0:.1f} s", flush=True)

    print(f"\n{sum(session.examples.values())} examples and regression cases in {time.monotonic() - start:.0f} s"
          + "".join(f"; skipped {n} ({why})" for why, n in session.skipped.items()))
    if not session.failures:
        print("all passed")
        return 0
    groups = collections.defaultdict(list)
    for prop, f in session.failures:
        groups[(prop, f.kind)].append(f)
    print(f"{len(session.failures)} failures in {len(groups)} classes:")
    for (prop, kind), fs in sorted(groups.items(), key=lambda g: -len(g[1])):
        shortest = min(fs, key=lambda f: len(f.result.reproducer(runner.flexsim)) if f.result else 0)
        print(f"\n== {prop} / {kind}: {len(fs)}\n" + shortest.render(runner.flexsim))
    return 1


if __name__ == "__main__":
    sys.exit(main())
