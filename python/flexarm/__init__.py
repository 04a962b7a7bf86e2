"""flexarm: force control of flexible robot arms pressing on a surface, from Python.

The same configs, parser, models, solvers and answers as the ``flexsim`` command line, with
traces as NumPy arrays and controllers written in Python::

    import flexarm
    result = flexarm.run("data/morita2002/pds_step.yaml", set={"controller.kp": 40})
    result.t, result["contact_force"], result.summary["settling_time"]

Functions follow flexsim's verbs: :func:`load` (and :meth:`Scenario.validate`), :func:`run`,
:func:`equilibrium`, :func:`modes`, :func:`spectrum`, :func:`reference`. Their dicts have the
keys of ``flexsim <verb> --format json`` (docs/cli.md, docs/trace.md); a list of numbers there
is a float64 array here (a null in it, a figure the verb does not define, is NaN), a list of
[re, im] pairs a 2-column array. Errors: :class:`ConfigError` (a ValueError: bad input, the
message names the file, line and key), :class:`SolverError` (a RuntimeError: the run failed,
``.time`` says when), :class:`WriteError` (an OSError). docs/python.md has the whole page.
"""
from __future__ import annotations

import json
import math
import os
import sys
import warnings
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _flexarm
from ._flexarm import ConfigError, SolverError, WriteError

__version__: str = _flexarm.__version__

__all__ = [
    "ConfigError", "Controller", "Note", "RangeWarning", "Result", "Scenario", "SolverError", "WriteError",
    "equilibrium", "load", "modes", "reference", "run", "spectrum", "sweep", "__version__",
]


class Note(UserWarning):
    """What a config asks for that a run will not do, or will take long over (flexsim's notes)."""


class RangeWarning(UserWarning):
    """A run left the linear model's range: the trace is the linear model's answer, not the arm's."""


Sets = Union[None, Mapping[str, Any], Iterable[str]]


def _yaml_value(value: Any) -> str:
    """A Python value as the YAML text of a --set value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))  # the shortest text that reads back as the same double
    if isinstance(value, str):
        return value
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)  # JSON is YAML's flow style
    raise TypeError(f"set: cannot give {value!r} ({type(value).__name__}) as a config value")


def _overrides(set: Sets) -> List[str]:
    """A ``set=`` argument as flexsim's --set assignments: a mapping key -> value, or strings "key=value"."""
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, Mapping):
        return [f"{key}={_yaml_value(value)}" for key, value in set.items()]
    return [str(s) for s in set]


class Scenario:
    """A config loaded and checked (:func:`load`): what every other function takes in place of a path.

    Attributes: ``path``, ``sets`` (the overrides, as --set assignments), ``model`` (e.g.
    "morita2002"), ``t_end`` [s], ``sample_period`` [s] (0: continuous control), ``notes``,
    ``text`` (the config as read).
    """

    def __init__(self, impl: Any):
        self._impl = impl

    path = property(lambda self: self._impl.path)
    sets = property(lambda self: list(self._impl.sets))
    model = property(lambda self: self._impl.model)
    t_end = property(lambda self: self._impl.t_end)
    sample_period = property(lambda self: self._impl.sample_period)
    notes = property(lambda self: list(self._impl.notes))
    text = property(lambda self: self._impl.text)

    def validate(self) -> Dict[str, Any]:
        """What ``flexsim validate`` checks (but where outputs go): builds the model and checks
        what a run would refuse (ConfigError). Returns the run's plan: controller, method,
        rows, memory, derived quantities, sampling."""
        return self._impl.validate()

    def __repr__(self) -> str:
        sets = f", set={self.sets!r}" if self.sets else ""
        return f"flexarm.load({self.path!r}{sets})"


def load(path: Union[str, os.PathLike], set: Sets = None) -> Scenario:
    """Loads a config as ``flexsim`` does: ``set`` overrides values by dotted key, e.g.
    ``{"controller.kp": 40, "solver.t_end": 2.0}`` (or strings "key=value"). Raises
    ConfigError naming the file, line and key. The config's notes are issued as warnings
    (:class:`Note`)."""
    return _load(os.fspath(path), _overrides(set), stacklevel=3)


def _load(path: str, sets: List[str], stacklevel: int) -> Scenario:
    scenario = Scenario(_flexarm.load(path, sets))
    for note in scenario.notes:
        warnings.warn(note, Note, stacklevel=stacklevel)
    return scenario


def _scenario(scenario: Union[Scenario, str, os.PathLike], set: Sets) -> Scenario:
    """A Scenario from what a verb function was given (a Scenario's overrides come first)."""
    if isinstance(scenario, Scenario):
        if set is None:
            return scenario
        return _load(scenario.path, scenario.sets + _overrides(set), stacklevel=4)
    return _load(os.fspath(scenario), _overrides(set), stacklevel=4)


class Controller:
    """A control law written in Python. Subclass it and set:

    - ``readings``: the model readings it reads (names, e.g. ``["contact_force", "theta_dot"]``);
    - ``actuators``: the actuators it commands (e.g. ``["hub_torque"]``);
    - ``sample_period`` [s]: how often it runs (None: the config's controller.sample_period);
    - ``command(self, t, m)``: the commands, one per actuator (a sequence, an array, or a
      number for one actuator), from the readings ``m`` (a float64 array in the order of
      ``readings``) taken at t;
    - ``reset(self)`` (optional): called once before each run; keep the law's state on self.

    A law is sampled (zero-order hold): ``command`` is called once per sample, and between
    samples the arm runs on its exact propagator where the loop is linear. The config's
    controller.delay and controller.sample_offset, its sensors and its actuator limits apply
    as to a built-in sampled law. ``continuous = True`` makes it a continuous law instead,
    called from the integrator (IDA) many times per step, so it must be a pure function of
    (t, m), continuous in m; that costs about one call per reading more per Jacobian and a
    few per step.

    ``name`` is the class's name unless set.
    """

    readings: Sequence[str] = ()
    actuators: Sequence[str] = ()
    sample_period: Optional[float] = None
    continuous: bool = False

    @property
    def name(self) -> str:
        return type(self).__name__

    def reset(self) -> None:
        """Called once before each run."""

    def command(self, t: float, m: np.ndarray) -> Any:
        raise NotImplementedError(f"{type(self).__name__}.command(t, m) is not written")


class Result:
    """A run's trace as arrays, with its summary.

    - ``trace``: column -> 1-D float64 array (the columns of flexsim run's CSV; docs/trace.md),
      also ``result["contact_force"]``; ``t`` the time [s]; ``columns`` their order;
    - ``units``: column -> unit;
    - ``summary``: the keys of ``flexsim run --format json`` (None for the rows of a failed
      run, which an exception carries as ``.partial``); its ``trace`` is None (in memory);
    - ``events``: a unilateral contact's switches (t, event, normal_velocity_before,
      normal_velocity_after, impulse, contact), else None;
    - ``field``: the field output's rows (t, x, quantities) where the config asks for one.
    """

    def __init__(self, raw: Dict[str, Any], scenario: Optional[Scenario]):
        self._raw = raw
        self._scenario = scenario
        self.columns: List[str] = list(raw.get("columns", []))
        self.trace: Dict[str, np.ndarray] = dict(zip(self.columns, raw.get("data", [])))
        self.units: Dict[str, str] = dict(zip(self.columns, raw.get("units", [])))
        self.summary: Optional[Dict[str, Any]] = raw.get("summary")
        self.events: Optional[Dict[str, Any]] = None
        if raw.get("events") is not None:
            e = raw["events"]
            self.events = dict(zip(e["columns"], e["data"]))
            self.events["event"] = list(e["event"])
        self.field: Optional[Dict[str, np.ndarray]] = None
        if raw.get("field") is not None:
            self.field = dict(zip(raw["field"]["columns"], raw["field"]["data"]))

    @property
    def t(self) -> np.ndarray:
        return self.trace["t"] if "t" in self.trace else np.empty(0)

    def __getitem__(self, column: str) -> np.ndarray:
        return self.trace[column]

    def __contains__(self, column: str) -> bool:
        return column in self.trace

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        end = f" to t = {self.t[-1]:g} s" if len(self) else ""
        return f"<flexarm.Result: {len(self)} rows{end}, {len(self.columns)} columns>"

    def to_pandas(self):
        """The trace as a pandas DataFrame indexed by t (pandas is not a dependency of flexarm)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Result.to_pandas needs pandas (apt-get install python3-pandas)") from e
        return pandas.DataFrame({c: v for c, v in self.trace.items() if c != "t"}, index=pandas.Index(self.t, name="t"))

    def write_csv(self, path: Union[str, os.PathLike]) -> List[str]:
        """Writes the trace as flexsim run writes it (the same bytes for the same run), and
        beside it the events and field files where the run has them and a sidecar <file>.json
        for each: never onto the config, a directory or a device (ConfigError), each file
        complete or not there (WriteError). Returns the paths written (trace first)."""
        if self._scenario is None:
            raise ConfigError("write_csv: this result has no scenario to name in its sidecar")
        return list(_flexarm.write_run(os.fspath(path), self._scenario._impl, self._raw))


def _progress_line(t: float, t_end: float) -> None:
    sys.stderr.write(f"\r  t = {t:.4g} s of {t_end:g} s ({100.0 * t / t_end:5.1f} %) ")
    sys.stderr.flush()


def run(scenario: Union[Scenario, str, os.PathLike], set: Sets = None, controller: Optional[Controller] = None,
        progress: Union[bool, Callable[[float, float], None]] = False) -> Result:
    """Runs a scenario as ``flexsim run`` does and returns its trace (:class:`Result`).

    ``controller``: a :class:`Controller` in place of the config's (None: the config's
    controller.type). ``progress``: True for a line on stderr, or a callable (t, t_end)
    called at most ten times a second and at the end. The GIL is released while the run integrates (Python
    is called only for a Python controller and the progress). Ctrl-C stops it. On an
    exception (a SolverError, KeyboardInterrupt, or one raised in ``controller.command``,
    with its traceback) the rows so far are on the exception as ``.partial``, a Result.
    """
    s = _scenario(scenario, set)
    if controller is not None and not isinstance(controller, Controller):
        raise TypeError(f"controller: a flexarm.Controller, not {type(controller).__name__}")
    callback = _progress_line if progress is True else (progress or None)
    try:
        raw = _flexarm.run(s._impl, controller, callback)
    except BaseException as e:
        partial = getattr(e, "_partial", None)
        if partial is not None:
            e.partial = Result(partial, s)
            del e._partial
        raise
    finally:
        if progress is True:
            sys.stderr.write("\r\033[K")
    result = Result(raw, s)
    if result.summary is not None and not result.summary["linear_range"]["within"]:
        left = [name for name, m in result.summary["linear_range"]["measures"].items() if m["exceeded"]]
        warnings.warn(f"the run left the linear model's range ({', '.join(left)} past "
                      f"{result.summary['linear_range']['limit']} rad): the trace is the linear model's answer, "
                      "not the arm's (docs/theory.md section 13)", RangeWarning, stacklevel=2)
    return result


def equilibrium(scenario: Union[Scenario, str, os.PathLike], set: Sets = None) -> Dict[str, Any]:
    """The desired static state (``flexsim equilibrium --format json``): the closed forms by
    key, and the FE static solve under ``"fe"``."""
    return _flexarm.equilibrium(_scenario(scenario, set)._impl)


def modes(scenario: Union[Scenario, str, os.PathLike], set: Sets = None, *, hub: str = "locked", count: int = 10,
          exact: bool = False, method: str = "auto", shapes: Optional[Union[str, os.PathLike]] = None,
          stations: int = 21) -> Dict[str, Any]:
    """Natural frequencies (``flexsim modes --format json``): ``omega``, ``hz``, ``roundoff``,
    with ``exact`` the continuum's (``omega``) beside the FE's (``fe_omega``). ``hub``:
    "locked" or "free"; ``method``: "auto", "dense" or "lanczos"; ``shapes``: a CSV path for
    the mode shapes at ``stations`` stations."""
    if hub not in ("locked", "free"):
        raise ConfigError(f"modes: hub must be 'locked' or 'free', not {hub!r}")
    if method not in ("auto", "dense", "lanczos"):
        raise ConfigError(f"modes: method must be 'auto', 'dense' or 'lanczos', not {method!r}")
    if not 1 <= int(count) <= 100000:
        raise ConfigError(f"modes: count must be in [1, 100000], not {count!r}")
    if not 2 <= int(stations) <= 100000:
        raise ConfigError(f"modes: stations must be in [2, 100000], not {stations!r}")
    return _flexarm.modes(_scenario(scenario, set)._impl, hub, int(count), bool(exact), method,
                          None if shapes is None else os.fspath(shapes), int(stations))


def _positive_frequency(frequency: Optional[float]) -> float:
    if frequency is None:
        return 0.0
    w = float(frequency)
    if not (math.isfinite(w) and w > 0.0):
        raise ConfigError(f"frequency: must be a finite frequency > 0 in rad/s, not {frequency!r}")
    return w


def spectrum(scenario: Union[Scenario, str, os.PathLike], set: Sets = None, *, count: Optional[int] = None,
             exact: bool = False, frequency: Optional[float] = None,
             sample_periods: Union[None, str, Sequence[float]] = None) -> Dict[str, Any]:
    """Closed-loop eigenvalues (``flexsim spectrum --format json``): ``eigenvalues`` as an
    (n, 2) array of [re, im], ``spectral_abscissa``, ``damping_ratio``, ``errors``, ...; on a
    sampled config the one-period map's ``multipliers``. ``exact``: the continuum loop's
    poles (up to ``frequency`` rad/s). ``sample_periods``: periods [s] (a sequence, or
    flexsim's "A:B[:n]" range) for the largest |z| at each and the largest stable one."""
    if count is not None and not 1 <= int(count) <= 1000000:
        raise ConfigError(f"spectrum: count must be in [1, 1000000], not {count!r}")
    if frequency is not None and not exact:
        raise ConfigError("spectrum: frequency needs exact=True")
    if sample_periods is not None and exact:
        raise ConfigError("spectrum: sample_periods and exact exclude each other")
    if sample_periods is None:
        periods = ""
    elif isinstance(sample_periods, str):
        periods = sample_periods
    else:
        periods = ",".join(repr(float(T)) for T in sample_periods)
        if not periods:
            raise ConfigError("spectrum: sample_periods is empty")
    return _flexarm.spectrum(_scenario(scenario, set)._impl, None if count is None else int(count), bool(exact),
                             _positive_frequency(frequency), periods)


def reference(scenario: Union[Scenario, str, os.PathLike], set: Sets = None, *,
              frequency: Optional[float] = None) -> Result:
    """The continuum closed loop's exact response (``flexsim reference``): a Result whose
    trace has the columns the continuum defines and ``<column>_error`` estimates, and whose
    summary is the reference sidecar's (poles, terms, per column its value at t_end and its
    largest error estimate). It cannot be written with write_csv (flexsim reference does that)."""
    raw = _flexarm.reference(_scenario(scenario, set)._impl, _positive_frequency(frequency))
    return Result(raw, None)


_sweeps: Dict[str, Any] = {}  # per process: a sweep file read once, however many of its tasks run here


def _sweep_task(path: str, task_id: int):
    """One task of a sweep (what an executor's worker runs): (id, exit, message, metrics)."""
    sw = _sweeps.get(path)
    if sw is None:
        sw = _sweeps[path] = _flexarm.read_sweep(path)
    exit_status, message, values, _ = _flexarm.run_sweep_task(sw, task_id)
    return task_id, exit_status, message, values


def sweep(path: Union[str, os.PathLike], executor: Any = None) -> Dict[str, Any]:
    """Runs a sweep file's tasks (docs/sweeps.md) and returns its table as columns: ``id``, each
    swept key (its values as the YAML text the task set), each metric (a float64 array; NaN
    where a task does not define it), ``exit`` (an int array) and ``message``, in the order of
    the ids, the same figures as ``flexsim sweep run`` writes.

    ``executor``: any ``concurrent.futures.Executor`` (ProcessPoolExecutor,
    ``dask.distributed.Client``, mpi4py's MPIPoolExecutor); each task is one call of
    ``flexarm._sweep_task(path, id)`` on it, and the sweep file is read once per worker. None
    runs the tasks here, one after another (the GIL released while each runs)."""
    path = os.path.abspath(os.fspath(path))
    sw = _flexarm.read_sweep(path)
    ids = [t["id"] for t in sw.tasks]
    if executor is None:
        _sweeps[path] = sw
        results = [_sweep_task(path, i) for i in ids]
    else:
        results = list(executor.map(_sweep_task, [path] * len(ids), ids))
    results.sort(key=lambda r: r[0])
    measured = [m for m in sw.metrics if m != "exit"]
    table: Dict[str, Any] = {"id": np.array([r[0] for r in results], dtype=np.int64)}
    for j, key in enumerate(sw.keys):
        table[key] = [t["values"][j] for t in sw.tasks]
    for metric in sw.metrics:
        if metric == "exit":
            table["exit"] = np.array([r[1] for r in results], dtype=np.int64)
        else:
            k = measured.index(metric)
            table[metric] = np.array([math.nan if r[3][k] is None else r[3][k] for r in results])
    table["message"] = [r[2] for r in results]
    return table
