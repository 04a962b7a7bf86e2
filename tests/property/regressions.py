"""The hostile probe's reproducers (shared/reports/hostile-probe-c63261f.md, cases W*, C*, H*, F*,
M*, D* that are one command) as fixed cases, each with the behaviour issue 17 demands -- not
today's behaviour. On the code the probe ran they fail; each passes once its defect is fixed.

A case runs one flexsim command (the generic contract of oracle.contract applies too: never
exit 1, a signal, "internal error"; a refusal names a key) and then its own `expect`, which
returns what is wrong (an empty list passes). `slow` cases (the continuum verbs, big models)
are left out of the quick ctest subset.
"""

from dataclasses import dataclass
import math
import os
import re
import subprocess

from oracle import (FILE_SIZE_LIMIT_MB, Case, Failure, Limits, Result, column, contract, execute, load_json,
                    read_csv, span, write_config)
from schema import DELETE, ROOT, Value
import checks

PDS = "data/morita2002/pds_step.yaml"
ARM_PDS = "data/arm/morita_pds_step.yaml"
ARM_ENDO = "data/arm/endo_step.yaml"
ARM_PRESCRIBED = "data/arm/morita_prescribed_rotation.yaml"
ENDO = "data/endo/step.yaml"
ENDO_PRESCRIBED = "data/endo/prescribed_rotation.yaml"
UNPROVEN = ("controller.allow_unproven_gains=true",)


@dataclass
class Reg:
    id: str
    demand: str                 # what the issue demands, in words
    verb: str
    base: str
    sets: tuple = ()            # "key=value" strings
    options: tuple = ()
    edits: tuple = ()           # ((key, text or DELETE), ...) written into a copy of the config
    text: object = None         # a function () -> the whole config's text
    memory_mb: float = 4000     # ulimit -v (COMMON.md's probing limit unless the case says less)
    timeout_s: float = 60
    cpu_s: float = None         # the most CPU seconds the command may take (an up-front refusal)
    fsize: int = None           # RLIMIT_FSIZE in bytes (ulimit -f)
    setup: object = None        # function (work folder) -> None
    stdout: str = None          # "append:NAME" (stdout appended to a file), "stderr-append:NAME", "closed"
    expect: object = None       # function (Result, Context) -> [problems]
    slow: bool = False
    argv: object = None         # function (flexsim, config) -> argv, for a command flexsim is only part of


class Context:
    """What an expectation may use: a second flexsim command on the same machine, unlimited but
    for a timeout."""

    def __init__(self, runner):
        self.runner = runner

    def flexsim(self, verb, base, sets=(), options=()):
        case = Case(verb, base, sets=tuple((k, Value(v, None, None)) for k, v in _split(sets)),
                    options=tuple(o for o in options if o != "-q"))
        return self.runner.run(case, timeout_s=max(Limits.verb_s, 120), memory_mb=4000)

    def trace(self, verb, base, sets=(), options=()):
        r = self.flexsim(verb, base, sets, options)
        path = os.path.join(r.work, "out.csv")
        return read_csv(path) if r.rc == 0 and os.path.exists(path) else (None, None)


def _split(sets):
    return [tuple(s.split("=", 1)) for s in sets]


def regression_case(reg):
    return Case(reg.verb, reg.base, sets=tuple((k, Value(v, None, None)) for k, v in _split(reg.sets)),
                edits=tuple((k, Value("", DELETE, False) if v is DELETE else Value(v, None, False))
                            for k, v in reg.edits),
                options=tuple(reg.options), quiet=False, outputs=False,
                text=reg.text() if reg.text else None)


def run_regression(reg, runner):
    """Runs one case; returns [Failure] (kind "regression:<id>")."""
    case = regression_case(reg)
    d = runner.folder()
    work = os.path.join(d, "work")
    if reg.setup:
        reg.setup(work)
    before = set(os.listdir(work))
    config, text = write_config(case, d)
    if reg.argv:
        argv = reg.argv(runner.flexsim, config)
    else:
        argv = [runner.flexsim, reg.verb, config] + case.argv_tail()
    scale = 10.0 if not Limits.memory else 1.0  # sanitizer builds: 5-10x slower
    stdout = None
    sink = None
    if reg.stdout and reg.stdout.startswith("append:"):
        sink = open(os.path.join(work, reg.stdout.split(":", 1)[1]), "ab")
        stdout = sink
    rc, out, err, wall, cpu, timed_out, raw = _execute(argv, work, reg, scale, stdout)
    if sink:
        sink.close()
    r = Result(argv, rc, out, err, wall, cpu, timed_out, work, config, text,
               reg.memory_mb if Limits.memory else None, reg.timeout_s * scale, sorted(set(os.listdir(work)) - before),
               raw)
    problems = []
    if timed_out:
        problems.append(f"ran past {reg.timeout_s * scale:g} s")
    if reg.cpu_s is not None and cpu > reg.cpu_s * scale:
        problems.append(f"took {cpu:.2f} CPU seconds (the issue demands an answer within {reg.cpu_s * scale:g})")
    generic = [] if timed_out else contract(case, r)
    if not timed_out and reg.expect:
        problems += reg.expect(r, Context(runner))
    if any(p.startswith("exit") for p in problems):  # the generic exit-code finding says the same
        generic = [g for g in generic if g.kind not in ("exit-1", "out-of-memory", "exit-code", "signal")]
    failures = [Failure(f"regression:{reg.id}", f"{p} -- {reg.demand}", r) for p in problems]
    failures += [Failure(f"regression:{reg.id}", f"{g.kind}: {g.detail} -- {reg.demand}", r) for g in generic]
    return failures


def _execute(argv, work, reg, scale, stdout):
    if reg.stdout == "closed":
        # A reader that has gone away: the pipe's read end is closed before flexsim writes.
        r, w = os.pipe()
        os.close(r)
        try:
            return execute(argv, work, reg.timeout_s * scale, reg.memory_mb, file_mb=None, stdout=w)
        finally:
            os.close(w)
    if reg.stdout and reg.stdout.startswith("stderr-append:"):
        path = os.path.join(work, reg.stdout.split(":", 1)[1])
        with open(path, "ab") as sink:
            p = subprocess.run(argv, cwd=work, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=sink,
                               timeout=reg.timeout_s * scale)
        return p.returncode, p.stdout.decode("utf-8", "backslashreplace"), "", 0.0, 0.0, False, p.stdout
    fsize_mb = reg.fsize / (1024.0 * 1024.0) if reg.fsize else FILE_SIZE_LIMIT_MB
    return execute(argv, work, reg.timeout_s * scale, reg.memory_mb, file_mb=fsize_mb, stdout=stdout)


# -- expectations ---------------------------------------------------------------------------

def rc_in(*codes):
    def expect(r, ctx):
        return [] if r.rc in codes else [f"exit {r.rc}, expected {' or '.join(map(str, codes))}"]
    return expect


def refused(*keys, location=False):
    """exit 2 naming one of the keys (and, with location, a file:line:column)."""
    def expect(r, ctx):
        if r.rc != 2:
            return [f"exit {r.rc}, expected 2 naming {' or '.join(keys)}"]
        p = []
        if keys and not any(k in r.stderr for k in keys):
            p.append(f"the refusal does not name {' or '.join(keys)}")
        if location and not checks_location(r.stderr):
            p.append("the refusal gives no file:line:column")
        return p
    return expect


def checks_location(msg):
    return re.search(r":[0-9]+:[0-9]+", msg) is not None


def runs_or_refused(*keys):
    """exit 0 (passing the contract), or exit 2 naming one of the keys; after a validate that
    passes, a short run must keep that promise."""
    def expect(r, ctx):
        if r.rc == 2:
            return refused(*keys)(r, ctx)
        if r.rc != 0:
            return [f"exit {r.rc}, expected 0 or 2 naming {' or '.join(keys)}"]
        if r.argv[1] == "validate":
            base = _base_of(r)
            sets = _sets_of(r) + ["solver.t_end=0.01"]
            run = ctx.flexsim("run", base, sets)
            if run.rc not in (0, 2) or (run.rc == 2 and not any(k in run.stderr for k in keys)):
                return [f"validate says valid, then run exits {run.rc}: {run.stderr.strip()[:300]}"]
        return []
    return expect


def _base_of(r):
    return os.path.relpath(r.config, ROOT) if r.config_text is None else r.config


def _sets_of(r):
    a = r.argv
    return [a[i + 1] for i in range(len(a) - 1) if a[i] == "--set"]


def message_lacks(*words):
    def expect(r, ctx):
        return [f"the message says {w!r}, which points the wrong way" for w in words
                if r.rc != 0 and w.lower() in (r.stderr + r.stdout).lower()]
    return expect


def all_of(*expects):
    def expect(r, ctx):
        return [p for e in expects for p in e(r, ctx)]
    return expect


def json_of(r):
    data, bad = load_json(r, r.argv[1])
    return data, ([bad.detail] if bad else [])


def trace_of(r, name="out.csv"):
    path = os.path.join(r.work, name)
    return read_csv(path) if os.path.exists(path) else (None, None)


def on_json(*passing):
    """An expectation on the JSON an exit-0 verb printed (the exit codes `passing` pass):
    check(r, ctx, data)."""
    def wrap(check):
        def expect(r, ctx):
            if r.rc in passing:
                return []
            if r.rc != 0:
                return [f"exit {r.rc}"]
            data, p = json_of(r)
            return p or check(r, ctx, data)
        return expect
    return wrap


@on_json(3)
def exact_abscissa_near_fe(r, ctx, data):
    """spectrum --exact: exit 3, or a spectral abscissa within 5 % of the FE loop's (which has the
    unstable pole); never a stable-looking abscissa for a loop whose FE spectrum diverges."""
    sets = _sets_of(r)
    fe = ctx.flexsim("spectrum", _base_of(r), sets, ["--format", "json"])
    fe_data, q = json_of(fe)
    if q or fe.rc != 0:
        return [f"the FE spectrum failed: {fe.stderr.strip()[:200]}"]
    a, b = data["spectral_abscissa"], fe_data["spectral_abscissa"]
    if b > 0 and a < 0.95 * b:
        return [f"exact spectral abscissa {a:.6g} while the FE loop has a pole at re = {b:.6g}: the unstable "
                "pole was missed"]
    return []


def reference_follows_run(t_check, rel=1e-3, modes_all=False):
    """reference: exit 2 or 3 (refused, saying so), or exit 0 with θ(0) = 0 (the loop starts at
    rest) and θ at each t in t_check equal to the FE run's within rel (the FE run is itself
    accurate to ≪ rel here: docs/validation.md)."""
    def expect(r, ctx):
        if r.rc in (2, 3):
            return []
        if r.rc != 0:
            return [f"exit {r.rc}"]
        h, rows = trace_of(r)
        if h is None:
            return ["no reference trace"]
        th, err = column(h, rows, "theta"), column(h, rows, "theta_error")
        p = []
        if abs(th[0]) > 1e-9 + 10 * err[0]:
            p.append(f"theta(0) = {th[0]:.3g} rad (error estimate {err[0]:.3g}) for a loop that starts at rest")
        sets = _sets_of(r) + (["discretization.modes=all"] if modes_all else [])
        hr, rr = ctx.trace("run", _base_of(r), sets, ["-q"])
        if hr is None:
            run = ctx.flexsim("run", _base_of(r), sets, ["-q"])
            hr, rr = trace_of(run, "out.partial.csv")
        if hr is None:
            return p + ["no run trace to compare with"]
        tr, thr = column(hr, rr, "t"), column(hr, rr, "theta")
        t = column(h, rows, "t")
        for tc in t_check:
            k = min(range(len(t)), key=lambda i: abs(t[i] - tc))
            if k >= len(thr):
                # the run failed earlier (diverged): the reference must show the growth
                if span(th) < 10 * span(thr):
                    p.append(f"the FE run diverges (|theta| = {span(thr):.3g} by t = {tr[-1]:g}, then fails) while "
                             f"the reference stays at |theta| <= {span(th):.3g}")
                break
            if abs(th[k] - thr[k]) > rel * max(abs(thr[k]), span(thr) * 1e-3) + 10 * err[k]:
                p.append(f"theta({t[k]:g}) = {th[k]:.6g} in the reference, {thr[k]:.6g} in the FE run "
                         f"(error estimate {err[k]:.3g})")
        return p
    return expect


def on_trace(check):
    """An expectation on the trace of an exit-0 run (exit 2 or 3, a refusal or a failure that
    says so, passes): check(r, ctx, header, rows)."""
    def expect(r, ctx):
        if r.rc in (2, 3):
            return []
        h, rows = trace_of(r)
        if h is None:
            return [f"exit {r.rc} and no trace"]
        return check(r, ctx, h, rows)
    return expect


@on_trace
def theta0_within_estimate(r, ctx, h, rows):
    th, err = column(h, rows, "theta"), column(h, rows, "theta_error")
    if abs(th[0]) > 1e-9 + err[0]:
        return [f"theta(0) = {th[0]:.3g} rad at rest, error estimate {err[0]:.3g}: the estimate does not cover it"]
    return []


def modes_pairs_agree(tol):
    @on_json(2)
    def expect(r, ctx, data):
        top = max(data["omega"] + data["fe_omega"] + [1e-300])
        for i, (x, y) in enumerate(zip(data["omega"], data["fe_omega"])):
            if abs(x) < 1e-6 * top and abs(y) < 1e-6 * top:
                continue
            if x == 0 or abs(y / x - 1) > tol:
                return [f"mode {i + 1}: exact {x:.6g}, FE {y:.6g} rad/s: two different problems compared"]
        return []
    return expect


@on_json()
def exact_as_the_preset(r, ctx, data):
    """modes --exact on Morita's arm written as model: arm: the preset's exact roots, the FE's close to them."""
    preset, q = json_of(ctx.flexsim("modes", PDS, [], ["--exact", "--count", "3", "--format", "json"]))
    if q:
        return q
    problems = [] if data["omega"] == preset["omega"] else [f"exact {data['omega']}, the preset's {preset['omega']}"]
    return problems + modes_pairs_agree(0.01)(r, ctx)


@on_json(2)
def first_mode_right_or_warned(r, ctx, data):
    """modes at large N: refused, or warned about round-off, or mode 1 right to 1e-3."""
    ex = ctx.flexsim("modes", PDS, ["discretization.modes=all"], ["--exact", "--count", "1", "--format", "json"])
    exact = json_of(ex)[0]["omega"][0]
    w = data["omega"][0]
    warned = re.search(r"round-?off|condition|accura|unreliable|meaningless", r.stderr, re.I)
    if abs(w / exact - 1) > 1e-3 and not warned:
        return [f"mode 1 = {w:.6g} rad/s against the exact {exact:.6g} with exit 0 and no warning"]
    return []


@on_trace
def same_motion_as_default_bandwidth(r, ctx, h, rows):
    """An output-only instrument: the motion and the raw force as with the default bandwidth
    (to 1e-5: what exact propagation or IDA at its default tolerances resolve)."""
    sets = [s for s in _sets_of(r) if not s.startswith("sensors.force_filter_bandwidth")]
    h0, rows0 = ctx.trace("run", _base_of(r), sets, ["-q"])
    diff = checks.motion_difference(h, rows, h0, rows0, 1e-5)
    return [f"{diff[0]} differs from the 200 rad/s run by {diff[1]:.3g} (of {diff[2]:.3g}): the instrument "
            "changed the motion"] if diff else []


@on_json(2, 3)
def passive_spectrum(r, ctx, data):
    s, ro = data["spectral_abscissa"], data.get("roundoff", 0.0)
    if s > checks.SPECTRUM_ROUNDOFF * ro + 1e-9:
        return [f"spectral abscissa {s:.3g} 1/s (roundoff {ro:.3g}) for a passive loop the docs prove stable"]
    return []


@on_trace
def lyapunov_bounded(r, ctx, h, rows):
    """W8: exit 2/3, or a trace whose V does not rise (the loop is passive) and whose contact force
    stays within 10 x f_d."""
    p = [f.detail for f in checks.lyapunov(r, {"solver": {"method": "exact"}}, column(h, rows, "t"),
                                           column(h, rows, "lyapunov"))]
    f = column(h, rows, "contact_force")
    if span(f) > 20.0:
        p.append(f"|contact_force| reaches {span(f):.4g} N for f_d = 2 N")
    return p


@on_trace
def force_at_start_sane(r, ctx, h, rows):
    f = column(h, rows, "contact_force")
    return [f"contact_force(0) = {f[0]:.3g} N from rest"] if abs(f[0]) > 1e3 else []


def null_refused(key):
    leaf = key.split(".")[-1]
    return refused(leaf, location=True)


def motion_named(r, ctx):
    if r.rc == 0:
        return []
    first = (r.stderr.strip().splitlines() or [""])[0]
    return [] if "motor.motion" in r.stderr else [f"exit {r.rc} without naming motor.motion: {first[:200]}"]


def warned_or_refused(word):
    def expect(r, ctx):
        if r.rc == 2 and word in r.stderr:
            return []
        if r.rc == 0 and word in r.stdout + r.stderr:  # a warning, or a note beside the figures
            return []
        return [f"exit {r.rc} and {word} is not mentioned: silently ignored"]
    return expect


def linear_range_flagged(r, ctx):
    if r.rc == 2:
        return []
    if not checks.LINEAR_RANGE_NOTE.search(r.stdout + r.stderr):
        return ["the summary does not say the run left the small-deflection range"]
    return []


def log_kept(name, text):
    def expect(r, ctx):
        with open(os.path.join(r.work, name), "rb") as f:
            now = f.read()
        if not now.startswith(text):
            return [f"{name} lost its earlier lines (now starts {now[:40]!r})"]
        return [] if r.rc in (0, 2) else [f"exit {r.rc}"]
    return expect


def write(name, content, mode="w"):
    def setup(work):
        path = os.path.join(work, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if content is not None:
            with open(path, mode) as f:
                f.write(content)
    return setup


def partial_kept(r, ctx):
    with open(os.path.join(r.work, "keep.partial.csv")) as f:
        if f.read() != "rows from an earlier interrupted run\n":
            return ["keep.partial.csv (an earlier run's rows) was replaced"]
    return []


def fsize_partial(r, ctx):
    p = [] if r.rc == 3 else [f"exit {r.rc}, expected 3 (the disk-full path)"]
    if "fs.partial.csv" not in r.files:
        p.append("no fs.partial.csv")
    p += [f"{n} left behind" for n in r.files if n.endswith(".tmp")]
    return p


def long_table():
    """F9: a 60 000-point spline table (docs: 2 … 100 000 points), about 1.2 MB."""
    with open(os.path.join(ROOT, ARM_PRESCRIBED)) as f:
        text = f.read()
    n = 60000
    times = ", ".join(f"{i * 1e-4:.6g}" for i in range(n))
    values = ", ".join(f"{0.005 * (1 - math.cos(20 * i * 1e-4)):.6g}" for i in range(n))
    line = "  motion: {type: cosine_ramp, amplitude: 0.01, omega: 20}"
    assert line in text
    return text.replace(line, f"  motion: {{type: table, times: [{times}], values: [{values}]}}")


def with_complex_key():
    with open(os.path.join(ROOT, PDS)) as f:
        return f.read() + "? [a, b]\n: 1\n"


def no_raw(byte):
    def expect(r, ctx):
        return [f"raw {byte!r} echoed"] if byte in r.raw else []
    return expect


def copy_config(name, base):
    def setup(work):
        with open(os.path.join(ROOT, base)) as f, open(os.path.join(work, name), "w") as g:
            g.write(f.read())
    return setup


def M2_argv(flexsim, config):
    return ["bash", "-c", f"'{flexsim}' run <(cat '{config}') -q --set solver.t_end=0.002"]


def no_fd_named_trace(r, ctx):
    bad = [n for n in r.files if re.fullmatch(r"[0-9]+\.csv", n)]
    return [f"wrote {bad[0]} (a name taken from /dev/fd)"] if r.rc == 0 and bad else []


def field_beside_trace(r, ctx):
    if r.rc != 0:
        return [f"exit {r.rc}"]
    p = []
    if "field.csv" in r.files:
        p.append("field.csv written to the working directory")
    if not os.path.exists(os.path.join(r.work, "results", "field.csv")):
        p.append("results/field.csv (beside the trace) missing")
    return p


@on_json(2)
def s_d_agrees(r, ctx, data):
    a, b = data.get("s_d"), data.get("fe", {}).get("s_d")
    return [f"s_d = {a!r} from the closed form, {b!r} from the FE"] if a is None or b is None or abs(a - b) > 1e-9 * abs(a) else []


def no_reference_name(bad):
    def expect(r, ctx):
        return [f"wrote {bad}"] if bad in r.files else []
    return expect


def header_only_partial_message(r, ctx):
    return ["announces '0 complete rows'"] if "the 0 complete rows" in r.stderr else []


def stdout_trace_or_refused(r, ctx):
    if r.rc == 0 and r.stdout.startswith("t,"):
        return []
    if r.rc == 2 and ("-o" in r.stderr or "--output" in r.stderr) and "stdout" in r.stderr:
        return []
    return [f"exit {r.rc}: neither a trace on the pipe nor a refusal that names -o and stdout"]


def shapes_named(r, ctx):
    p = refused("--shapes")(r, ctx)
    if "(-o)" in r.stderr or "the trace" in r.stderr:
        p.append("the --shapes refusal speaks of the trace / -o")
    return p


def C2(base, n=1000000):
    return Reg(f"C2-{os.path.basename(os.path.dirname(base))}-{n}",
               "a model too big for memory is refused from the config alone: exit 2 within 1 s, under 100 MB",
               "validate", base, (f"discretization.elements={n}", "discretization.modes=all"),
               memory_mb=100, timeout_s=10, cpu_s=1.0, expect=refused("discretization.elements", "memory"))


REGRESSIONS = [
    # -- A. wrong results with exit 0 --------------------------------------------------------
    Reg("W1-spectrum-ks", "spectrum --exact finds the FE loop's unstable pole (+1.62) or fails saying so",
        "spectrum", PDS, UNPROVEN + ("controller.ks=-3",), ("--exact", "--count", "4", "--format", "json"),
        expect=exact_abscissa_near_fe, slow=True),
    Reg("W1-spectrum-kd", "spectrum --exact finds the FE loop's unstable poles (+45.5, +19.1) or fails saying so",
        "spectrum", PDS, UNPROVEN + ("controller.kd=-10",), ("--exact", "--format", "json"),
        expect=exact_abscissa_near_fe, slow=True),
    Reg("W1-reference-ks", "reference of an unstable loop contains its unstable poles (follows the diverging run) "
        "or is refused saying so", "reference", PDS, UNPROVEN + ("controller.ks=-3", "solver.t_end=3"),
        ("-o", "out.csv"), expect=reference_follows_run([0.5, 3.0]), slow=True),
    Reg("W1-reference-kd", "reference of an unstable loop follows its growth or is refused",
        "reference", PDS, UNPROVEN + ("controller.kd=-10", "solver.t_end=1"), ("-o", "out.csv"),
        expect=reference_follows_run([0.1, 1.0]), slow=True),
    Reg("W2-beta-1e-2", "reference with beta = 1e-2 starts at rest and matches the FE run (poles outside the "
        "rectangle counted), or exit 3", "reference", PDS, ("damping.rayleigh.beta=1e-2", "solver.t_end=2"),
        ("-o", "out.csv"), expect=reference_follows_run([0.01, 0.1, 2.0], modes_all=True), slow=True),
    Reg("W2-beta-3e-3", "reference with beta = 3e-3 starts at rest and matches the FE run, or exit 3",
        "reference", PDS, ("damping.rayleigh.beta=3e-3", "solver.t_end=1"), ("-o", "out.csv"),
        expect=reference_follows_run([0.01, 1.0], modes_all=True), slow=True),
    Reg("W3-frequency-1", "a truncated reference's error estimate covers its error (theta(0) = 0 at rest), or exit 3",
        "reference", PDS, ("solver.t_end=1",), ("-o", "out.csv", "--frequency", "1"),
        expect=theta0_within_estimate, slow=True),
    Reg("W3-frequency-1e-300", "as W3-frequency-1", "reference", PDS, ("solver.t_end=1",),
        ("-o", "out.csv", "--frequency", "1e-300"), expect=theta0_within_estimate, slow=True),
    Reg("W4-prescribed-free", "modes --hub free --exact compares like with like (or refuses a locked/prescribed hub)",
        "modes", ENDO_PRESCRIBED, (), ("--hub", "free", "--exact", "--count", "2", "--format", "json"),
        expect=modes_pairs_agree(0.01)),
    Reg("W4-slider-locked", "as W4-prescribed-free, with only the slider locked", "modes", ENDO,
        ("slider.drive=locked", "controller={type: none}"), ("--hub", "free", "--exact", "--count", "2", "--format",
                                                             "json"), expect=modes_pairs_agree(0.01)),
    Reg("W5-modes-50000", "modes at N = 50 000: refused or warned where round-off spoils the figures",
        "modes", PDS, ("discretization.modes=all", "discretization.elements=50000"),
        ("--count", "3", "--format", "json"), expect=first_mode_right_or_warned, slow=True),
    Reg("W5-modes-200000", "as W5-modes-50000 at N = 200 000", "modes", PDS,
        ("discretization.modes=all", "discretization.elements=200000"), ("--count", "3", "--format", "json"),
        expect=first_mode_right_or_warned, slow=True),
    Reg("W6-bandwidth-1e8", "the force filter (output only) does not change the motion, or the run is refused",
        "run", ARM_PDS, ("sensors.force_filter_bandwidth=1e8", "solver.t_end=0.2"), ("-o", "out.csv", "-q"),
        expect=same_motion_as_default_bandwidth),
    Reg("W6-bandwidth-1e10", "as W6-bandwidth-1e8", "run", ARM_PDS,
        ("sensors.force_filter_bandwidth=1e10", "solver.t_end=0.2"), ("-o", "out.csv", "-q"),
        expect=same_motion_as_default_bandwidth),
    Reg("W6-bandwidth-1e6", "as W6-bandwidth-1e8", "run", ARM_PDS,
        ("sensors.force_filter_bandwidth=1e6", "solver.t_end=0.2"), ("-o", "out.csv", "-q"),
        expect=same_motion_as_default_bandwidth),
    Reg("W7-kGA-overflow", "kappa G A overflowing is refused as if shear_stiffness: .inf were given",
        "run", ARM_ENDO, ("solver.t_end=0.1", "arm.shear_modulus=1e200", "arm.area=1e200"), ("-o", "out.csv", "-q"),
        expect=refused("arm.shear_modulus", "arm.area", "arm.shear_coefficient", "shear")),
    Reg("W7-EI-overflow", "E I overflowing is refused naming the keys", "validate", ARM_ENDO,
        ("arm.youngs_modulus=1e200", "arm.second_moment_of_area=1e200"),
        expect=refused("arm.youngs_modulus", "arm.second_moment_of_area")),
    Reg("W7-EI-underflow", "E I underflowing is refused naming the keys", "validate", ARM_ENDO,
        ("arm.youngs_modulus=1e-200", "arm.second_moment_of_area=1e-200"),
        expect=refused("arm.youngs_modulus", "arm.second_moment_of_area")),
    Reg("W8-alpha-1e20-run", "alpha = 1e20 under exact propagation: refused/failed, or a passive answer "
        "(V non-increasing, f bounded)", "run", PDS, ("damping.rayleigh.alpha=1e20", "solver.t_end=1"),
        ("-o", "out.csv", "-q"), expect=lyapunov_bounded),
    Reg("W8-alpha-1e20-spectrum", "a passive loop's spectrum has no positive abscissa (or is refused)",
        "spectrum", PDS, ("damping.rayleigh.alpha=1e20",), ("--format", "json"), expect=passive_spectrum),
    Reg("W8-alpha-1e300-spectrum", "as W8-alpha-1e20-spectrum", "spectrum", PDS, ("damping.rayleigh.alpha=1e300",),
        ("--format", "json"), expect=passive_spectrum),
    Reg("W9-rotary-inertia-1e300", "no 300-digit numbers; an in-range input runs sanely or is refused",
        "run", ARM_ENDO, ("arm.rotary_inertia_per_length=1e300", "solver.t_end=0.2"), ("-o", "out.csv"),
        expect=force_at_start_sane),
    Reg("W10-EI-1e-30", "validate refuses what the numerics cannot do, or spectrum calls the passive loop stable",
        "spectrum", ARM_PDS, ("arm.bending_stiffness=1e-30",), ("--count", "3", "--format", "json"),
        expect=passive_spectrum),
    Reg("W10-GJ-1e-30", "as W10-EI-1e-30", "spectrum", ARM_PDS, ("arm.torsional_stiffness=1e-30",),
        ("--count", "3", "--format", "json"), expect=passive_spectrum),
    Reg("W10-kd-1e300", "as W10-EI-1e-30", "spectrum", ARM_PDS, ("controller.kd=1e300",),
        ("--count", "3", "--format", "json"), expect=passive_spectrum),
] + [
    Reg(f"W11-null-{key}", f"a null or empty {key} in a file is refused (as --set refuses it), naming the line",
        "validate", base, edits=((key, text),), expect=null_refused(key))
    for base, key, text in [
        (ARM_PDS, "discretization.elements", ""), (ARM_PDS, "discretization.modes", "~"),
        (PDS, "solver.method", ""), (PDS, "output.interval", ""), (PDS, "output.file", ""),
        (ARM_PRESCRIBED, "damping.rayleigh.beta", "null"), (ARM_PDS, "slider", ""), (ARM_PDS, "tip_body", ""),
        (PDS, "model", ""), (ENDO, "output.field", ""), ("data/morita2002/pd_disturbance.yaml",
                                                         "disturbance.torque_pulses", ""),
        ("data/morita2002/pd_step.yaml", "controller.ks", "~")]
] + [
    # -- C13: in-range inputs never end in an internal error ---------------------------------
    Reg(f"C1-{verb}-{s.split('=')[0]}={s.split('=')[1]}", "an in-range input runs or is refused with exit 2 "
        "naming its key", verb, base, (s,) + (("solver.t_end=0.1",) if verb == "run" else ()),
        ("-o", "out.csv", "-q") if verb == "run" else (), expect=runs_or_refused(s.split("=")[0]))
    for verb, base, s in [
        ("run", ARM_PRESCRIBED, "motor.motion.omega=1e300"),
        ("run", ARM_PDS, "arm.bending_stiffness=1e-30"), ("run", ARM_PDS, "arm.torsional_stiffness=1e-30"),
        ("validate", ARM_PDS, "arm.bending_stiffness=1e-300"), ("validate", ARM_PDS, "arm.mass_per_length=1e300"),
        ("validate", ARM_PDS, "arm.torsional_inertia_per_length=1e300"), ("validate", ARM_PDS, "tip_body.mass=1e30"),
        ("validate", ARM_PDS, "tip_body.inertia_x=1e30"), ("validate", ARM_PDS, "tip_body.com_offset=1e30"),
        ("validate", ARM_PDS, "arm.bending_stiffness=1e-320"), ("validate", ARM_PDS, "tip_body.com_offset=1e300"),
        ("validate", ARM_PDS, "arm.torsional_stiffness=1e-300"), ("validate", ARM_PDS, "tip_body.contact_offset=1e30"),
        ("validate", ARM_PDS, "tip_body.contact_offset=1e300"),
        ("spectrum", ARM_PDS, "sensors.force_filter_bandwidth=1e300")]
] + [
    Reg("C1-validate-shear_stiffness=1e-10", "an in-range input runs or is refused with exit 2 naming its key",
        "validate", ARM_ENDO, ("arm.shear_stiffness=1e-10",),
        edits=tuple((k, DELETE) for k in ("arm.youngs_modulus", "arm.second_moment_of_area", "arm.shear_coefficient",
                                          "arm.shear_modulus", "arm.area")) + (("arm.bending_stiffness", "724500"),),
        expect=runs_or_refused("arm.shear_stiffness")),
    Reg("C1-validate-E-I-1e200", "an in-range input runs or is refused with exit 2 naming its key", "validate",
        ARM_ENDO, ("arm.youngs_modulus=1e200", "arm.second_moment_of_area=1e200"),
        expect=runs_or_refused("arm.youngs_modulus", "arm.second_moment_of_area")),
    # -- C. refuse before the work -----------------------------------------------------------
    C2(PDS), C2(ARM_PDS), C2(ENDO), C2(PDS, 400000),
    Reg("C2-run", "run refuses N = 10⁶ from the config alone (exit 2, < 1 s, < 100 MB)", "run", PDS,
        ("discretization.elements=1000000", "discretization.modes=all"), ("-o", "out.csv", "-q"), memory_mb=100,
        timeout_s=10, cpu_s=1.0, expect=refused("discretization.elements", "memory")),
    Reg("C3-reference-streams", "reference streams its rows: 2e6 rows (about 460 MB held at 230 B a row) in "
        "300 MB of address space", "reference", PDS, ("solver.t_end=2000",), ("-o", "out.csv", "-q"),
        memory_mb=300, timeout_s=300, expect=rc_in(0), slow=True),
    Reg("C4-modes-dense", "modes --method dense checks its size: refused up front", "modes", PDS,
        ("discretization.modes=all", "discretization.elements=3000"), ("--method", "dense"),
        timeout_s=20, cpu_s=2.0, expect=refused("--method", "discretization.elements", "memory")),
    Reg("H1-field-rows", "field output counts against output.max_rows and the estimate: 5e10 field rows refused",
        "validate", ENDO, ("output.field.stations=10000", "output.field.interval=0.001", "solver.t_end=5000"),
        cpu_s=2.0, expect=refused("output.field", "output.max_rows")),
    Reg("H2-shapes-size", "modes --shapes checks its size up front (4e8 rows, 40 GB)", "modes", PDS,
        ("discretization.modes=all", "discretization.elements=1000"),
        ("--count", "100000", "--stations", "100000", "--shapes", "big.csv"), timeout_s=10, cpu_s=2.0,
        fsize=64 << 20, expect=all_of(refused("--shapes", "--count", "--stations"),
                                      lambda r, c: [f"wrote {r.files}"] if r.files else [])),
    Reg("H3-frequency-1e12", "spectrum --exact --frequency 1e12 is refused up front (the overflow is knowable)",
        "spectrum", PDS, (), ("--exact", "--frequency", "1e12"), timeout_s=30, cpu_s=5.0,
        expect=rc_in(2, 3), slow=True),
    Reg("H3-reference-frequency-1e6", "reference --frequency 1e6 answers within a minute or refuses up front",
        "reference", PDS, ("solver.t_end=0.1",), ("-o", "out.csv", "-q", "--frequency", "1e6"), timeout_s=60,
        expect=rc_in(0, 2, 3), slow=True),
    Reg("H4-spectrum-700", "spectrum at N = 700 answers within 2 minutes or refuses up front", "spectrum", PDS,
        ("discretization.modes=all", "discretization.elements=700"), (), timeout_s=120, expect=rc_in(0, 2),
        slow=True),
    Reg("H4-modes-exact-200", "modes --exact --count 200 answers within 2 minutes or refuses up front", "modes", PDS,
        ("discretization.modes=all",), ("--exact", "--count", "200"), timeout_s=120, expect=rc_in(0, 2), slow=True),
    Reg("H4-validate-20000", "validate is an up-front check: N = 20000 with 2000 modes answers in seconds",
        "validate", PDS, ("discretization.elements=20000", "discretization.modes=2000"), timeout_s=30, cpu_s=10.0,
        expect=rc_in(0, 2), slow=True),
    # -- D. messages ------------------------------------------------------------------------
] + [
    Reg(f"F1-{verb}-frequency-{w}", "--frequency out of range: exit 2 with a readable bound", verb, PDS, (),
        (("--exact",) if verb == "spectrum" else ("-o", "out.csv")) + ("--frequency", w), timeout_s=10, cpu_s=1.0,
        expect=refused("--frequency"))
    for verb, w in [("spectrum", "0"), ("spectrum", "-1"), ("spectrum", "inf"), ("spectrum", "nan"),
                    ("reference", "0"), ("reference", "nan")]
] + [
    Reg("F2-table-1e-300", "a failure's hint does not blame a controller the config does not have", "run",
        ARM_PRESCRIBED, ("motor.motion={type: table, times: [0, 1e-300], values: [0, 0.01]}", "solver.t_end=0.1"),
        ("-o", "out.csv", "-q"), expect=message_lacks("controller")),
    Reg("F2-table-1e300", "no IDA tstop message for a table of 1e300 (name the key)", "run", ARM_PRESCRIBED,
        ("motor.motion={type: table, times: [0, 0.1], values: [0, 1e300]}", "solver.t_end=0.1"),
        ("-o", "out.csv", "-q"), expect=all_of(message_lacks("tstop"), motion_named)),
    Reg("F2-alpha-1e16-ida", "no IDA tstop message for alpha = 1e16", "run", PDS,
        ("damping.rayleigh.alpha=1e16", "solver.method=ida", "solver.t_end=0.1"), ("-o", "out.csv", "-q"),
        expect=message_lacks("tstop")),
    Reg("F2-amplitude-1e200", "a motion the exact propagation cannot carry is named (motor.motion)", "run",
        ARM_PRESCRIBED, ("motor.motion.amplitude=1e200", "solver.t_end=0.1"), ("-o", "out.csv", "-q"),
        expect=motion_named),
    Reg("F2-ramp-1e300", "as F2-amplitude-1e200", "run", ARM_PRESCRIBED,
        ("motor.motion={type: ramp, rate: 1e300}", "solver.t_end=0.1"), ("-o", "out.csv", "-q"), expect=motion_named),
    Reg("F3-locked-equilibrium", "a locked motor with no motion is not called 'driven by a prescribed motion'",
        "run", ARM_PRESCRIBED, ("initial.state=equilibrium", "solver.t_end=0.1"), ("-o", "out.csv", "-q"),
        edits=(("motor.drive", "locked"), ("motor.motion", DELETE)), expect=message_lacks("prescribed motion")),
    Reg("F4-unproven-kd", "under exact propagation a rising V is not blamed on the integration", "run", PDS,
        UNPROVEN + ("controller.kd=-10", "solver.t_end=1"), ("-o", "out.csv", "-q"),
        expect=message_lacks("max_order", "integration is unstable")),
    Reg("F5-reference-motion", "reference's motion refusal names motor.motion", "reference", ARM_PRESCRIBED,
        ("motor.motion={type: sine, amplitude: 0.001, omega: 30}",), ("-o", "out.csv", "-q"),
        expect=refused("motor.motion")),
    Reg("F5-reference-table", "reference's table refusal names motor.motion", "reference", ARM_PRESCRIBED,
        ("motor.motion={type: table, times: [0, 0.1], values: [0, 0.01]}",), ("-o", "out.csv", "-q"),
        expect=refused("motor.motion")),
    Reg("F5-pulses-no-motor", "pulses on an arm without an actuated motor are refused naming "
        "disturbance.torque_pulses", "run", ARM_PRESCRIBED,
        ("disturbance.torque_pulses=[{start: 0.1, end: 0.2, torque: 1}]",), ("-o", "out.csv", "-q"),
        expect=refused("disturbance.torque_pulses")),
    Reg("F5-complex-key", "a complex YAML key is refused with its line, not 'bad conversion'", "validate", PDS,
        text=with_complex_key, expect=all_of(refused(location=True), message_lacks("bad conversion"))),
    Reg("F6-set-typo", "a typo in a section given by --set names the --set", "validate", ARM_PDS,
        ("output.feild.stations=3",), expect=refused("--set")),
    Reg("F6-set-case", "as F6-set-typo (Solver.t_end)", "validate", ARM_PDS, ("Solver.t_end=1",),
        expect=refused("--set")),
    Reg("F7-stdout-pipe", "-o /dev/stdout into a pipe: the trace on the pipe, or a refusal naming -o and stdout",
        "run", ARM_PDS, ("solver.t_end=0.002",), ("-o", "/dev/stdout", "-q"), expect=stdout_trace_or_refused),
    Reg("F8-shapes-config", "a --shapes refusal speaks of --shapes, not of the trace or -o", "modes", PDS, (),
        ("--shapes", "case.yaml"), setup=copy_config("case.yaml", PDS), argv=lambda f, c: [
            f, "modes", "case.yaml", "--shapes", "case.yaml"], expect=shapes_named),
    Reg("F9-long-table", "the documented 2 … 100 000-point table: 60 000 points are accepted", "validate",
        ARM_PRESCRIBED, text=long_table, expect=rc_in(0)),
    Reg("F10-modes-exact-arm", "modes --exact on model: arm (once refused) gives the continuum's roots: those of "
        "the preset it copies, the FE's within 1 %", "modes", ARM_PDS, (), ("--exact", "--count", "3", "--format",
                                                                           "json"), expect=exact_as_the_preset),
    Reg("F10-escape-path", "a config path's control characters are escaped in the summary", "run", ARM_PDS,
        setup=copy_config("a\x1bb.yaml", ARM_PDS), argv=lambda f, c: [f, "run", "a\x1bb.yaml", "--set", "solver.t_end=0.002", "-o", "o.csv"],
        expect=no_raw(b"\x1b")),
    Reg("F10-non-utf8", "non-UTF-8 bytes in a value are escaped in messages", "validate", ARM_PDS,
        argv=lambda f, c: [f, "validate", c, "--set", b"controller.type=\xff"], expect=no_raw(b"\xff")),
    Reg("M1-long-name", "a legal 245-byte -o name is accepted", "run", ARM_PDS, ("solver.t_end=0.002",),
        ("-o", "a" * 241 + ".csv", "-q"), expect=rc_in(0)),
    Reg("M2-process-substitution", "run <(cat cfg) does not write a trace named after /dev/fd/63", "run", ARM_PDS,
        argv=M2_argv, expect=no_fd_named_trace),
    Reg("M3-field-file", "output.field.file is relative to the trace's folder", "run", ENDO,
        ("solver.t_end=0.02", "output.field.file=field.csv"), ("-o", "results/run1.csv", "-q"),
        setup=write("results/.keep", ""), expect=field_beside_trace),
    Reg("M4-spectrum-frequency", "spectrum --frequency without --exact is refused or warned about", "spectrum", PDS,
        (), ("--frequency", "5"), expect=warned_or_refused("--frequency")),
    Reg("M4-modes-stations", "modes --stations without --shapes is refused or warned about", "modes", PDS, (),
        ("--stations", "5"), expect=warned_or_refused("--stations")),
    Reg("M4-pulse-after-t_end", "a torque pulse after t_end is refused or warned about", "run", PDS,
        ("disturbance.torque_pulses=[{start: 10, end: 11, torque: 1}]", "solver.t_end=0.01"), ("-o", "out.csv"),
        expect=warned_or_refused("torque_pulses")),
    Reg("M4-count-above-basis", "modes --count above the modal basis says so", "modes", PDS, (),
        ("--count", "100000"), expect=warned_or_refused("--count")),
    Reg("M5-stdout-closed", "a stdout closed early is exit 3, not 141 (SIGPIPE)", "run", PDS,
        ("solver.t_end=0.01",), ("-o", "out.csv"), stdout="closed", expect=rc_in(3)),
    Reg("M6-header-only-partial", "a failure at t = 0 does not announce '0 complete rows'", "run", ARM_PRESCRIBED,
        ("motor.motion.amplitude=1e200", "solver.t_end=0.1"), ("-o", "out.csv", "-q"),
        expect=header_only_partial_message),
    Reg("M7-rtol-1e-300", "solver.rtol = 1e-300 is refused or warned about, not silently floored", "run", PDS,
        ("solver.method=ida", "solver.rtol=1e-300", "solver.t_end=0.01"), ("-o", "out.csv"),
        expect=warned_or_refused("solver.rtol")),
    Reg("M8-equilibrium-1e308", "equilibrium at f_d = 1e308: refused, or FE and closed forms agree", "equilibrium",
        ENDO, ("contact.desired_force=1e308",), ("--format", "json"), expect=s_d_agrees),
    Reg("M9-reference-name", "output.file '.csv': the default reference name is not '_reference.csv'", "reference",
        PDS, ("output.file=.csv", "solver.t_end=0.01"), ("-q",), expect=no_reference_name("_reference.csv"),
        slow=True),
    Reg("M10-duplicate-stations", "duplicate field stations are refused", "validate", ENDO,
        ("output.field.stations=[0.5, 0.5, 0.2]",), expect=refused("output.field.stations")),
    Reg("M11-linear-range", "a run far outside the small-deflection range says so in its summary", "run",
        ARM_PRESCRIBED, ("motor.motion={type: table, times: [0, 0.1], values: [1, 1]}", "solver.t_end=0.5"),
        ("-o", "out.csv"), expect=linear_range_flagged),
    # -- B. nothing a user has is lost -------------------------------------------------------
    Reg("D1-stdout-append", "-o /dev/stdout >> log.txt keeps log.txt's earlier lines", "run", ARM_PDS,
        ("solver.t_end=0.002",), ("-o", "/dev/stdout", "-q"), setup=write("log.txt", "line1\nline2\n"),
        stdout="append:log.txt", expect=log_kept("log.txt", b"line1\nline2\n")),
    Reg("D1-stderr-append", "-o /dev/stderr 2>> errs.log keeps errs.log's earlier lines", "run", ARM_PDS,
        ("solver.t_end=0.002",), ("-o", "/dev/stderr", "-q"), setup=write("errs.log", "line1\nline2\n"),
        stdout="stderr-append:errs.log", expect=log_kept("errs.log", b"line1\nline2\n")),
    Reg("D2-partial-kept", "an existing <stem>.partial.csv is never replaced", "run", PDS,
        ("controller.kd=1e30",), ("-o", "keep.csv", "-q"),
        setup=write("keep.partial.csv", "rows from an earlier interrupted run\n"), expect=partial_kept),
    Reg("D5-file-size-limit", "a file-size limit (ulimit -f) takes the disk-full path: exit 3, the partial kept",
        "run", PDS, (), ("-o", "fs.csv", "-q"), fsize=500 * 1024, expect=fsize_partial),
] + [
    # -- found by the property test at c63261f (not in the probe) ------------------------------
    Reg("P1-bandwidth-15886", "the force filter (output only) at 15 886 rad/s: the motion unchanged, or refused; "
        "never a diverging exact propagation with exit 0", "run", ARM_ENDO,
        ("discretization.elements=16", "discretization.modes=4", "solver.t_end=0.05",
         "sensors.force_filter_bandwidth=15886.564694485627"), ("-o", "out.csv", "-q"),
        expect=same_motion_as_default_bandwidth),
    Reg("P1-bandwidth-12000", "as P1-bandwidth-15886", "run", ARM_ENDO,
        ("discretization.elements=16", "discretization.modes=4", "solver.t_end=0.05",
         "sensors.force_filter_bandwidth=12000"), ("-o", "out.csv", "-q"), expect=same_motion_as_default_bandwidth),
    Reg("P2-k8-1e12-exact", "exact propagation of a stiff (k8 = 1e12) stable loop agrees with IDA, or is refused",
        "run", "data/endo/step_E105.yaml", ("discretization.elements=4", "discretization.modes=2", "solver.t_end=0.1",
                                            "controller.k8=1e12", "damping.rayleigh.alpha=1.0",
                                            "solver.method=exact"), ("-o", "out.csv", "-q"),
        expect=lambda r, c: exact_matches_ida(r, c)),
    Reg("P3-length-1e-6", "arm.length at its documented lower end (1e-6 m) runs or is refused naming it", "run",
        "data/morita2002/pd_step.yaml", ("arm.length=1e-6", "discretization.elements=8", "discretization.modes=2",
                                         "solver.t_end=0.2"), ("-o", "out.csv", "-q"),
        expect=runs_or_refused("arm.length")),
    Reg("P4-modal-20000-memory", "N = 20 000 on a 2-mode arm fits the memory validate estimates (64 MB + margin), or "
        "is refused", "run", "data/morita2002/pd_disturbance.yaml",
        ("discretization.elements=20000", "discretization.modes=2", "solver.t_end=0.01"), ("-o", "out.csv", "-q"),
        memory_mb=64 * 1.5 + 64, expect=rc_in(0, 2)),
    Reg("P5-beta-1e300-spectrum", "spectrum with beta = 1e300 (in range): an answer or exit 2 naming the key",
        "spectrum", "data/morita2002/pd_step.yaml", ("discretization.elements=4", "damping.rayleigh.beta=1e300"),
        ("--format", "json"), expect=runs_or_refused("damping.rayleigh.beta")),
    Reg("P6-static-singular", "in-range extremes (area 5e-324, controller E 1.8e308) never end in 'static_solve: "
        "singular'", "validate", ENDO, ("discretization.elements=8", "discretization.modes=all",
                                        "controller.youngs_modulus=1.7976931348623157e308", "arm.area=5e-324"),
        expect=runs_or_refused("arm.area", "controller.youngs_modulus")),
    Reg("P7-reference-inertia-1e-300", "reference with motor.inertia = 1e-300: an answer, exit 2 or exit 3 within "
        "1 GB, never 'out of memory ... please report'", "reference",
        "data/morita2002/pd_disturbance.yaml", ("motor.inertia=1e-300", "solver.t_end=0.05"), ("-o", "out.csv", "-q"),
        memory_mb=1000, timeout_s=120, expect=rc_in(0, 2, 3), slow=True),
    Reg("P7-spectrum-exact-inertia-1e-300", "as P7-reference-inertia-1e-300 for spectrum --exact", "spectrum", PDS,
        ("motor.inertia=1e-300",), ("--exact",), memory_mb=1000, timeout_s=120, expect=rc_in(0, 2, 3), slow=True),
    Reg("P8-reference-short-t_end", "the shipped Endo reference at t_end = 0.01 s succeeds as it does at 0.1 and 5 s "
        "(the poles do not depend on t_end)", "reference", ENDO, ("solver.t_end=0.01",), ("-o", "out.csv", "-q"),
        expect=rc_in(0), slow=True),
]


@on_trace
def exact_matches_ida(r, ctx, h, rows):
    sets = [s for s in _sets_of(r) if not s.startswith("solver.method")] + [
        "solver.method=ida", "solver.rtol=1e-10", "solver.atol=1e-12"]
    hi, ri = ctx.trace("run", _base_of(r), sets, ["-q"])
    if hi is None:
        return ["the IDA run failed: nothing to compare with"]
    diff = checks.motion_difference(h, rows, hi, ri, 1e-5, checks.STATE_COLUMNS)
    return [f"{diff[0]}: exact {diff[1]:.3g} away from IDA (range {diff[2]:.3g})"] if diff else []
