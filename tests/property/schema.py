"""The documented config keys and their ranges (docs/config.md), as data, and hypothesis
strategies that draw values for them: typical values, the extremes the documented range allows
(1e-300 ... 1e300 where it says "> 0"), and values outside it (which must be refused).

A drawn value is a Value: the text given to `--set` (or written into a config file), the
Python value it means, and whether docs/config.md allows it (True, False, or None where the
range depends on other keys, e.g. `discretization.modes` against N).
"""

from dataclasses import dataclass
import math
import os

from hypothesis import strategies as st

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# The shipped configs each model is drawn from (overrides start from one of them).
BASES = {
    "morita2002": ["data/morita2002/pds_step.yaml", "data/morita2002/pd_step.yaml",
                   "data/morita2002/pd_disturbance.yaml", "data/morita2002/pds_disturbance.yaml",
                   "data/morita2002/pds_step_4modes.yaml"],
    "endo": ["data/endo/step.yaml", "data/endo/step_E105.yaml", "data/endo/prescribed_rotation.yaml"],
    "arm": ["data/arm/morita_pds_step.yaml", "data/arm/endo_step.yaml",
            "data/arm/morita_prescribed_rotation.yaml"],
}


class _Null:
    """A null or empty value (`key:` or `key: ~` in a file, `--set key=` on the command line)."""

    def __repr__(self):
        return "NULL"


NULL = _Null()


@dataclass(frozen=True)
class Value:
    text: str      # as written after `key=` or `key: `
    py: object     # what it means (NULL for null/empty, None where it is not a plain value)
    in_range: object  # True: docs/config.md allows it; False: it does not; None: depends on other keys


def fmt(x):
    """A float as flexsim reads it (shortest repr that reads back as the same double)."""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    if math.isnan(x):
        return ".nan"
    if math.isinf(x):
        return ".inf" if x > 0 else "-.inf"
    return repr(float(x))


def _v(x, ok):
    return Value(fmt(x), x, ok)


# Extremes inside "> 0": the smallest subnormal, the smallest normal, 1e-300 ... 1e300, DBL_MAX.
POSITIVE_EXTREMES = [5e-324, 2.2250738585072014e-308, 1e-300, 1e-100, 1e-30, 1e-12, 1e12, 1e30, 1e100,
                     1e300, 1.7976931348623157e308]
# Texts every numeric key must refuse (not numbers, not finite, null/empty).
NOT_A_NUMBER = [Value(t, None, False) for t in
                [".nan", "nan", ".inf", "-.inf", "1e400", "0x10", "abc", "[1]", "{a: 1}", "true", "5,43"]]
NULLS = [Value("", NULL, False), Value("~", NULL, False), Value("null", NULL, False)]


def scaled(typical, decades=3):
    """typical x 10^u, u uniform in [-decades, decades]: the physically plausible part."""
    return st.floats(-decades, decades).map(lambda u: typical * 10.0 ** u)


def mix(typical, extreme, bad):
    """Typical values, the range's extremes and values outside it, about 3 : 2 : 1."""
    return st.one_of(typical, typical, typical, extreme, extreme, bad)


def _sample(values, ok):
    return st.sampled_from(values).map(lambda x: _v(x, ok))


def positive(typical):
    """docs: "> 0"."""
    return mix(scaled(typical).map(lambda x: _v(x, True)), _sample(POSITIVE_EXTREMES, True),
               st.one_of(_sample([0.0, -typical, -1e-300, -1e300], False), st.sampled_from(NOT_A_NUMBER + NULLS)))


def nonnegative(typical):
    """docs: "≥ 0"."""
    return mix(scaled(typical).map(lambda x: _v(x, True)), _sample([0.0] + POSITIVE_EXTREMES, True),
               st.one_of(_sample([-typical, -1e-300], False), st.sampled_from(NOT_A_NUMBER + NULLS)))


def finite(typical):
    """docs: "finite" or "any"."""
    return mix(st.one_of(scaled(typical), scaled(-typical)).map(lambda x: _v(x, True)),
               _sample([0.0, 1e-300, -1e-300, 1e30, -1e30, 1e300, -1e300, 1.7976931348623157e308], True),
               st.sampled_from(NOT_A_NUMBER + NULLS))


def interval(lo, hi, typical, lo_open=False, hi_open=False, dependent=False):
    """docs: lo … hi (or an open end). dependent: the bounds move with other keys (a gauge on
    the arm's length), so a value beyond them is not known to be out of range."""
    inside = [x for x in (lo, hi) if not ((x == lo and lo_open) or (x == hi and hi_open))]
    outside = [x for x in (lo, hi) if (x == lo and lo_open) or (x == hi and hi_open)]
    below = lo - abs(lo) * 1e-9 - 1e-300 if lo != 0 else -1e-300
    above = hi + abs(hi) * 1e-9 + 1e-300
    return mix(st.one_of(st.floats(0.0, 1.0).map(lambda u: _v(lo + (hi - lo) * u, True if 0 < u < 1 else None)),
                         scaled(typical, 1).filter(lambda x: lo < x < hi).map(lambda x: _v(x, True))),
               _sample(inside, True) if inside else st.floats(0.0, 1.0).map(lambda u: _v(lo + (hi - lo) * u, None)),
               st.one_of(_sample(outside + [below, above], None if dependent else False),
                         st.sampled_from(NOT_A_NUMBER + NULLS)))


def greater_than(lo, typical):
    """docs: "> lo" (controller.ks > −1)."""
    return mix(scaled(typical).map(lambda x: _v(x, True)), _sample([lo + 1e-9, lo / 2, 0.0, 1e300], True),
               st.one_of(_sample([lo, lo - 1.0, -1e300], False), st.sampled_from(NOT_A_NUMBER + NULLS)))


def integer(lo, hi, typical):
    """docs: integers lo … hi (decimal digits only)."""
    return mix(st.integers(lo, min(hi, max(typical * 4, lo))).map(lambda n: _v(n, True)), _sample([lo, hi], True),
               st.one_of(_sample([lo - 1, hi + 1], False),
                         st.sampled_from([Value(t, None, False) for t in ["1.5", "16.0", "1e1", "020", "0x10", "abc"]]
                                         + NULLS)))


def enum(choices):
    good = st.sampled_from(choices).map(lambda c: Value(c, c, True))
    return mix(good, good, st.sampled_from([Value(t, None, False) for t in ["bogus", choices[0].upper(), "1"]] + NULLS))


def boolean():
    good = st.sampled_from([True, False]).map(lambda b: _v(b, True))
    return mix(good, good, st.sampled_from([Value(t, None, None) for t in ["yes", "on", "1"]] + NULLS))


def modes():
    """discretization.modes: 1 … (coordinates besides the hubs), or `all`; the upper end depends on N."""
    return mix(st.one_of(st.just(Value("all", "all", True)), st.integers(1, 64).map(lambda n: _v(n, None))),
               st.sampled_from([Value("1", 1, True), Value("1000001", 1000001, None)]),
               st.sampled_from([Value("0", 0, False), Value("-1", -1, False), Value("ALL", None, False)] + NULLS))


def elements():
    """discretization.elements: 1 … 10⁶; mostly small (fast), sometimes the large end."""
    return mix(st.one_of(_sample([1, 2, 3, 4, 8, 16, 32, 64], True), st.integers(1, 200).map(lambda n: _v(n, True))),
               _sample([1000, 20000, 100000, 1000000], True),
               st.sampled_from([Value("0", 0, False), Value("1000001", 1000001, False), Value("16.0", None, False),
                                Value("020", None, False)] + NULLS))


def t_end():
    """solver.t_end: > 0; mostly short so that runs stay fast."""
    return st.one_of(_sample([0.001, 0.01, 0.05, 0.2, 1.0], True), st.floats(1e-3, 2.0).map(lambda x: _v(x, True)),
                     positive(0.1))


def motion(amplitude, omega):
    """slider.motion / motor.motion: cosine_ramp, sine, ramp or table (docs: ω > 0, times from 0,
    strictly increasing, 2 … 100 000 points)."""
    amp = st.one_of(scaled(amplitude, 2), scaled(amplitude, 2), st.sampled_from([0.0, -amplitude, 1e-300, 1e300]))
    om = st.one_of(scaled(omega, 2), scaled(omega, 2), st.sampled_from([1e-300, 1e300]))

    def flow(d):
        return "{" + ", ".join(f"{k}: {v if isinstance(v, str) else fmt(v)}" for k, v in d.items()) + "}"

    def table(n, dt, vals):
        times = [i * dt for i in range(n)]
        return {"type": "table", "times": "[" + ", ".join(fmt(t) for t in times) + "]",
                "values": "[" + ", ".join(fmt(v) for v in vals[:n]) + "]"}

    good = st.one_of(
        st.builds(lambda a, w: {"type": "cosine_ramp", "amplitude": a, "omega": w}, amp, om),
        st.builds(lambda a, w: {"type": "sine", "amplitude": a, "omega": w}, amp, om),
        st.builds(lambda r: {"type": "ramp", "rate": r}, st.one_of(scaled(amplitude * omega, 2), st.just(1e300))),
        st.builds(table, st.integers(2, 6), st.one_of(scaled(1.0 / omega, 2), st.just(1e-300)),
                  st.lists(amp, min_size=6, max_size=6)))
    bad = st.sampled_from([
        {"type": "cosine_ramp", "amplitude": amplitude, "omega": 0.0},
        {"type": "sine", "amplitude": amplitude, "omega": -1.0},
        {"type": "step", "amplitude": amplitude},
        {"type": "table", "times": "[0, 0]", "values": "[0, 1]"},
        {"type": "table", "times": "[0.1, 0.2]", "values": "[0, 1]"},
        {"type": "table", "times": "[0]", "values": "[0]"},
    ])
    good = good.map(lambda d: Value(flow(d), d, True))
    return mix(good, good, st.one_of(bad.map(lambda d: Value(flow(d), d, False)), st.sampled_from(NULLS)))


def torque_pulses(torque):
    """disturbance.torque_pulses: [{start, end, torque}], start ≥ 0, end > start."""
    def pulses(items):
        text = "[" + ", ".join(f"{{start: {fmt(s)}, end: {fmt(s + d)}, torque: {fmt(q)}}}" for s, d, q in items) + "]"
        ok = all(s >= 0 and d > 0 and math.isfinite(q) and math.isfinite(s + d) for s, d, q in items)
        return Value(text, [dict(start=s, end=s + d, torque=q) for s, d, q in items], ok)

    item = st.tuples(st.one_of(st.floats(0.0, 0.5), st.floats(0.0, 0.5), st.sampled_from([0.0, -0.1, 1e300])),
                     st.one_of(st.floats(1e-4, 0.2), st.floats(1e-4, 0.2), st.sampled_from([0.0, 1e-300, -0.01])),
                     st.one_of(scaled(torque, 2), scaled(torque, 2), st.sampled_from([-torque, 0.0, 1e300])))
    good = st.lists(item, min_size=1, max_size=3).map(pulses)
    return mix(good, good, st.sampled_from(NULLS))


def stations(length):
    """output.field.stations: 2 … 10 000, or a list of positions 0 ≤ x ≤ l."""
    def listed(xs):
        # the arm's length differs between the bases: a position beyond `length` is not known to be off it
        return Value("[" + ", ".join(fmt(x) for x in xs) + "]", xs, True if all(0 <= x <= length for x in xs)
                     else False if any(x < 0 for x in xs) else None)

    return mix(st.one_of(st.integers(2, 50).map(lambda n: _v(n, True)),
                         st.lists(st.floats(0.0, length), min_size=1, max_size=5).map(listed)),
               _sample([2, 10000], True),
               st.one_of(_sample([1, 10001], False),
                         st.lists(st.floats(-0.1 * length, 1.1 * length), min_size=1, max_size=5).map(listed),
                         st.sampled_from(NULLS)))


def paths():
    """output.file, output.field.file: a regular file's path (a missing folder, a folder or the
    trace itself must be refused)."""
    return st.one_of(st.sampled_from([Value(t, t, True) for t in ["t.csv", "f.csv", "t.data"]]),
                     st.sampled_from([Value(t, t, None) for t in ["nosuchdir/t.csv", ".", "out.csv", "/dev/null",
                                                                  "t.partial.csv"]]),
                     st.sampled_from(NULLS))


# Per model: dotted key -> strategy of Values (docs/config.md's tables, typical values from the
# shipped configs). `None` as typical where the shipped configs have none.
def _common(desired_force, length, pulse_torque):
    return {
        "solver.t_end": t_end(),
        "solver.method": enum(["auto", "ida", "exact"]),
        "solver.rtol": interval(0.0, 1.0, 1e-6, lo_open=True, hi_open=True),
        "solver.atol": positive(1e-8),
        "solver.algebraic_atol": positive(1e-6),
        "solver.max_order": integer(1, 5, 5),
        "solver.max_steps": integer(1, 2**31 - 1, 100000),
        "solver.max_step": nonnegative(1e-3),
        "output.interval": positive(1e-3),
        "output.max_rows": integer(1, 10**12, 10**7),
        "output.field.stations": stations(length),
        "output.field.interval": positive(1e-2),
        "output.field.file": paths(),
        "output.file": paths(),
        "initial.state": enum(["rest", "equilibrium"]),
        "disturbance.torque_pulses": torque_pulses(pulse_torque),
        "discretization.elements": elements(),
        "discretization.modes": modes(),
        "damping.rayleigh.alpha": nonnegative(1.0),
        "damping.rayleigh.beta": nonnegative(1e-4),
        "damping.modal_ratio": nonnegative(0.01),
        "sensors.force_filter_bandwidth": positive(200.0),
        "contact.desired_force": finite(desired_force),
    }


def _morita_arm_keys():
    return {
        "arm.length": interval(1e-6, 1e6, 0.85),
        "arm.mass_per_length": positive(0.307),
        "arm.torsional_inertia_per_length": positive(4.11e-5),
        "arm.bending_stiffness": positive(5.43),
        "arm.torsional_stiffness": positive(7.61),
        "arm.shear_stiffness": positive(1e5),
        "arm.rotary_inertia_per_length": nonnegative(1e-5),
        "motor.inertia": positive(0.137),
        "tip_body.mass": positive(1.34),
        "tip_body.inertia_x": nonnegative(4.5e-3),
        "tip_body.com_offset": finite(0.05),
        "tip_body.contact_offset": finite(0.13),
        "controller.kp": positive(20.0),
        "controller.kd": positive(10.0),
        "controller.ks": greater_than(-1.0, 5.0),
        "controller.allow_unproven_gains": boolean(),
        "sensors.root_moment": enum(["consistent_reaction", "strain_gauge"]),
        "sensors.gauge_position": interval(0.0, 0.85, 0.1, dependent=True),
        "discretization.torsion_element": enum(["quadratic", "linear"]),
        "discretization.beam": enum(["euler_bernoulli", "timoshenko"]),
        "discretization.timoshenko_element": enum(["exact", "linear"]),
    }


# The paper's k_i (data/endo/step.yaml).
ENDO_GAINS = {"k1": 4.6559818401809093e-08, "k2": 9.311963680361818e-09, "k3": 16.0, "k4": 8.0,
              "k5": 1.3802622498274672e-06, "k6": 2.7605244996549345e-07, "k7": 16.0, "k8": 8.0}


def _endo_keys():
    keys = {
        "arm.length": interval(1e-6, 1e6, 1.0),
        "arm.mass_per_length": positive(2.54),
        "arm.rotary_inertia_per_length": positive(2.83e-2),
        "arm.youngs_modulus": positive(69e9),
        "arm.shear_modulus": positive(2.57e10),
        "arm.area": positive(9.39e-4),
        "arm.second_moment_of_area": positive(1.05e-5),
        "arm.shear_coefficient": positive(0.89),
        "slider.mass": positive(5.0),
        "slider.drive": enum(["actuated", "locked", "prescribed"]),
        "slider.motion": motion(1e-3, 600.0),
        "motor.inertia": positive(0.5),
        "motor.drive": enum(["actuated", "locked", "prescribed"]),
        "motor.motion": motion(1e-3, 600.0),
        "tip_body.mass": nonnegative(0.5),
        "contact.desired_slider_position": finite(0.1),
        "controller.type": enum(["boundary", "none"]),
        "controller.allow_unproven_gains": boolean(),
        "controller.youngs_modulus": positive(72.45e9),
        "controller.shear_modulus": positive(2.6985e10),
        "sensors.cancellation": enum(["consistent_reaction", "strain_gauge"]),
        "discretization.timoshenko_element": enum(["exact", "linear"]),
    }
    for k, g in ENDO_GAINS.items():
        keys["controller." + k] = positive(g)
    for i, (k, g) in enumerate(ENDO_GAINS.items()):
        keys[f"controller.{k}_tilde"] = positive(g * (5.0 if i < 4 else 0.5))
    return keys


def _arm_keys():
    keys = {k: v for k, v in _endo_keys().items() if k not in ("controller.type",)}
    keys.update({k: v for k, v in _morita_arm_keys().items()})
    keys.update({
        "arm.length": interval(1e-6, 1e6, 0.85),
        "arm.rotary_inertia_per_length": nonnegative(1e-5),
        "tip_body.mass": nonnegative(1.34),
        "controller.type": enum(["none", "pd", "pds", "boundary"]),
    })
    return keys


SCHEMA = {
    "morita2002": {**_common(2.0, 0.85, 2.0), **_morita_arm_keys(), "controller.type": enum(["pd", "pds"])},
    "endo": {**_common(100.0, 1.0, 2.0), **_endo_keys()},
    "arm": {**_common(2.0, 0.85, 2.0), **_arm_keys()},
}

# Every key docs/config.md names (any model); used to recognise a key named in a message.
ALL_KEYS = sorted({k for keys in SCHEMA.values() for k in keys} |
                  {"model", "output.file", "output.field.file", "output.field", "slider", "motor", "tip_body",
                   "arm", "contact", "controller", "sensors", "discretization", "damping", "solver", "output",
                   "initial", "disturbance", "damping.rayleigh"})

# Options of the verbs (a refusal may name one of them instead of a key).
OPTIONS = ["--set", "--count", "--frequency", "--hub", "--exact", "--shapes", "--stations", "--method",
           "--format", "-o", "--output"]

# Keys whose product is a stiffness (endo, arm): checked as if given directly.
PRODUCTS = {
    "EI": ("arm.youngs_modulus", "arm.second_moment_of_area"),
    "kappa G A": ("arm.shear_coefficient", "arm.shear_modulus", "arm.area"),
}


def model_of(base):
    return base.split("/")[1]


class _Delete:
    """An edit that removes the key from the config file."""

    def __repr__(self):
        return "DELETE"


DELETE = _Delete()
