"""What the Python tests share: the flexsim binary beside the module (FLEXSIM), the repository
(FLEXARM_ROOT), the shipped configs, and exact comparison of the module's answers with the
CLI's JSON (parsed by Python's json: its shortest-repr numbers read back as the same doubles)."""
import glob
import json
import math
import os
import subprocess

import numpy as np
import pytest

ROOT = os.environ.get("FLEXARM_ROOT", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
FLEXSIM = os.environ.get("FLEXSIM", os.path.join(ROOT, "build", "apps", "flexsim", "flexsim"))
CONFIGS = sorted(c for c in glob.glob(os.path.join(ROOT, "data", "*", "*.yaml"))
                 if os.path.basename(os.path.dirname(c)) != "sweeps")  # sweep files, not configs


def config_id(path):
    return os.path.relpath(path, os.path.join(ROOT, "data"))


def flexsim(*args, cwd=None):
    """Runs the CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run([FLEXSIM, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def as_module_gives(value):
    """The CLI's JSON value as the module hands it over: a list of numbers (None among them:
    NaN) is a float64 array, a list of equally long such lists a 2-D array."""
    if isinstance(value, dict):
        return {k: as_module_gives(v) for k, v in value.items()}
    if isinstance(value, list):
        def numbers(xs):
            return (len(xs) > 0 and all(x is None or (isinstance(x, (int, float)) and not isinstance(x, bool)) for x in xs)
                    and any(x is not None for x in xs))
        if numbers(value):
            return np.array([math.nan if x is None else float(x) for x in value])
        if value and all(isinstance(r, list) and len(r) == len(value[0]) and numbers(r) for r in value) and value[0]:
            return np.array([[math.nan if x is None else float(x) for x in r] for r in value])
        return [as_module_gives(v) for v in value]
    return value


def assert_same(got, want, where="", skip=()):
    """Equal to the last bit (NaN equal to NaN), key order included."""
    if isinstance(want, dict):
        assert isinstance(got, dict), where
        assert [k for k in got if k not in skip] == [k for k in want if k not in skip], where
        for k in want:
            if k not in skip:
                assert_same(got[k], want[k], f"{where}.{k}", skip)
    elif isinstance(want, np.ndarray):
        assert isinstance(got, np.ndarray) and got.dtype == np.float64, where
        assert got.shape == want.shape, where
        assert np.array_equal(got, want, equal_nan=True), f"{where}: {got} != {want}"
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), where
        for i, (g, w) in enumerate(zip(got, want)):
            assert_same(g, w, f"{where}[{i}]", skip)
    elif isinstance(want, float) and math.isnan(want):
        assert isinstance(got, float) and math.isnan(got), where
    else:
        assert type(got) == type(want) and got == want, f"{where}: {got!r} != {want!r}"


@pytest.fixture
def tmp(tmp_path):
    return tmp_path
