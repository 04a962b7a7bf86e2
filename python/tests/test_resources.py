"""What the module holds and releases: memory over many runs, the GIL while a run integrates,
Ctrl-C and the progress callback, arrays handed over without a copy."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import flexarm
from conftest import ROOT

PDS_STEP = os.path.join(ROOT, "data", "morita2002", "pds_step.yaml")


def rss_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("no VmRSS in /proc/self/status")


class Pd(flexarm.Controller):
    readings = ["theta", "theta_dot"]
    actuators = ["hub_torque"]
    sample_period = 1e-3

    def command(self, t, m):
        return np.array([-20.0 * (m[0] - 0.09) - 10.0 * m[1] + 1.7])


def test_a_thousand_runs_do_not_grow_the_process():
    scenario = flexarm.load(PDS_STEP, set={"solver.t_end": 0.2})  # 201 rows x 16 columns: 26 kB a trace
    law = Pd()

    def runs(n):
        for i in range(n):
            r = flexarm.run(scenario, controller=law if i % 2 else None)
            assert len(r) == 201

    runs(100)  # allocators and caches settle
    before = rss_bytes()
    runs(1000)
    grown = rss_bytes() - before
    # A trace or a controller call left referenced would be 26 MB over these runs.
    assert grown < 4e6, f"the process grew by {grown / 1e6:.1f} MB over 1000 runs"


def test_the_gil_is_released_while_a_run_integrates():
    count, stop = [0], threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        time.sleep(0.05)
        start = count[0]
        t0 = time.perf_counter()
        r = flexarm.run(PDS_STEP, set={"solver.method": "ida", "solver.t_end": 1.0})
        wall = time.perf_counter() - t0
        advanced = count[0] - start
    finally:
        stop.set()
        thread.join()
    assert r.summary["method"] == "ida" and wall > 0.1
    # Held, the GIL would let the thread run only at the switch interval's few boundaries.
    assert advanced > 20000 * wall, f"the other thread advanced {advanced} times in {wall:.2f} s"


def test_ctrl_c_stops_a_run_with_its_rows():
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        flexarm.run(PDS_STEP, set={"solver.method": "ida", "solver.t_end": 30.0})
    timer.join()
    partial = e.value.partial
    assert 0.0 < partial.t[-1] < 30.0 and partial.summary is None


def test_progress_is_called():
    seen = []
    flexarm.run(PDS_STEP, set={"solver.method": "ida", "solver.t_end": 1.0}, progress=lambda t, end: seen.append((t, end)))
    assert seen and all(end == 1.0 and 0.0 <= t <= 1.0 for t, end in seen)
    assert seen[-1] == (1.0, 1.0)  # the last row, however quick the run
    assert [t for t, _ in seen] == sorted(t for t, _ in seen)


def test_columns_are_buffers_of_their_own():
    r = flexarm.run(PDS_STEP, set={"solver.t_end": 0.1})
    for name, column in r.trace.items():
        assert column.dtype == np.float64 and column.ndim == 1 and column.flags.c_contiguous
        assert column.base is not None  # the C++ buffer, not a copy made by NumPy
        assert len(column) == len(r.t)
    del r  # the buffers go with the last reference (the loop above would show it otherwise)
