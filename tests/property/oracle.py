"""Running flexsim on a drawn case and judging what came back.

The contract every verb is held to (issue: "no exit 0 outside what the numerics can do"):
exit 0 with finite output that passes the physics checks, or exit 2 with a message naming a
key or an option, or exit 3 with a time and a reason -- never exit 1, a signal, a sanitizer
report, "internal error"/"please report", never past the time or memory it was given.

Limits: every command runs under `ulimit -v` (RLIMIT_AS) and a wall-clock timeout. A verb gets
MEMORY_FACTOR x validate's "about X MB of memory" + MEMORY_MARGIN_MB (flexsim itself refuses a
run whose estimate exceeds nine tenths of its limit, so an honest estimate always fits), or
DEFAULT_MEMORY_MB where validate gave no estimate.
"""

from dataclasses import dataclass, field
import copy
import csv
import json
import math
import os
import re
import resource
import shlex
import shutil
import signal
import subprocess
import tempfile
import time

import yaml

from schema import ALL_KEYS, DELETE, OPTIONS, PRODUCTS, ROOT

MEMORY_FACTOR = 1.5
MEMORY_MARGIN_MB = 64
DEFAULT_MEMORY_MB = 2048
VALIDATE_MEMORY_MB = 4000   # COMMON.md's probing limit; validate estimates, it must not need more
FILE_SIZE_LIMIT_MB = 1024   # no drawn case may write more (protects the shared disk)
LARGEST_TRACE_MB = 200      # a valid case whose trace is estimated above this is not run (too slow here)


class Limits:
    """Time limits (seconds), scaled for sanitizer builds; memory limits off there (ASan's shadow
    memory needs terabytes of address space)."""

    validate_s = 20.0
    verb_s = 60.0
    memory = True

    @classmethod
    def configure(cls, validate_s=None, verb_s=None, sanitized=False):
        if validate_s:
            cls.validate_s = validate_s
        if verb_s:
            cls.verb_s = verb_s
        if sanitized:
            cls.validate_s *= 10
            cls.verb_s *= 10
            cls.memory = False


@dataclass
class Case:
    """One flexsim invocation: a verb on a shipped config, with keys overridden by `--set`
    (sets) or written into a copy of the file (edits), and the verb's own options."""

    verb: str
    base: str                      # a shipped config, relative to ROOT
    sets: tuple = ()               # ((key, Value), ...) given as --set key=text
    edits: tuple = ()              # ((key, Value), ...) written into a copy of the config
    options: tuple = ()            # verb options, e.g. ("--exact", "--count", "3")
    quiet: bool = True             # run/reference: -q
    outputs: bool = True           # run/reference: -o out.csv in the work folder
    text: str = None               # the whole config's text instead of the base file (base: what it is like)

    def argv_tail(self):
        args = []
        for k, v in self.sets:
            args += ["--set", f"{k}={v.text}"]
        args += list(self.options)
        if self.verb in ("run", "reference") and self.quiet:
            args.append("-q")
        return args


@dataclass
class Result:
    argv: list
    rc: int
    stdout: str
    stderr: str
    wall: float
    cpu: float                     # the child's user + system seconds (load-independent)
    timed_out: bool
    work: str                      # folder the command ran in (its outputs)
    config: str                    # the config file given
    config_text: str = None        # the generated config's text (edits), for the reproducer
    memory_mb: float = None
    timeout_s: float = None
    files: list = field(default_factory=list)
    raw: bytes = b""               # stdout + stderr as written (escaping checks)

    def reproducer(self, flexsim):
        """A command line a human can paste (from the checkout root) to see the same thing."""
        parts = []
        if self.config_text is not None:
            parts.append(f"cat > /tmp/case.yaml <<'EOF'\n{self.config_text}EOF")
        cmd = [("flexsim" if a == flexsim else os.fsdecode(a)) for a in self.argv]
        cmd = ["/tmp/case.yaml" if a == self.config and self.config_text is not None else
               os.path.relpath(a, ROOT) if a == self.config else a for a in cmd]
        cmd = [os.path.basename(a) if a.startswith(self.work + "/") else a for a in cmd]
        line = " ".join(shlex.quote(a) for a in cmd)
        limit = f"ulimit -v {int(self.memory_mb * 1024)}; " if self.memory_mb else ""
        parts.append(f"({limit}timeout {self.timeout_s:g} {line}); echo exit $?")
        return "\n".join(parts)


@dataclass
class Failure:
    kind: str      # the defect class (e.g. "exit-1", "constraint-residual")
    detail: str
    result: Result = None

    def render(self, flexsim):
        lines = [f"[{self.kind}] {self.detail}"]
        if self.result is not None:
            r = self.result
            lines.append(f"  exit {r.rc}{' (timed out)' if r.timed_out else ''} after {r.wall:.2f} s")
            msg = (r.stderr.strip() or r.stdout.strip()).splitlines()
            if msg:
                lines.append("  says: " + msg[0][:400])
            lines.append("  rerun:\n    " + r.reproducer(flexsim).replace("\n", "\n    "))
        return "\n".join(lines)


# -- the effective config ------------------------------------------------------------------

def _set_path(d, key, value):
    parts = key.split(".")
    for p in parts[:-1]:
        if not isinstance(d.get(p), dict):
            d[p] = {}
        d = d[p]
    if value is DELETE:
        d.pop(parts[-1], None)
    else:
        d[parts[-1]] = value


def get(d, key, default=None):
    for p in key.split("."):
        if not isinstance(d, dict) or p not in d:
            return default
        d = d[p]
    return d


def effective(case):
    """The config as flexsim should see it: the base file, then the edits, then the --sets."""
    cfg = yaml.safe_load(case.text) if case.text is not None else copy.deepcopy(_base(case))
    if not isinstance(cfg, dict):
        cfg = {}
    for k, v in list(case.edits) + list(case.sets):
        _set_path(cfg, k, v.py if v.py is not None else v.text)
    return cfg


def write_config(case, folder):
    """The base config, or a copy with the edits written in (nulls as `key:` or `key: ~`)."""
    if case.text is not None:
        text = case.text
    elif not case.edits:
        return os.path.join(ROOT, case.base), None
    else:
        cfg = copy.deepcopy(_base(case))
        marks = {}
        for i, (k, v) in enumerate(case.edits):
            mark = f"__value_{i}__"
            marks[mark] = v.text
            _set_path(cfg, k, DELETE if v.py is DELETE else mark)
        text = yaml.safe_dump(cfg, sort_keys=False, default_flow_style=False)
        for mark, value in marks.items():
            text = text.replace(" " + mark, (" " + value) if value else "")
    path = os.path.join(folder, "case.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path, text


# -- running -------------------------------------------------------------------------------

def _limits(memory_mb, file_mb):
    def apply():
        os.setsid()
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if memory_mb:
            b = int(memory_mb * 1024 * 1024)
            resource.setrlimit(resource.RLIMIT_AS, (b, b))
        if file_mb:
            b = int(file_mb * 1024 * 1024)
            resource.setrlimit(resource.RLIMIT_FSIZE, (b, b))
    return apply


def execute(argv, cwd, timeout_s, memory_mb, file_mb=FILE_SIZE_LIMIT_MB, stdout=None):
    """Runs argv; returns (rc, stdout, stderr, wall, cpu, timed_out, raw). A timeout kills the
    process group. One child at a time: the children's rusage difference is this one's CPU."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    p = subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL,
                         stdout=stdout if stdout is not None else subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=_limits(memory_mb if Limits.memory else None, file_mb))
    timed_out = False
    try:
        out, err = p.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        timed_out = True
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    dec = (lambda b: b.decode("utf-8", "backslashreplace") if b else "")
    return p.returncode, dec(out), dec(err), wall, cpu, timed_out, (out or b"") + (err or b"")


MB = r"([0-9][0-9.e+]*) ?(B|kB|MB|GB|TB|PB|EB)"
_UNIT = {"B": 1e-6, "kB": 1e-3, "MB": 1.0, "GB": 1e3, "TB": 1e6, "PB": 1e9, "EB": 1e12}


def parse_estimate(stdout):
    """validate's figures: rows, CSV size and memory (MB), and a wall-time estimate if it gives one."""
    e = {}
    m = re.search(r"([0-9][0-9]*) rows", stdout)
    if m:
        e["rows"] = int(m.group(1))
    m = re.search(r"about " + MB + r" of CSV", stdout)
    if m:
        e["csv_mb"] = float(m.group(1)) * _UNIT[m.group(2)]
    m = re.search(r"about " + MB + r" of memory", stdout)
    if m:
        e["memory_mb"] = float(m.group(1)) * _UNIT[m.group(2)]
    m = re.search(r"about ([0-9][0-9.e+]*) ?(s|min|h)\b[^\n]*(wall|time|take)", stdout) or \
        re.search(r"(?:take|takes|wall time)[^\n]*?about ([0-9][0-9.e+]*) ?(s|min|h)\b", stdout)
    if m:
        e["seconds"] = float(m.group(1)) * {"s": 1, "min": 60, "h": 3600}[m.group(2)]
    return e


class Runner:
    def __init__(self, flexsim, keep=False):
        self.flexsim = os.path.abspath(flexsim)
        self.keep = keep
        self.folders = []
        self.last = None

    def folder(self):
        d = tempfile.mkdtemp(prefix="flexsim-prop-")
        self.folders.append(d)
        os.makedirs(os.path.join(d, "work"))
        return d

    def cleanup(self):
        if not self.keep:
            for d in self.folders:
                shutil.rmtree(d, ignore_errors=True)
        self.folders = []

    def run(self, case, verb=None, memory_mb=None, timeout_s=None, extra=(), stdout=None):
        """Runs the case's verb (or `verb` on the same config) in a fresh folder."""
        verb = verb or case.verb
        d = self.folder()
        config, text = write_config(case, d)
        work = os.path.join(d, "work")
        argv = [self.flexsim, verb, config]
        if verb == case.verb:
            argv += case.argv_tail()
        else:
            argv += [a for k, v in case.sets for a in ("--set", f"{k}={v.text}")]
        if verb in ("run", "reference") and case.outputs and "-o" not in extra:
            argv += ["-o", os.path.join(work, "out.csv")]
        argv += list(extra)
        timeout_s = timeout_s or (Limits.validate_s if verb == "validate" else Limits.verb_s)
        memory_mb = memory_mb or (VALIDATE_MEMORY_MB if verb == "validate" else DEFAULT_MEMORY_MB)
        rc, out, err, wall, cpu, to, raw = execute(argv, work, timeout_s, memory_mb, stdout=stdout)
        files = sorted(os.listdir(work))
        self.last = Result(argv, rc, out, err, wall, cpu, to, work, config, text,
                           memory_mb if Limits.memory else None, timeout_s, files, raw)
        return self.last


def trace_name(case):
    """The trace a run or reference of the case writes, relative to its work folder: -o out.csv,
    else output.file, else <config stem>.csv (reference: <trace stem>_reference.csv)."""
    if case.outputs:
        return "out.csv"
    name = get(effective(case), "output.file")
    if not isinstance(name, str) or not name:
        stem = "case" if (case.edits or case.text is not None) else os.path.basename(case.base)[:-len(".yaml")]
        name = stem + ".csv"
    if case.verb == "reference":
        name = name[:-4] + "_reference.csv" if name.endswith(".csv") else name + "_reference.csv"
    return name


def partial_name(trace):
    return (trace[:-4] if trace.endswith(".csv") else trace) + ".partial.csv"


# -- judging -------------------------------------------------------------------------------

NONFINITE = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_])", re.I)
LONG_NUMBER = re.compile(r"\d{25,}")
CRASH = re.compile(r"internal error|please report|AddressSanitizer|LeakSanitizer|runtime error:|"
                   r"terminate called|Segmentation fault|Assertion .* failed|core dumped", re.I)
KEY = re.compile(r"(?<![\w.])([a-z_]+(?:\.[a-z_0-9]+|\[[0-9]+\])+)")
LOCATION = re.compile(r":[0-9]+:[0-9]+")
WRITE_FAILURE = re.compile(r"(cannot write to standard output|writing the [\w ]+ failed|cannot keep|cannot move)"
                           r"[^\n]*: [A-Z][\w ]+", re.I)
TIME = re.compile(r"\bt\s*=\s*[-+0-9.e]+|\bat t\b|\btime\b", re.I)


def named_keys(message):
    """The config keys (dotted paths docs/config.md knows) a message names."""
    keys = set()
    for m in KEY.finditer(message):
        k = re.sub(r"\[[0-9]+\]", "", m.group(1))
        if any(k == a or k.startswith(a + ".") or a.startswith(k + ".") for a in ALL_KEYS):
            keys.add(k)
    return keys


def names_key_or_option(message):
    if named_keys(message):
        return True
    if any(re.search(r"(?<![\w-])" + re.escape(o) + r"\b", message) for o in OPTIONS):
        return True
    if re.search(r":[0-9]+:[0-9]+:", message):  # a file:line:column points at the key itself
        return True
    return bool(re.search(r"(?<![\w.])(model|arm|slider|motor|tip_body|contact|controller|sensors|"
                          r"discretization|damping|solver|output|initial|disturbance)(?=[:.\s])", message))


def contract(case, r, out_of_range=False):
    """The checks every verb's result must pass, whatever it computed."""
    f = []
    text = r.stdout + r.stderr
    if r.timed_out:
        return [Failure("timeout", f"{case.verb} ran past {r.timeout_s:g} s", r)]
    if r.rc < 0:
        f.append(Failure("signal", f"{case.verb} died of signal {-r.rc} ({signal.Signals(-r.rc).name})", r))
    elif r.rc == 1:
        kind = "out-of-memory" if "out of memory" in text else "exit-1"
        f.append(Failure(kind, f"{case.verb} exit 1", r))
    elif r.rc not in (0, 2, 3):
        f.append(Failure("exit-code", f"{case.verb} exit {r.rc} (not 0, 2 or 3)", r))
    if CRASH.search(text) and r.rc != 1:
        f.append(Failure("crash-message", f"{case.verb} prints {CRASH.search(text).group(0)!r}", r))
    if LONG_NUMBER.search(text):
        f.append(Failure("unreadable-number", f"{case.verb} prints a {len(LONG_NUMBER.search(text).group(0))}-digit "
                         "number", r))
    if r.rc == 0:
        if out_of_range:
            f.append(Failure("accepted-out-of-range", f"{case.verb} exit 0 on {out_of_range}", r))
        if NONFINITE.search(r.stdout):
            f.append(Failure("nonfinite-output", f"{case.verb} prints {NONFINITE.search(r.stdout).group(0)!r}", r))
        for name in r.files:
            if name.endswith(".tmp"):
                f.append(Failure("temporary-left", f"{case.verb} exit 0 left {name}", r))
    elif r.rc == 2:
        msg = r.stderr
        if not names_key_or_option(msg):
            f.append(Failure("refusal-names-no-key", f"{case.verb} exit 2 naming no key or option", r))
        elif "--set" not in msg:
            # docs/config.md: errors in a value given by --set name the --set. A message about keys
            # that all came from --set (none of them in the file) must say so.
            set_keys = {k for k, _ in case.sets}
            keys = named_keys(msg)
            from_set = [k for k in keys if any(s == k or s.startswith(k + ".") or k.startswith(s + ".")
                                               for s in set_keys) and get(_base(case), k) is None]
            if keys and len(from_set) == len(keys):
                f.append(Failure("set-blamed-on-file", f"{', '.join(sorted(from_set))} came from --set; the "
                                 "message does not say so", r))
        if r.files:
            f.append(Failure("written-on-refusal", f"{case.verb} exit 2 but wrote {r.files}", r))
    elif r.rc == 3:
        # A solver failure says when; a write failure names the file and the system's reason.
        if not TIME.search(r.stderr) and not WRITE_FAILURE.search(r.stderr):
            f.append(Failure("failure-without-time", f"{case.verb} exit 3 without a time or a file's reason", r))
        for name in r.files:
            if name.endswith(".tmp"):
                f.append(Failure("temporary-left", f"{case.verb} exit 3 left {name}", r))
    return f


_base_cache = {}


def _base(case):
    """The shipped config the case starts from, as a dict (cached; callers copy before editing)."""
    if case.base not in _base_cache:
        with open(os.path.join(ROOT, case.base)) as fh:
            _base_cache[case.base] = yaml.safe_load(fh)
    return _base_cache[case.base]


def out_of_range(case):
    """Why the case's config is outside what docs/config.md allows (a reason), or False."""
    for k, v in list(case.edits) + list(case.sets):
        if v.in_range is False:
            return f"{k}={v.text!r} (outside docs/config.md's range)"
    cfg = effective(case)
    for name, keys in PRODUCTS.items():
        vals = [get(cfg, k) for k in keys]
        if all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in vals):
            p = math.prod(vals)
            if not (math.isfinite(p) and p > 0):
                return f"{name} = {' x '.join(fmt_g(x) for x in vals)} = {fmt_g(p)} (not a finite positive stiffness)"
    return False


def fmt_g(x):
    return f"{x:.3g}" if isinstance(x, float) else str(x)


# -- output files ----------------------------------------------------------------------------

def read_csv(path):
    """(header, rows as floats); raises ValueError naming the first non-finite or unreadable cell."""
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        rows = []
        for i, row in enumerate(reader):
            vals = []
            for j, cell in enumerate(row):
                x = float(cell)
                if not math.isfinite(x):
                    raise ValueError(f"{os.path.basename(path)} row {i + 1} column {header[j]} is {cell}")
                vals.append(x)
            if len(vals) != len(header):
                raise ValueError(f"{os.path.basename(path)} row {i + 1} has {len(vals)} cells, header {len(header)}")
            rows.append(vals)
    return header, rows


def csv_failures(r, verb):
    """Every CSV a successful verb wrote must be complete and finite."""
    f = []
    for name in r.files:
        if name.endswith(".csv"):
            try:
                read_csv(os.path.join(r.work, name))
            except (ValueError, StopIteration) as e:
                f.append(Failure("nonfinite-output", f"{verb}: {e}", r))
    return f


def load_json(r, verb):
    """The JSON a verb printed, or a Failure (invalid JSON, NaN/Infinity, non-finite numbers)."""
    def reject(c):
        raise ValueError(f"JSON constant {c}")
    try:
        return json.loads(r.stdout, parse_constant=reject), None
    except ValueError as e:
        return None, Failure("invalid-json", f"{verb} --format json: {e}", r)


def column(header, rows, name):
    if name not in header:
        return None
    j = header.index(name)
    return [row[j] for row in rows]


def span(xs):
    return max((abs(x) for x in xs), default=0.0)


def copy_case(case, **kw):
    c = copy.copy(case)
    for k, v in kw.items():
        setattr(c, k, v)
    return c
